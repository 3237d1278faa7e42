/* rbc_ib.h - v0.1.0 - red blood cells in microvessels, immersed boundary + FE
   single-header C library, public domain or MIT (see end of file)

   What it is
   ----------
   The method of T.-W. Pan and T. Wang, "Dynamical simulation of red blood cell
   rheology in microvessels": a 2-D incompressible Newtonian plasma in a channel
   periodic in x with walls at y = 0 and y = H, solved by the Lie splitting
   (quasi-Stokes projection, advection by the wave-like equation method,
   diffusion) with P1-iso-P2/P1 finite elements on a regular triangulation.
   This version holds the fluid part; the membrane and the immersed boundary
   coupling build on it (see the revision history at the end).

   Building
   --------
   In exactly one C or C++ file of your program:

       #define RBC_IB_IMPLEMENTATION
       #include "rbc_ib.h"

   and link LAPACK and a BLAS:

       cc -O2 my.c -llapack -lblas -lm          (reference LAPACK)
       cc -O2 my.c -lopenblas -lm               (OpenBLAS)

   Other files include "rbc_ib.h" without the define and see the declarations.

   Options (define before including the implementation)
   -------
   RBC_IB_STATIC              make every public function static (private copy).
   RBC_MALLOC(sz) / RBC_FREE(p)
                              default allocator; define both or neither.
                              A per-object allocator can be passed at create.
   RBC_ASSERT(x)              internal consistency checks (default: assert()).
   RBC_LAPACK_INT             LAPACK integer type (default int; long for ILP64).
   RBC_FORTRAN_STRLEN         type of the hidden Fortran string-length argument
                              (default size_t, as gfortran >= 8 passes it).

   Usage: the fluid solver
   -----------------------
       rbc_fluid_config cfg = rbc_fluid_config_init();  // paper defaults
       cfg.wall_speed_bottom = +0.005;                   // m/s
       cfg.wall_speed_top    = -0.005;
       rbc_fluid *fl;
       char msg[256];
       if (rbc_fluid_create(&cfg, NULL, &fl, msg, sizeof msg) != RBC_SUCCESS)
           { fprintf(stderr, "%s\n", msg); return 1; }
       for (int n = 0; n < 1000; ++n)
           if (rbc_fluid_step(fl) != RBC_SUCCESS)
               { fprintf(stderr, "%s\n", rbc_fluid_message(fl)); break; }
       const double *u = rbc_fluid_velocity_x(fl);      // (ny+1) x nx nodes
       rbc_fluid_destroy(fl);

   Public functions
       rbc_result_string(code)              static text of a result code
       rbc_fluid_config_init()              every field filled with its default
       rbc_fluid_create(cfg, alloc, &fl, msg, n)   validate, allocate, factor
       rbc_fluid_destroy(fl)
       rbc_fluid_step(fl)                   one Lie step (16)+(17)+(18)
       rbc_fluid_project(fl)                sub-step (16) only
       rbc_fluid_advect(fl)                 sub-step (17) only
       rbc_fluid_diffuse(fl)                sub-step (18) only
       rbc_fluid_set_velocity(fl, u, v)     copy a nodal field in
       rbc_fluid_set_wall_speeds(fl, bottom, top)
       rbc_fluid_set_body_force(fl, fx, fy) uniform body force, N/m^3
       rbc_fluid_force_x/_y(fl)             writable nodal force density, N/m^3
       rbc_fluid_velocity_x/_y(fl), rbc_fluid_pressure(fl)   read access
       rbc_fluid_divergence(fl, out)        discrete divergence B u (coarse nodes)
       rbc_fluid_kinetic_energy(fl)         (rho/2) sum_i m_i |u_i|^2, J/m
       rbc_fluid_nx/_ny/_h/_time/_steps(fl), rbc_fluid_stats_get(fl)
       rbc_fluid_message(fl)                what went wrong in the last call

   Ownership: rbc_fluid_create allocates the object with the given allocator
   (or RBC_MALLOC); rbc_fluid_destroy frees everything it allocated. Pointers
   returned by the accessors belong to the object and live until destroy.
   No function keeps global mutable state; two objects may step in two threads.

   Units: SI everywhere (m, s, kg, Pa). A 2-D field quantity is per unit
   depth: a force density is N/m^3, a kinetic energy J/m.

   Numerical choices the paper leaves open (a careful reading, stated here)
   -------------------------------------------------------------------------
   * Mesh: each h-square [i,i+1]x[j,j+1] is cut by the diagonal from (i,j) to
     (i+1,j+1); the pressure mesh T_2h uses the same diagonal on 2h-squares, so
     every coarse triangle is exactly four fine ones (P1-iso-P2/P1).
     nx and ny (cells) must be even; square cells (L/nx = H/ny).
   * Mass matrices are lumped (row sums). On this mesh the lumped velocity
     mass is h^2 at every node, so (16) becomes an exact Euclidean projection
     and (18) a 5-point-stencil Helmholtz problem (the P1 stiffness matrix of
     this mesh IS the 5-point Laplacian: the diagonal edges carry cot 90 = 0).
   * Body forces are integrated by the same nodal quadrature: the load of node
     i is h^2 f(x_i). This makes spreading and interpolation of the immersed
     boundary adjoint.
   * Advection (17): the walls move tangentially (g.n = 0), so the inflow
     boundary is empty and the exact trace of u on a wall stays g; we impose
     u = g there strongly and evolve interior nodes only. The wave-like
     matrix int (V.grad phi)(V.grad v) uses the exact quadrature of the
     quadratic V V^T on each triangle.
   * Advection sub-steps: Q = ceil(|V|max dt / (cfl_max h)). The leapfrog is
     stable while tau^2 lambda_max(M^-1 A_V) < 4; with
     A_V <= |V|max^2 K and lambda_max(M^-1 K) <= 8/h^2 this holds for
     |V|max tau/h < 1/sqrt(2); cfl_max defaults to 0.5.
   * Pressure: zero mean in the coarse lumped (trapezoidal) quadrature.
*/
#ifndef RBC_IB_H
#define RBC_IB_H

#define RBC_IB_VERSION_MAJOR 0
#define RBC_IB_VERSION_MINOR 1
#define RBC_IB_VERSION_REVISION 0
#define RBC_IB_VERSION_STRING "0.1.0"

#include <stddef.h>

#ifndef RBC_IB_DEF
#ifdef RBC_IB_STATIC
#if defined(__GNUC__) || defined(__clang__)
#define RBC_IB_DEF static __attribute__((unused))
#else
#define RBC_IB_DEF static
#endif
#elif defined(__cplusplus)
#define RBC_IB_DEF extern "C"
#else
#define RBC_IB_DEF extern
#endif
#endif

/* Result codes: 0 success, negative errors. One list, so code and text never
   drift apart. */
#define RBC_RESULT_LIST(X)                                                       \
    X(RBC_SUCCESS, 0, "success")                                                 \
    X(RBC_ERROR_INVALID_ARGUMENT, -1, "invalid argument")                        \
    X(RBC_ERROR_OUT_OF_MEMORY, -2, "out of memory")                              \
    X(RBC_ERROR_LAPACK, -3, "LAPACK factorization or solve failed")              \
    X(RBC_ERROR_NONFINITE, -4, "non-finite value (NaN or Inf) in the state")     \
    X(RBC_ERROR_CFL, -5, "advection needs more sub-steps than allowed")          \
    X(RBC_ERROR_IO, -6, "file could not be written or read")

typedef enum rbc_result {
#define RBC__ENUM(name, value, text) name = value,
    RBC_RESULT_LIST(RBC__ENUM)
#undef RBC__ENUM
    RBC_RESULT_MIN_ = -1000
} rbc_result;

/* Allocation callbacks. Either function may be NULL to use RBC_MALLOC/RBC_FREE. */
typedef struct rbc_allocator {
    void *(*alloc)(size_t size, void *user);
    void (*free)(void *ptr, void *user);
    void *user;
} rbc_allocator;

typedef enum rbc_solver {
    RBC_SOLVER_FFT = 0,   /* real FFT in x + one LAPACK banded solve per mode */
    RBC_SOLVER_BANDED = 1 /* reference: one banded Cholesky of the 2-D system */
} rbc_solver;

/* Fluid configuration. Get the defaults from rbc_fluid_config_init(); zero is
   a legal value for several fields, so there is no "zero means default". */
typedef struct rbc_fluid_config {
    double length;            /* L, m, period in x               (20e-6)  */
    double height;            /* H, m, wall to wall              (20e-6)  */
    int nx, ny;               /* cells in x and y, both even     (160)    */
    double density;           /* rho, kg/m^3                     (1000)   */
    double viscosity;         /* mu, Pa s                        (1.2e-3) */
    double dt;                /* time step, s                    (1e-6)   */
    double wall_speed_bottom; /* x-velocity of the wall y = 0, m/s  (0)   */
    double wall_speed_top;    /* x-velocity of the wall y = H, m/s  (0)   */
    double body_force_x;      /* uniform body force, N/m^3 (Poiseuille: -dp/dx) */
    double body_force_y;
    rbc_solver solver;        /* RBC_SOLVER_FFT                            */
    double cfl_max;           /* advection sub-step CFL bound, (0, 0.7]  (0.5) */
    int max_substeps;         /* more than this is RBC_ERROR_CFL   (1000) */
} rbc_fluid_config;

/* Statistics of the last step (Basilisk style: solvers report, not print). */
typedef struct rbc_fluid_stats {
    int advection_substeps;  /* Q of the last advection                     */
    double cfl;              /* |V|max dt / h of the last advection         */
    double max_speed;        /* |V|max, m/s                                 */
} rbc_fluid_stats;

typedef struct rbc_fluid rbc_fluid;

RBC_IB_DEF const char *rbc_result_string(int result);

RBC_IB_DEF rbc_fluid_config rbc_fluid_config_init(void);
RBC_IB_DEF int rbc_fluid_create(const rbc_fluid_config *config, const rbc_allocator *allocator,
                                rbc_fluid **out, char *message, size_t message_size);
RBC_IB_DEF void rbc_fluid_destroy(rbc_fluid *fluid);

RBC_IB_DEF int rbc_fluid_step(rbc_fluid *fluid);
RBC_IB_DEF int rbc_fluid_project(rbc_fluid *fluid);
RBC_IB_DEF int rbc_fluid_advect(rbc_fluid *fluid);
RBC_IB_DEF int rbc_fluid_diffuse(rbc_fluid *fluid);

RBC_IB_DEF int rbc_fluid_set_velocity(rbc_fluid *fluid, const double *u, const double *v);
RBC_IB_DEF int rbc_fluid_set_wall_speeds(rbc_fluid *fluid, double bottom, double top);
RBC_IB_DEF int rbc_fluid_set_body_force(rbc_fluid *fluid, double fx, double fy);
RBC_IB_DEF double *rbc_fluid_force_x(rbc_fluid *fluid);
RBC_IB_DEF double *rbc_fluid_force_y(rbc_fluid *fluid);
RBC_IB_DEF const double *rbc_fluid_velocity_x(const rbc_fluid *fluid);
RBC_IB_DEF const double *rbc_fluid_velocity_y(const rbc_fluid *fluid);
RBC_IB_DEF const double *rbc_fluid_pressure(const rbc_fluid *fluid);
RBC_IB_DEF int rbc_fluid_divergence(const rbc_fluid *fluid, double *out);
RBC_IB_DEF double rbc_fluid_kinetic_energy(const rbc_fluid *fluid);
RBC_IB_DEF int rbc_fluid_nx(const rbc_fluid *fluid);
RBC_IB_DEF int rbc_fluid_ny(const rbc_fluid *fluid);
RBC_IB_DEF double rbc_fluid_h(const rbc_fluid *fluid);
RBC_IB_DEF double rbc_fluid_time(const rbc_fluid *fluid);
RBC_IB_DEF long rbc_fluid_steps(const rbc_fluid *fluid);
RBC_IB_DEF rbc_fluid_stats rbc_fluid_stats_get(const rbc_fluid *fluid);
RBC_IB_DEF const char *rbc_fluid_message(const rbc_fluid *fluid);

#endif /* RBC_IB_H */

/* ======================================================================== */
/*                              IMPLEMENTATION                              */
/* ======================================================================== */
#ifdef RBC_IB_IMPLEMENTATION
#ifndef RBC_IB_IMPLEMENTATION_INCLUDED
#define RBC_IB_IMPLEMENTATION_INCLUDED

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(RBC_MALLOC) && defined(RBC_FREE)
#elif !defined(RBC_MALLOC) && !defined(RBC_FREE)
#define RBC_MALLOC(sz) malloc(sz)
#define RBC_FREE(p) free(p)
#else
#error "rbc_ib.h: define both RBC_MALLOC and RBC_FREE, or neither"
#endif

#ifndef RBC_ASSERT
#include <assert.h>
#define RBC_ASSERT(x) assert(x)
#endif

#ifndef RBC_LAPACK_INT
#define RBC_LAPACK_INT int
#endif
#ifndef RBC_FORTRAN_STRLEN
#define RBC_FORTRAN_STRLEN size_t
#endif

#define RBC__PI 3.14159265358979323846

/* >>lapack ---------------------------------------------------------------
   The few LAPACK routines used, declared here so that no LAPACKE header is
   needed. Complex arrays are passed as interleaved (re, im) doubles, which is
   the layout of COMPLEX*16. */
#ifdef __cplusplus
extern "C" {
#endif
typedef RBC_LAPACK_INT rbc__lint;
void dpttrf_(const rbc__lint *n, double *d, double *e, rbc__lint *info);
void dpttrs_(const rbc__lint *n, const rbc__lint *nrhs, const double *d, const double *e,
             double *b, const rbc__lint *ldb, rbc__lint *info);
void dpbtrf_(const char *uplo, const rbc__lint *n, const rbc__lint *kd, double *ab,
             const rbc__lint *ldab, rbc__lint *info, RBC_FORTRAN_STRLEN uplo_len);
void dpbtrs_(const char *uplo, const rbc__lint *n, const rbc__lint *kd, const rbc__lint *nrhs,
             const double *ab, const rbc__lint *ldab, double *b, const rbc__lint *ldb,
             rbc__lint *info, RBC_FORTRAN_STRLEN uplo_len);
void zpbtrf_(const char *uplo, const rbc__lint *n, const rbc__lint *kd, double *ab,
             const rbc__lint *ldab, rbc__lint *info, RBC_FORTRAN_STRLEN uplo_len);
void zpbtrs_(const char *uplo, const rbc__lint *n, const rbc__lint *kd, const rbc__lint *nrhs,
             const double *ab, const rbc__lint *ldab, double *b, const rbc__lint *ldb,
             rbc__lint *info, RBC_FORTRAN_STRLEN uplo_len);
#ifdef __cplusplus
}
#endif

/* >>results ------------------------------------------------------------- */
RBC_IB_DEF const char *rbc_result_string(int result)
{
    switch (result) {
#define RBC__CASE(name, value, text) \
    case value:                      \
        return #name ": " text;
        RBC_RESULT_LIST(RBC__CASE)
#undef RBC__CASE
    default:
        return "unknown rbc_ib result code";
    }
}

static void rbc__vformat(char *buf, size_t n, const char *fmt, va_list ap)
{
    if (buf && n > 0) {
        vsnprintf(buf, n, fmt, ap);
    }
}

static void rbc__format(char *buf, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    rbc__vformat(buf, n, fmt, ap);
    va_end(ap);
}

/* >>alloc --------------------------------------------------------------- */
typedef struct rbc__mem {
    rbc_allocator a;
} rbc__mem;

static void *rbc__alloc(const rbc__mem *m, size_t size)
{
    if (size == 0) size = 1;
    if (m->a.alloc) return m->a.alloc(size, m->a.user);
    return RBC_MALLOC(size);
}

static void rbc__free(const rbc__mem *m, void *p)
{
    if (!p) return;
    if (m->a.free) m->a.free(p, m->a.user);
    else RBC_FREE(p);
}

/* n doubles, zeroed; NULL on overflow or failure. */
static double *rbc__alloc_doubles(const rbc__mem *m, size_t n)
{
    double *p;
    if (n > (size_t)-1 / sizeof(double)) return NULL;
    p = (double *)rbc__alloc(m, n * sizeof(double));
    if (p) memset(p, 0, n * sizeof(double));
    return p;
}

/* >>fft ------------------------------------------------------------------
   Batched complex DFT, any length:  X_k = sum_j x_j exp(-+ 2 pi i jk/n).

   One "element" of the sequence is a vector of m complex numbers stored as two
   rows of m doubles (real row, then imaginary row), so element e lives at
   x + 2*m*e. All m sequences are transformed at once and the innermost loop
   runs over the batch: that is the loop a compiler vectorizes.

   Self-sorting Stockham algorithm, mixed radix. With n = p*m_s, j = j1 + m_s r,
   k = p k1 + t:
       X_{p k1 + t} = sum_{j1} w_{m_s}^{j1 k1} [ w_n^{j1 t} sum_r x_{j1 + m_s r} w_p^{r t} ]
   so one radix-p pass (a length-p DFT, then the twiddle w_n^{j1 t}) turns one
   length-n problem into p length-m_s problems, written out already in the
   order the next pass reads (no bit reversal). Radices 4, 2, 3, 5 have their
   own butterflies; any other prime uses the direct O(p^2) one. */
#define RBC__FFT_MAX_STAGES 40
#define RBC__FFT_MAX_DIRECT 64 /* largest prime radix with pointer tables */

typedef struct rbc__fft {
    int n, nstages;
    int radix[RBC__FFT_MAX_STAGES];
    size_t off[RBC__FFT_MAX_STAGES]; /* start of the stage's twiddles in cs */
    double *cs;                      /* cos, sin pairs of 2 pi pp t / n_s     */
} rbc__fft;

static int rbc__fft_init(rbc__fft *f, int n, const rbc__mem *m)
{
    int rest = n, s, ns;
    size_t total = 0;
    memset(f, 0, sizeof *f);
    if (n < 1) return RBC_ERROR_INVALID_ARGUMENT;
    f->n = n;
    while (rest > 1) {
        int p;
        if (rest % 4 == 0) p = 4;
        else if (rest % 2 == 0) p = 2;
        else if (rest % 3 == 0) p = 3;
        else if (rest % 5 == 0) p = 5;
        else {
            for (p = 7; p * p <= rest && rest % p != 0; p += 2) {
            }
            if (rest % p != 0) p = rest;
        }
        if (f->nstages == RBC__FFT_MAX_STAGES) return RBC_ERROR_INVALID_ARGUMENT;
        f->radix[f->nstages++] = p;
        rest /= p;
    }
    ns = n;
    for (s = 0; s < f->nstages; ++s) {
        int p = f->radix[s], ms = ns / p;
        f->off[s] = total;
        total += (size_t)2 * ms * (p - 1);
        ns = ms;
    }
    f->cs = rbc__alloc_doubles(m, total ? total : 1);
    if (!f->cs) return RBC_ERROR_OUT_OF_MEMORY;
    ns = n;
    for (s = 0; s < f->nstages; ++s) {
        int p = f->radix[s], ms = ns / p, pp, t;
        double *tw = f->cs + f->off[s];
        for (pp = 0; pp < ms; ++pp)
            for (t = 1; t < p; ++t) {
                /* reduce pp*t mod ns before the angle: exact for large n */
                long r = ((long)pp * t) % ns;
                double ang = 2.0 * RBC__PI * (double)r / (double)ns;
                tw[2 * (pp * (p - 1) + t - 1)] = cos(ang);
                tw[2 * (pp * (p - 1) + t - 1) + 1] = sin(ang);
            }
        ns = ms;
    }
    return RBC_SUCCESS;
}

static void rbc__fft_free(rbc__fft *f, const rbc__mem *m)
{
    rbc__free(m, f->cs);
    f->cs = NULL;
}

/* y = x * (c + i s), on rows of length m, in place on (yr, yi). */
static void rbc__cmul_rows(double *yr, double *yi, double c, double s, int m)
{
    int j;
    for (j = 0; j < m; ++j) {
        double a = yr[j], b = yi[j];
        yr[j] = a * c - b * s;
        yi[j] = a * s + b * c;
    }
}

/* sg = -1 forward, +1 inverse. in[r], out[t] point at element rows. */
static void rbc__bfly(int p, double *const *in, double *const *out, const double *tw, double sg,
                      int m)
{
    int j, r, t;
    if (p == 2) {
        double *ar = in[0], *ai = in[0] + m, *br = in[1], *bi = in[1] + m;
        double *o0r = out[0], *o0i = out[0] + m, *o1r = out[1], *o1i = out[1] + m;
        for (j = 0; j < m; ++j) {
            double xr = ar[j], xi = ai[j], yr = br[j], yi = bi[j];
            o0r[j] = xr + yr;
            o0i[j] = xi + yi;
            o1r[j] = xr - yr;
            o1i[j] = xi - yi;
        }
    } else if (p == 4) {
        /* w_4 = -+ i:  X1 = a0 + sg i a1 - a2 - sg i a3 (sg=-1: a0 - i a1 ...) */
        double *a0r = in[0], *a0i = in[0] + m, *a1r = in[1], *a1i = in[1] + m;
        double *a2r = in[2], *a2i = in[2] + m, *a3r = in[3], *a3i = in[3] + m;
        double *o0r = out[0], *o0i = out[0] + m, *o1r = out[1], *o1i = out[1] + m;
        double *o2r = out[2], *o2i = out[2] + m, *o3r = out[3], *o3i = out[3] + m;
        for (j = 0; j < m; ++j) {
            double s02r = a0r[j] + a2r[j], s02i = a0i[j] + a2i[j];
            double d02r = a0r[j] - a2r[j], d02i = a0i[j] - a2i[j];
            double s13r = a1r[j] + a3r[j], s13i = a1i[j] + a3i[j];
            double d13r = a1r[j] - a3r[j], d13i = a1i[j] - a3i[j];
            /* sg i (a1 - a3) = (-sg d13i, sg d13r) */
            o0r[j] = s02r + s13r;
            o0i[j] = s02i + s13i;
            o2r[j] = s02r - s13r;
            o2i[j] = s02i - s13i;
            o1r[j] = d02r - sg * d13i;
            o1i[j] = d02i + sg * d13r;
            o3r[j] = d02r + sg * d13i;
            o3i[j] = d02i - sg * d13r;
        }
    } else if (p == 3) {
        const double s3 = sg * 0.86602540378443864676; /* sg sin(2 pi/3) */
        double *a0r = in[0], *a0i = in[0] + m, *a1r = in[1], *a1i = in[1] + m;
        double *a2r = in[2], *a2i = in[2] + m;
        double *o0r = out[0], *o0i = out[0] + m, *o1r = out[1], *o1i = out[1] + m;
        double *o2r = out[2], *o2i = out[2] + m;
        for (j = 0; j < m; ++j) {
            double t1r = a1r[j] + a2r[j], t1i = a1i[j] + a2i[j];
            double t2r = a1r[j] - a2r[j], t2i = a1i[j] - a2i[j];
            double br = a0r[j] - 0.5 * t1r, bi = a0i[j] - 0.5 * t1i;
            o0r[j] = a0r[j] + t1r;
            o0i[j] = a0i[j] + t1i;
            /* X1 = b + i s3 t2, X2 = b - i s3 t2 */
            o1r[j] = br - s3 * t2i;
            o1i[j] = bi + s3 * t2r;
            o2r[j] = br + s3 * t2i;
            o2i[j] = bi - s3 * t2r;
        }
    } else if (p == 5) {
        const double c1 = 0.30901699437494742410, c2 = -0.80901699437494742410;
        const double s1 = sg * 0.95105651629515357212, s2 = sg * 0.58778525229247312917;
        double *a0r = in[0], *a0i = in[0] + m, *a1r = in[1], *a1i = in[1] + m;
        double *a2r = in[2], *a2i = in[2] + m, *a3r = in[3], *a3i = in[3] + m;
        double *a4r = in[4], *a4i = in[4] + m;
        double *o0r = out[0], *o0i = out[0] + m, *o1r = out[1], *o1i = out[1] + m;
        double *o2r = out[2], *o2i = out[2] + m, *o3r = out[3], *o3i = out[3] + m;
        double *o4r = out[4], *o4i = out[4] + m;
        for (j = 0; j < m; ++j) {
            double t1r = a1r[j] + a4r[j], t1i = a1i[j] + a4i[j];
            double t2r = a2r[j] + a3r[j], t2i = a2i[j] + a3i[j];
            double t3r = a1r[j] - a4r[j], t3i = a1i[j] - a4i[j];
            double t4r = a2r[j] - a3r[j], t4i = a2i[j] - a3i[j];
            double b1r = a0r[j] + c1 * t1r + c2 * t2r, b1i = a0i[j] + c1 * t1i + c2 * t2i;
            double b2r = a0r[j] + c2 * t1r + c1 * t2r, b2i = a0i[j] + c2 * t1i + c1 * t2i;
            double d1r = s1 * t3r + s2 * t4r, d1i = s1 * t3i + s2 * t4i;
            double d2r = s2 * t3r - s1 * t4r, d2i = s2 * t3i - s1 * t4i;
            o0r[j] = a0r[j] + t1r + t2r;
            o0i[j] = a0i[j] + t1i + t2i;
            /* X1 = b1 + i d1, X4 = b1 - i d1, X2 = b2 + i d2, X3 = b2 - i d2 */
            o1r[j] = b1r - d1i;
            o1i[j] = b1i + d1r;
            o4r[j] = b1r + d1i;
            o4i[j] = b1i - d1r;
            o2r[j] = b2r - d2i;
            o2i[j] = b2i + d2r;
            o3r[j] = b2r + d2i;
            o3i[j] = b2i - d2r;
        }
    } else {
        /* direct length-p DFT for a prime p > 5 */
        for (t = 0; t < p; ++t) {
            double *or_ = out[t], *oi = out[t] + m;
            memcpy(or_, in[0], (size_t)m * sizeof(double));
            memcpy(oi, in[0] + m, (size_t)m * sizeof(double));
            for (r = 1; r < p; ++r) {
                long e = ((long)r * t) % p;
                double c = cos(2.0 * RBC__PI * (double)e / p), s = sg * sin(2.0 * RBC__PI * (double)e / p);
                const double *ar = in[r], *ai = in[r] + m;
                for (j = 0; j < m; ++j) {
                    or_[j] += ar[j] * c - ai[j] * s;
                    oi[j] += ar[j] * s + ai[j] * c;
                }
            }
        }
    }
    /* twiddles w_n^{pp t}, t >= 1 */
    for (t = 1; t < p; ++t) {
        double c = tw[2 * (t - 1)], s = sg * tw[2 * (t - 1) + 1];
        if (c != 1.0 || s != 0.0) rbc__cmul_rows(out[t], out[t] + m, c, s, m);
    }
}

/* Transform the n elements in x (each 2*m doubles); y is scratch of the same
   size. inverse = 0: exp(-i...), 1: exp(+i...), unnormalized. */
static void rbc__fft_run(const rbc__fft *f, double *x, double *y, int m, int inverse)
{
    double *src = x, *dst = y, *tmp;
    double *in[RBC__FFT_MAX_DIRECT], *out[RBC__FFT_MAX_DIRECT];
    int ns = f->n, s = 1, st, pp, q, r, t, j;
    const double sg = inverse ? 1.0 : -1.0;
    const size_t el = (size_t)2 * m;
    for (st = 0; st < f->nstages; ++st) {
        const int p = f->radix[st], ms = ns / p;
        const double *tw = f->cs + f->off[st];
        for (pp = 0; pp < ms; ++pp)
            for (q = 0; q < s; ++q) {
                if (p <= RBC__FFT_MAX_DIRECT) {
                    for (r = 0; r < p; ++r) {
                        in[r] = src + el * (size_t)(q + s * (pp + r * ms));
                        out[r] = dst + el * (size_t)(q + s * (p * pp + r));
                    }
                    rbc__bfly(p, in, out, tw + 2 * pp * (p - 1), sg, m);
                    continue;
                }
                /* a prime factor larger than the pointer tables: the same
                   direct DFT, addressing the elements on the fly */
                for (t = 0; t < p; ++t) {
                    double *o = dst + el * (size_t)(q + s * (p * pp + t));
                    memset(o, 0, el * sizeof(double));
                    for (r = 0; r < p; ++r) {
                        const double *a = src + el * (size_t)(q + s * (pp + r * ms));
                        const long e = ((long)r * t) % p;
                        const double c = cos(2.0 * RBC__PI * (double)e / p);
                        const double sn = sg * sin(2.0 * RBC__PI * (double)e / p);
                        for (j = 0; j < m; ++j) {
                            o[j] += a[j] * c - a[j + m] * sn;
                            o[j + m] += a[j] * sn + a[j + m] * c;
                        }
                    }
                    if (t > 0) {
                        const double *w = tw + 2 * (pp * (p - 1) + t - 1);
                        rbc__cmul_rows(o, o + m, w[0], sg * w[1], m);
                    }
                }
            }
        ns = ms;
        s *= p;
        tmp = src;
        src = dst;
        dst = tmp;
    }
    if (src != x) memcpy(x, src, el * (size_t)f->n * sizeof(double));
}

/* >>fluid ----------------------------------------------------------------
   Navier-Stokes (1)-(4) by the Lie scheme (13)-(15), discretized as (16)-(18).

   Unknowns: velocity at the fine nodes (i, j), i = 0..nx-1 (periodic),
   j = 0..ny (walls at j = 0 and j = ny), stored row by row: k = j*nx + i.
   Pressure at the coarse nodes (I, J), I = 0..nx/2-1, J = 0..ny/2, k = J*ncx + I.

   Operators (lumped velocity mass h^2 per node):
     B    : velocity -> coarse, (B u)_I = int q_I div u dx      (divergence)
     B^T  : coarse -> velocity, (B^T p)_k = int p div(phi_k) dx (gradient)
     S    = B_0 B_0^T, B_0 = B restricted to interior velocity nodes
     K    : the P1 stiffness, here the 5-point Laplacian (4 u_ij - neighbours)
*/
struct rbc_fluid {
    rbc__mem mem;
    rbc_fluid_config cfg;
    rbc_fluid_stats stats;
    int nx, ny, ncx, ncy; /* fine cells; coarse nodes in x and in y            */
    int nnode, ncnode;    /* (ny+1)*nx fine nodes, ncy*ncx coarse nodes        */
    double h, t;
    long nstep;
    double *u, *v, *p;  /* velocity (fine), pressure (coarse)                   */
    double *fx, *fy;    /* user/IB force density at fine nodes, N/m^3           */
    double *w[8];       /* fine work arrays                                     */
    double *cwork;      /* coarse work: 2 * ncnode                              */
    double *zbuf[2];    /* FFT buffers: max(2 nx (ny-1), 2 ncx ncy) doubles     */
    /* coarse-triangle weights of the 8 fine triangles of a 2h-square          */
    double tri_w[8][4];
    /* projection operator S in stencil form: s[J][dJ+2][dI+2] = S((dI,J+dJ),(0,J)) */
    double *stencil;
    /* fast solver */
    rbc__fft fft_fine, fft_coarse;
    double *proj_ab;     /* zpbtrf factors, modes 0..ncx/2, (3 x ncy) complex   */
    double *diff_d, *diff_e; /* dpttrf factors, modes 0..nx/2                   */
    /* reference solver */
    double *ref_proj_ab, *ref_diff_ab, *ref_rhs;
    int ref_proj_kd, ref_diff_kd;
    char msg[512];
};

static int rbc__fail(rbc_fluid *f, int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    rbc__vformat(f->msg, sizeof f->msg, fmt, ap);
    va_end(ap);
    return code;
}

RBC_IB_DEF rbc_fluid_config rbc_fluid_config_init(void)
{
    rbc_fluid_config c;
    memset(&c, 0, sizeof c);
    c.length = 20e-6;
    c.height = 20e-6;
    c.nx = 160;
    c.ny = 160;
    c.density = 1000.0;
    c.viscosity = 1.2e-3;
    c.dt = 1e-6;
    c.wall_speed_bottom = 0.0;
    c.wall_speed_top = 0.0;
    c.body_force_x = 0.0;
    c.body_force_y = 0.0;
    c.solver = RBC_SOLVER_FFT;
    c.cfl_max = 0.5;
    c.max_substeps = 1000;
    return c;
}

static int rbc__isfinite(double x) { return x == x && x - x == 0.0; }

static int rbc__check_config(const rbc_fluid_config *c, char *msg, size_t n)
{
#define RBC__REQUIRE(cond, ...)                \
    do {                                      \
        if (!(cond)) {                        \
            rbc__format(msg, n, __VA_ARGS__); \
            return RBC_ERROR_INVALID_ARGUMENT; \
        }                                     \
    } while (0)
    RBC__REQUIRE(rbc__isfinite(c->length) && c->length > 0,
                 "rbc_fluid_config.length = %g m: must be finite and > 0", c->length);
    RBC__REQUIRE(rbc__isfinite(c->height) && c->height > 0,
                 "rbc_fluid_config.height = %g m: must be finite and > 0", c->height);
    RBC__REQUIRE(c->nx >= 10 && c->nx % 2 == 0 && c->nx <= 1 << 16,
                 "rbc_fluid_config.nx = %d: must be even, in [10, 65536]", c->nx);
    RBC__REQUIRE(c->ny >= 4 && c->ny % 2 == 0 && c->ny <= 1 << 16,
                 "rbc_fluid_config.ny = %d: must be even, in [4, 65536]", c->ny);
    RBC__REQUIRE(fabs(c->length / c->nx - c->height / c->ny) <= 1e-9 * (c->length / c->nx),
                 "rbc_fluid_config: cells must be square, but length/nx = %g m and height/ny = %g m",
                 c->length / c->nx, c->height / c->ny);
    RBC__REQUIRE(rbc__isfinite(c->density) && c->density > 0,
                 "rbc_fluid_config.density = %g kg/m^3: must be finite and > 0", c->density);
    RBC__REQUIRE(rbc__isfinite(c->viscosity) && c->viscosity > 0,
                 "rbc_fluid_config.viscosity = %g Pa s: must be finite and > 0", c->viscosity);
    RBC__REQUIRE(rbc__isfinite(c->dt) && c->dt > 0,
                 "rbc_fluid_config.dt = %g s: must be finite and > 0", c->dt);
    RBC__REQUIRE(rbc__isfinite(c->wall_speed_bottom),
                 "rbc_fluid_config.wall_speed_bottom = %g m/s: must be finite", c->wall_speed_bottom);
    RBC__REQUIRE(rbc__isfinite(c->wall_speed_top),
                 "rbc_fluid_config.wall_speed_top = %g m/s: must be finite", c->wall_speed_top);
    RBC__REQUIRE(rbc__isfinite(c->body_force_x) && rbc__isfinite(c->body_force_y),
                 "rbc_fluid_config.body_force = (%g, %g) N/m^3: must be finite", c->body_force_x,
                 c->body_force_y);
    RBC__REQUIRE(c->solver == RBC_SOLVER_FFT || c->solver == RBC_SOLVER_BANDED,
                 "rbc_fluid_config.solver = %d: must be RBC_SOLVER_FFT (0) or RBC_SOLVER_BANDED (1)",
                 (int)c->solver);
    RBC__REQUIRE(rbc__isfinite(c->cfl_max) && c->cfl_max > 0 && c->cfl_max <= 0.7,
                 "rbc_fluid_config.cfl_max = %g: must be in (0, 0.7] (stability needs < 1/sqrt(2))",
                 c->cfl_max);
    RBC__REQUIRE(c->max_substeps >= 1, "rbc_fluid_config.max_substeps = %d: must be >= 1",
                 c->max_substeps);
#undef RBC__REQUIRE
    return RBC_SUCCESS;
}

/* >>mesh -----------------------------------------------------------------
   The 8 fine triangles of the coarse square [2I, 2I+2] x [2J, 2J+2]: fine
   square (di, dj) in {0,1}^2, lower triangle L = (a, b, d) below the diagonal
   or upper U = (a, d, c). Since div u is constant on a fine triangle and a
   coarse basis function q is linear on it,
       int_T q div u = |T| div u(T) q(centroid of T),
   so B needs q at the 8 centroids: the barycentric coordinates of the
   centroid in its coarse triangle, weights to the coarse corners
   A = (I,J), B = (I+1,J), C = (I,J+1), D = (I+1,J+1). Index t = 2*(2 dj + di) + upper. */
static void rbc__mesh_weights(double w[8][4])
{
    int di, dj, up;
    for (dj = 0; dj < 2; ++dj)
        for (di = 0; di < 2; ++di)
            for (up = 0; up < 2; ++up) {
                int t = 2 * (2 * dj + di) + up;
                /* centroid in fine-local coords: L (2/3, 1/3), U (1/3, 2/3) */
                double xi = (di + (up ? 1.0 / 3.0 : 2.0 / 3.0)) / 2.0;
                double eta = (dj + (up ? 2.0 / 3.0 : 1.0 / 3.0)) / 2.0;
                w[t][0] = w[t][1] = w[t][2] = w[t][3] = 0.0;
                if (xi >= eta) { /* coarse lower triangle A, B, D */
                    w[t][0] = 1.0 - xi;
                    w[t][1] = xi - eta;
                    w[t][3] = eta;
                } else { /* coarse upper triangle A, D, C */
                    w[t][0] = 1.0 - eta;
                    w[t][3] = xi;
                    w[t][2] = eta - xi;
                }
            }
}

/* d = B(u, v): d_I = sum_T |T| div(u)_T q_I(centroid_T).
   On L (a,b,d): du/dx = (u_b - u_a)/h, dv/dy = (v_d - v_b)/h.
   On U (a,d,c): du/dx = (u_d - u_c)/h, dv/dy = (v_c - v_a)/h.  |T| = h^2/2. */
static void rbc__apply_div(const rbc_fluid *f, const double *u, const double *v, double *d)
{
    const int nx = f->nx, ncx = f->ncx, ncj = f->ncy - 1;
    const double half_h = 0.5 * f->h; /* |T| / h */
    int I, J, k;
    memset(d, 0, (size_t)f->ncnode * sizeof(double));
    for (J = 0; J < ncj; ++J)
        for (I = 0; I < ncx; ++I) {
            const int I1 = I + 1 == ncx ? 0 : I + 1;
            const int cA = J * ncx + I, cB = J * ncx + I1, cC = cA + ncx, cD = cB + ncx;
            double sA = 0, sB = 0, sC = 0, sD = 0;
            for (k = 0; k < 4; ++k) {
                const int di = k & 1, dj = k >> 1;
                const int fi = 2 * I + di, fj = 2 * J + dj;
                const int fi1 = fi + 1 == nx ? 0 : fi + 1;
                const int a = fj * nx + fi, b = fj * nx + fi1, c = a + nx, dd = b + nx;
                const double divL = half_h * ((u[b] - u[a]) + (v[dd] - v[b]));
                const double divU = half_h * ((u[dd] - u[c]) + (v[c] - v[a]));
                const double *wL = f->tri_w[2 * k], *wU = f->tri_w[2 * k + 1];
                sA += wL[0] * divL + wU[0] * divU;
                sB += wL[1] * divL + wU[1] * divU;
                sC += wL[2] * divL + wU[2] * divU;
                sD += wL[3] * divL + wU[3] * divU;
            }
            d[cA] += sA;
            d[cB] += sB;
            d[cC] += sC;
            d[cD] += sD;
        }
}

/* (gx, gy) = B^T p at the interior fine nodes (wall rows set to 0): the exact
   transpose of rbc__apply_div, term by term. grad(lambda) on L: a (-1,0),
   b (1,-1), d (0,1); on U: a (0,-1), d (1,0), c (-1,1), all over h. */
static void rbc__apply_grad(const rbc_fluid *f, const double *p, double *gx, double *gy)
{
    const int nx = f->nx, ny = f->ny, ncx = f->ncx, ncj = f->ncy - 1;
    const double half_h = 0.5 * f->h; /* |T| / h */
    int I, J, k;
    memset(gx, 0, (size_t)f->nnode * sizeof(double));
    memset(gy, 0, (size_t)f->nnode * sizeof(double));
    for (J = 0; J < ncj; ++J)
        for (I = 0; I < ncx; ++I) {
            const int I1 = I + 1 == ncx ? 0 : I + 1;
            const int cA = J * ncx + I, cB = J * ncx + I1, cC = cA + ncx, cD = cB + ncx;
            const double pA = p[cA], pB = p[cB], pC = p[cC], pD = p[cD];
            for (k = 0; k < 4; ++k) {
                const int di = k & 1, dj = k >> 1;
                const int fi = 2 * I + di, fj = 2 * J + dj;
                const int fi1 = fi + 1 == nx ? 0 : fi + 1;
                const int a = fj * nx + fi, b = fj * nx + fi1, c = a + nx, dd = b + nx;
                const double *wL = f->tri_w[2 * k], *wU = f->tri_w[2 * k + 1];
                /* |T| p(centroid) / h */
                const double qL = half_h * (wL[0] * pA + wL[1] * pB + wL[2] * pC + wL[3] * pD);
                const double qU = half_h * (wU[0] * pA + wU[1] * pB + wU[2] * pC + wU[3] * pD);
                gx[a] -= qL;
                gx[b] += qL;
                gy[b] -= qL;
                gy[dd] += qL;
                gy[a] -= qU;
                gx[dd] += qU;
                gx[c] -= qU;
                gy[c] += qU;
            }
        }
    memset(gx, 0, (size_t)nx * sizeof(double));
    memset(gy, 0, (size_t)nx * sizeof(double));
    memset(gx + (size_t)ny * nx, 0, (size_t)nx * sizeof(double));
    memset(gy + (size_t)ny * nx, 0, (size_t)nx * sizeof(double));
}

/* Probe S = B_0 B_0^T: S is invariant under a shift by one coarse cell in x
   and its stencil reaches two coarse cells in each direction, so unit sources
   at (0, J) for all J = r (mod 5) do not overlap; five probes give every
   column. s[J][dJ+2][dI+2] = S((dI mod ncx, J+dJ), (0, J)). */
static void rbc__probe_stencil(rbc_fluid *f)
{
    const int ncx = f->ncx, ncy = f->ncy;
    double *e = f->cwork, *r = f->cwork + f->ncnode;
    int res, J, dJ, dI;
    for (res = 0; res < 5; ++res) {
        memset(e, 0, (size_t)f->ncnode * sizeof(double));
        for (J = res; J < ncy; J += 5) e[J * ncx] = 1.0;
        rbc__apply_grad(f, e, f->w[0], f->w[1]);
        rbc__apply_div(f, f->w[0], f->w[1], r);
        for (J = res; J < ncy; J += 5)
            for (dJ = -2; dJ <= 2; ++dJ)
                for (dI = -2; dI <= 2; ++dI) {
                    const int Jr = J + dJ, Ir = (dI + ncx) % ncx;
                    f->stencil[(J * 5 + dJ + 2) * 5 + dI + 2] =
                        (Jr >= 0 && Jr < ncy) ? r[Jr * ncx + Ir] : 0.0;
                }
    }
}

/* >>projection -----------------------------------------------------------
   Degenerate quasi-Stokes step (16) with the lumped mass h^2:
       rho h^2 (u' - u^n)/dt = B_0^T p,   B u' = 0,   u' = g^{n+1} on the walls.
   Put the wall values g^{n+1} into u^n (call it u~), then
       S psi = B u~,   u' = u~ - B_0^T psi,   p = -(rho h^2/dt) psi,
   the Euclidean orthogonal projection of u~ onto discretely divergence-free
   fields. S is singular only for constants (B_0^T 1 = 0 since every interior
   test function vanishes on the walls; P1-iso-P2/P1 is inf-sup stable), and
   the right-hand side is compatible because 1^T B u~ = boundary flux = 0.

   Fast solve: S commutes with x-shifts of 2h, so a length-ncx DFT in x
   splits it into ncx Hermitian pentadiagonal systems in J,
       S_k(J', J) = sum_dI s(J', J, dI) exp(-i 2 pi k dI / ncx),
   factored once by zpbtrf. Mode k = 0 is the singular one: its row and
   column J = 0 are replaced by the identity (psi pinned there), the rest is
   the exact system. Data are real, so modes k > ncx/2 are the conjugates of
   ncx - k. */
static int rbc__proj_factor_fast(rbc_fluid *f)
{
    const int ncx = f->ncx, ncy = f->ncy, nmode = ncx / 2 + 1;
    const rbc__lint n = ncy, kd = 2, ldab = 3;
    int k, J, dJ, dI;
    for (k = 0; k < nmode; ++k) {
        double *ab = f->proj_ab + (size_t)k * 2 * 3 * ncy;
        rbc__lint info = 0;
        memset(ab, 0, (size_t)2 * 3 * ncy * sizeof(double));
        for (J = 0; J < ncy; ++J)          /* column */
            for (dJ = -2; dJ <= 0; ++dJ) { /* row J + dJ <= J */
                double re = 0, im = 0;
                if (J + dJ < 0) continue;
                for (dI = -2; dI <= 2; ++dI) {
                    double s = f->stencil[(J * 5 + dJ + 2) * 5 + dI + 2];
                    double ang = -2.0 * RBC__PI * (double)k * dI / ncx;
                    re += s * cos(ang);
                    im += s * sin(ang);
                }
                if (k == 0 && (J == 0 || J + dJ == 0)) {
                    re = (dJ == 0) ? 1.0 : 0.0;
                    im = 0.0;
                }
                ab[2 * ((2 + dJ) + 3 * J)] = re;
                ab[2 * ((2 + dJ) + 3 * J) + 1] = im;
            }
        zpbtrf_("U", &n, &kd, ab, &ldab, &info, 1);
        if (info != 0)
            return rbc__fail(f, RBC_ERROR_LAPACK,
                             "zpbtrf failed (info = %d) for pressure mode k = %d of %d",
                             (int)info, k, ncx);
        (void)ldab;
    }
    return RBC_SUCCESS;
}

static int rbc__proj_solve_fast(rbc_fluid *f, double *rhs_psi)
{
    const int ncx = f->ncx, ncy = f->ncy, nmode = ncx / 2 + 1;
    const rbc__lint n = ncy, kd = 2, ldab = 3, nrhs = 1;
    double *z = f->zbuf[0], *y = f->zbuf[1], *b = f->cwork + f->ncnode;
    int I, J, k;
    for (I = 0; I < ncx; ++I) {
        double *zr = z + (size_t)2 * ncy * I, *zi = zr + ncy;
        for (J = 0; J < ncy; ++J) {
            zr[J] = rhs_psi[J * ncx + I];
            zi[J] = 0.0;
        }
    }
    rbc__fft_run(&f->fft_coarse, z, y, ncy, 0);
    for (k = 0; k < nmode; ++k) {
        double *zr = z + (size_t)2 * ncy * k, *zi = zr + ncy;
        const double *ab = f->proj_ab + (size_t)k * 2 * 3 * ncy;
        rbc__lint info = 0;
        for (J = 0; J < ncy; ++J) {
            b[2 * J] = zr[J];
            b[2 * J + 1] = zi[J];
        }
        if (k == 0) b[0] = b[1] = 0.0;
        zpbtrs_("U", &n, &kd, &nrhs, ab, &ldab, b, &n, &info, 1);
        if (info != 0)
            return rbc__fail(f, RBC_ERROR_LAPACK, "zpbtrs failed (info = %d) for pressure mode %d",
                             (int)info, k);
        for (J = 0; J < ncy; ++J) {
            zr[J] = b[2 * J];
            zi[J] = b[2 * J + 1];
        }
    }
    for (k = nmode; k < ncx; ++k) {
        double *zr = z + (size_t)2 * ncy * k, *zi = zr + ncy;
        const double *cr = z + (size_t)2 * ncy * (ncx - k), *ci = cr + ncy;
        for (J = 0; J < ncy; ++J) {
            zr[J] = cr[J];
            zi[J] = -ci[J];
        }
    }
    rbc__fft_run(&f->fft_coarse, z, y, ncy, 1);
    for (I = 0; I < ncx; ++I) {
        const double *zr = z + (size_t)2 * ncy * I;
        for (J = 0; J < ncy; ++J) rhs_psi[J * ncx + I] = zr[J] / ncx;
    }
    return RBC_SUCCESS;
}

/* Reference: S as one 2-D band matrix, unknown index J*ncx + I (x fastest);
   the periodic wrap widens the band to kd = 3 ncx - 1. Node 0 pinned. */
static int rbc__proj_ref_kd(const rbc_fluid *f)
{
    const int ncx = f->ncx;
    int I, dI, dJ, kd = 0;
    for (I = 0; I < ncx; ++I)
        for (dJ = -2; dJ <= 2; ++dJ)
            for (dI = -2; dI <= 2; ++dI) {
                int Ir = ((I + dI) % ncx + ncx) % ncx;
                int diff = abs(dJ * ncx + Ir - I);
                if (diff > kd) kd = diff;
            }
    return kd;
}

static int rbc__proj_factor_ref(rbc_fluid *f)
{
    const int ncx = f->ncx, ncy = f->ncy, kd = f->ref_proj_kd;
    const rbc__lint n = (rbc__lint)ncx * ncy, lkd = kd, ldab = kd + 1;
    double *ab = f->ref_proj_ab;
    int I, J, dI, dJ;
    rbc__lint info = 0;
    memset(ab, 0, (size_t)(kd + 1) * n * sizeof(double));
    for (J = 0; J < ncy; ++J)
        for (I = 0; I < ncx; ++I) {
            const long col = (long)J * ncx + I;
            for (dJ = -2; dJ <= 2; ++dJ)
                for (dI = -2; dI <= 2; ++dI) {
                    const int Jr = J + dJ, Ir = ((I + dI) % ncx + ncx) % ncx;
                    long row;
                    double s;
                    if (Jr < 0 || Jr >= ncy) continue;
                    row = (long)Jr * ncx + Ir;
                    if (row > col) continue;
                    s = f->stencil[(J * 5 + dJ + 2) * 5 + dI + 2];
                    if (row == 0 || col == 0) s = (row == col) ? 1.0 : 0.0;
                    ab[(size_t)(kd + row - col) + (size_t)(kd + 1) * col] += s;
                }
        }
    /* the pinned diagonal may have been accumulated from several aliases */
    ab[(size_t)kd] = 1.0;
    dpbtrf_("U", &n, &lkd, ab, &ldab, &info, 1);
    if (info != 0)
        return rbc__fail(f, RBC_ERROR_LAPACK, "dpbtrf failed (info = %d) for the reference pressure matrix",
                         (int)info);
    return RBC_SUCCESS;
}

static int rbc__proj_solve_ref(rbc_fluid *f, double *rhs_psi)
{
    const rbc__lint n = (rbc__lint)f->ncnode, kd = f->ref_proj_kd, ldab = f->ref_proj_kd + 1, nrhs = 1;
    rbc__lint info = 0;
    rhs_psi[0] = 0.0;
    dpbtrs_("U", &n, &kd, &nrhs, f->ref_proj_ab, &ldab, rhs_psi, &n, &info, 1);
    if (info != 0)
        return rbc__fail(f, RBC_ERROR_LAPACK, "dpbtrs failed (info = %d) for the reference pressure", (int)info);
    return RBC_SUCCESS;
}

static void rbc__set_walls(rbc_fluid *f, double *u, double *v)
{
    const int nx = f->nx, ny = f->ny;
    int i;
    for (i = 0; i < nx; ++i) {
        u[i] = f->cfg.wall_speed_bottom;
        v[i] = 0.0;
        u[(size_t)ny * nx + i] = f->cfg.wall_speed_top;
        v[(size_t)ny * nx + i] = 0.0;
    }
}

RBC_IB_DEF int rbc_fluid_project(rbc_fluid *f)
{
    double *psi = f->cwork, *gx = f->w[0], *gy = f->w[1];
    const double scale = -f->cfg.density * f->h * f->h / f->cfg.dt;
    double wsum = 0, mean = 0;
    int k, J, I, rc;
    rbc__set_walls(f, f->u, f->v);
    rbc__apply_div(f, f->u, f->v, psi);
    rc = (f->cfg.solver == RBC_SOLVER_FFT) ? rbc__proj_solve_fast(f, psi) : rbc__proj_solve_ref(f, psi);
    if (rc != RBC_SUCCESS) return rc;
    rbc__apply_grad(f, psi, gx, gy);
    for (k = 0; k < f->nnode; ++k) {
        f->u[k] -= gx[k];
        f->v[k] -= gy[k];
    }
    /* pressure, zero mean in the trapezoidal rule of T_2h */
    for (J = 0; J < f->ncy; ++J) {
        const double wJ = (J == 0 || J == f->ncy - 1) ? 0.5 : 1.0;
        for (I = 0; I < f->ncx; ++I) {
            mean += wJ * psi[J * f->ncx + I];
            wsum += wJ;
        }
    }
    mean /= wsum;
    for (k = 0; k < f->ncnode; ++k) f->p[k] = scale * (psi[k] - mean);
    return RBC_SUCCESS;
}

/* >>advection ------------------------------------------------------------
   Sub-step (17): transport each velocity component phi by the frozen,
   discretely divergence-free field V = u' over (t^n, t^{n+1}):
       phi_t + V.grad phi = 0.
   Wave-like equation method (Dean & Glowinski): differentiating in time and
   using div V = 0,
       phi_tt - div((V.grad phi) V) = 0,  phi(t^n) = u',  phi_t(t^n) = -V.grad u'.
   Weak form with P1 and the lumped mass M = h^2 I:
       M phi'' + A_V phi = 0,   (A_V)_ij = int (V.grad l_j)(V.grad l_i) dx,
       M phi'(0) = -b,          b_i = int (V.grad phi^0) l_i dx.
   Centred explicit scheme with tau = dt/Q:
       phi^1     = phi^0 - tau M^-1 b - tau^2/2 M^-1 A_V phi^0,
       phi^{q+1} = 2 phi^q - phi^{q-1} - tau^2 M^-1 A_V phi^q.
   On a triangle with vertex velocities V_0..V_2 (sum V_s), exactly for P1 V:
       int_T V V^T = |T|/12 (sum_k V_k V_k^T + V_s V_s^T),
       int_T V l_k = |T|/12 (V_s + V_k).
   The leapfrog conserves its own energy |phi'|^2_M + phi.A_V phi. V is
   divergence-free only against the coarse pressure space, so the discrete
   transport term keeps a non-skew part of size O(h |grad^2 V|): advection
   ALONE, repeated over many steps, can slowly amplify a grid-scale field.
   In the full Lie step the diffusion (18) removes far more (cell Reynolds
   number |u| h/nu ~ 1e-3 in the paper's flows); the energy test checks it. */

typedef struct rbc__tri {
    int k[3];
    double gx[3], gy[3]; /* h * grad(lambda) */
} rbc__tri;

/* a += A_V phi, and b += int (V.grad phi) l (if b != NULL), for two
   components at once (they share V), on one triangle. */
static void rbc__advect_tri(const rbc__tri *T, double c, double ih, const double *Vx,
                            const double *Vy, const double *p0, const double *p1, double *a0,
                            double *a1, double *b0, double *b1)
{
    const int k0 = T->k[0], k1 = T->k[1], k2 = T->k[2];
    const double vx0 = Vx[k0], vx1 = Vx[k1], vx2 = Vx[k2];
    const double vy0 = Vy[k0], vy1 = Vy[k1], vy2 = Vy[k2];
    const double sx = vx0 + vx1 + vx2, sy = vy0 + vy1 + vy2;
    const double kxx = c * (vx0 * vx0 + vx1 * vx1 + vx2 * vx2 + sx * sx);
    const double kxy = c * (vx0 * vy0 + vx1 * vy1 + vx2 * vy2 + sx * sy);
    const double kyy = c * (vy0 * vy0 + vy1 * vy1 + vy2 * vy2 + sy * sy);
    int comp, m;
    for (comp = 0; comp < 2; ++comp) {
        const double *ph = comp ? p1 : p0;
        double *a = comp ? a1 : a0, *b = comp ? b1 : b0;
        const double f0 = ph[k0], f1 = ph[k1], f2 = ph[k2];
        const double gx = ih * (T->gx[0] * f0 + T->gx[1] * f1 + T->gx[2] * f2);
        const double gy = ih * (T->gy[0] * f0 + T->gy[1] * f1 + T->gy[2] * f2);
        const double wx = kxx * gx + kxy * gy, wy = kxy * gx + kyy * gy;
        for (m = 0; m < 3; ++m) a[T->k[m]] += ih * (T->gx[m] * wx + T->gy[m] * wy);
        if (b) {
            const double vg = sx * gx + sy * gy;
            b[k0] += c * (vg + vx0 * gx + vy0 * gy);
            b[k1] += c * (vg + vx1 * gx + vy1 * gy);
            b[k2] += c * (vg + vx2 * gx + vy2 * gy);
        }
    }
}

static void rbc__advect_operator(const rbc_fluid *f, const double *Vx, const double *Vy,
                                 const double *p0, const double *p1, double *a0, double *a1,
                                 double *b0, double *b1)
{
    const int nx = f->nx, ny = f->ny;
    const double h = f->h, c = h * h / 24.0, ih = 1.0 / h; /* |T|/12 = h^2/24 */
    int i, j;
    rbc__tri L, U;
    L.gx[0] = -1; L.gx[1] = 1; L.gx[2] = 0;
    L.gy[0] = 0;  L.gy[1] = -1; L.gy[2] = 1;
    U.gx[0] = 0;  U.gx[1] = 1; U.gx[2] = -1;
    U.gy[0] = -1; U.gy[1] = 0; U.gy[2] = 1;
    memset(a0, 0, (size_t)f->nnode * sizeof(double));
    memset(a1, 0, (size_t)f->nnode * sizeof(double));
    if (b0) {
        memset(b0, 0, (size_t)f->nnode * sizeof(double));
        memset(b1, 0, (size_t)f->nnode * sizeof(double));
    }
    for (j = 0; j < ny; ++j)
        for (i = 0; i < nx; ++i) {
            const int ip = i + 1 == nx ? 0 : i + 1;
            const int ka = j * nx + i, kb = j * nx + ip, kc = ka + nx, kd = kb + nx;
            L.k[0] = ka; L.k[1] = kb; L.k[2] = kd;
            U.k[0] = ka; U.k[1] = kd; U.k[2] = kc;
            rbc__advect_tri(&L, c, ih, Vx, Vy, p0, p1, a0, a1, b0, b1);
            rbc__advect_tri(&U, c, ih, Vx, Vy, p0, p1, a0, a1, b0, b1);
        }
}

/* Advect (phx, phy) in place by the frozen field V with Q sub-steps; wall
   rows are left as they are (Dirichlet). V may alias phx/phy: it is read
   until the last sub-step and the result is copied in at the end. */
static void rbc__advect_by(rbc_fluid *f, const double *Vx, const double *Vy, double *phx,
                           double *phy, int Q)
{
    const double h = f->h, tau = f->cfg.dt / Q;
    const double cb = tau / (h * h), ca = tau * tau / (h * h);
    double *px0 = f->w[0], *py0 = f->w[1], *px1 = f->w[2], *py1 = f->w[3];
    double *ax = f->w[4], *ay = f->w[5], *bx = f->w[6], *by = f->w[7];
    const size_t lo = (size_t)f->nx, hi = (size_t)f->ny * f->nx; /* interior nodes */
    size_t k;
    int q;
    memcpy(px0, phx, (size_t)f->nnode * sizeof(double));
    memcpy(py0, phy, (size_t)f->nnode * sizeof(double));
    memcpy(px1, phx, (size_t)f->nnode * sizeof(double));
    memcpy(py1, phy, (size_t)f->nnode * sizeof(double));
    rbc__advect_operator(f, Vx, Vy, px0, py0, ax, ay, bx, by);
    for (k = lo; k < hi; ++k) {
        px1[k] = px0[k] - cb * bx[k] - 0.5 * ca * ax[k];
        py1[k] = py0[k] - cb * by[k] - 0.5 * ca * ay[k];
    }
    for (q = 1; q < Q; ++q) {
        double *t;
        rbc__advect_operator(f, Vx, Vy, px1, py1, ax, ay, NULL, NULL);
        for (k = lo; k < hi; ++k) {
            px0[k] = 2.0 * px1[k] - px0[k] - ca * ax[k];
            py0[k] = 2.0 * py1[k] - py0[k] - ca * ay[k];
        }
        t = px0; px0 = px1; px1 = t;
        t = py0; py0 = py1; py1 = t;
    }
    memcpy(phx + lo, px1 + lo, (hi - lo) * sizeof(double));
    memcpy(phy + lo, py1 + lo, (hi - lo) * sizeof(double));
}

/* Sub-step count for the field V: Q = ceil(|V|max dt / (cfl_max h)). */
static int rbc__advect_substeps(rbc_fluid *f, const double *Vx, const double *Vy, int *Q)
{
    const int nx = f->nx;
    double vmax2 = 0, vmax;
    int k;
    for (k = 0; k < f->nnode; ++k) {
        const double s = Vx[k] * Vx[k] + Vy[k] * Vy[k];
        if (!(s <= 1e300)) /* NaN or Inf */
            return rbc__fail(f, RBC_ERROR_NONFINITE,
                             "non-finite velocity at node (i=%d, j=%d) at step %ld", k % nx, k / nx,
                             f->nstep);
        if (s > vmax2) vmax2 = s;
    }
    vmax = sqrt(vmax2);
    f->stats.max_speed = vmax;
    f->stats.cfl = vmax * f->cfg.dt / f->h;
    /* the 1e-12 keeps an exact multiple (CFL 5 at 0.5) from rounding up */
    *Q = (int)ceil(f->stats.cfl / f->cfg.cfl_max * (1.0 - 1e-12));
    if (*Q < 1) *Q = 1;
    if (*Q > f->cfg.max_substeps)
        return rbc__fail(f, RBC_ERROR_CFL,
                         "advection CFL |V|max dt/h = %g needs %d sub-steps at cfl_max = %g, more than "
                         "max_substeps = %d (|V|max = %g m/s)",
                         f->stats.cfl, *Q, f->cfg.cfl_max, f->cfg.max_substeps, vmax);
    f->stats.advection_substeps = *Q;
    return RBC_SUCCESS;
}

RBC_IB_DEF int rbc_fluid_advect(rbc_fluid *f)
{
    int Q = 1, rc = rbc__advect_substeps(f, f->u, f->v, &Q);
    if (rc != RBC_SUCCESS) return rc;
    if (f->stats.max_speed > 0.0) rbc__advect_by(f, f->u, f->v, f->u, f->v, Q);
    return RBC_SUCCESS;
}

/* >>diffusion ------------------------------------------------------------
   Sub-step (18), backward Euler with the lumped mass:
       (alpha I + mu K) u^{n+1} = alpha u'' + h^2 f,   alpha = rho h^2/dt,
   on the interior nodes, u^{n+1} = g on the walls (moved to the right side).
   K is the 5-point Laplacian. Fast solve: DFT in x (length nx) turns it into
   one real SPD tridiagonal system per mode,
       diag = alpha + mu (2 - 2 cos(2 pi k/nx)) + 2 mu,   off-diag = -mu,
   factored once by dpttrf (modes k and nx-k share it). The two velocity
   components ride together as the real and imaginary part of one complex
   field (the matrix is real), so one complex FFT serves both. */
static int rbc__diff_factor_fast(rbc_fluid *f)
{
    const int nx = f->nx, m = f->ny - 1, nmode = nx / 2 + 1;
    const double alpha = f->cfg.density * f->h * f->h / f->cfg.dt, mu = f->cfg.viscosity;
    const rbc__lint n = m;
    int k, j;
    for (k = 0; k < nmode; ++k) {
        double *d = f->diff_d + (size_t)k * m, *e = f->diff_e + (size_t)k * m;
        const double lam = 2.0 - 2.0 * cos(2.0 * RBC__PI * k / nx);
        rbc__lint info = 0;
        for (j = 0; j < m; ++j) {
            d[j] = alpha + mu * (lam + 2.0);
            e[j] = -mu;
        }
        dpttrf_(&n, d, e, &info);
        if (info != 0)
            return rbc__fail(f, RBC_ERROR_LAPACK, "dpttrf failed (info = %d) for diffusion mode %d",
                             (int)info, k);
    }
    return RBC_SUCCESS;
}

/* Fill rhs (interior rows j = 1..ny-1) of both components into (ru, rv),
   addressed as ru[(j-1) + (size_t)i * stride]. */
static void rbc__diff_rhs(const rbc_fluid *f, double *ru, double *rv, size_t istride, size_t jstride)
{
    const int nx = f->nx, ny = f->ny;
    const double alpha = f->cfg.density * f->h * f->h / f->cfg.dt, mu = f->cfg.viscosity;
    const double h2 = f->h * f->h;
    const double gxb = h2 * f->cfg.body_force_x, gyb = h2 * f->cfg.body_force_y;
    int i, j;
    for (j = 1; j < ny; ++j) {
        const double wall = (j == 1 ? mu * f->cfg.wall_speed_bottom : 0.0) +
                            (j == ny - 1 ? mu * f->cfg.wall_speed_top : 0.0);
        for (i = 0; i < nx; ++i) {
            const size_t k = (size_t)j * nx + i, o = (size_t)(j - 1) * jstride + (size_t)i * istride;
            ru[o] = alpha * f->u[k] + h2 * f->fx[k] + gxb + wall;
            rv[o] = alpha * f->v[k] + h2 * f->fy[k] + gyb;
        }
    }
}

static int rbc__diff_solve_fast(rbc_fluid *f)
{
    const int nx = f->nx, ny = f->ny, m = ny - 1;
    const rbc__lint n = m, nrhs = 2, ldb = m;
    double *z = f->zbuf[0], *y = f->zbuf[1];
    const double inv = 1.0 / nx;
    int i, j, k;
    rbc__diff_rhs(f, z, z + m, (size_t)2 * m, 1);
    rbc__fft_run(&f->fft_fine, z, y, m, 0);
    for (k = 0; k < nx; ++k) {
        const int kk = k <= nx / 2 ? k : nx - k;
        rbc__lint info = 0;
        dpttrs_(&n, &nrhs, f->diff_d + (size_t)kk * m, f->diff_e + (size_t)kk * m,
                z + (size_t)2 * m * k, &ldb, &info);
        if (info != 0)
            return rbc__fail(f, RBC_ERROR_LAPACK, "dpttrs failed (info = %d) for diffusion mode %d",
                             (int)info, k);
    }
    rbc__fft_run(&f->fft_fine, z, y, m, 1);
    for (j = 1; j < ny; ++j)
        for (i = 0; i < nx; ++i) {
            const double *zr = z + (size_t)2 * m * i;
            f->u[(size_t)j * nx + i] = zr[j - 1] * inv;
            f->v[(size_t)j * nx + i] = zr[m + j - 1] * inv;
        }
    return RBC_SUCCESS;
}

/* Reference: assemble alpha M + mu K from element matrices
   int_T grad l_a . grad l_b (not from the 5-point formula, so that the fast
   solver's stencil is checked against the FE definition), unknown index
   (j-1)*nx + i, one dpbtrf. */
static int rbc__diff_factor_ref(rbc_fluid *f)
{
    const int nx = f->nx, ny = f->ny, kd = f->ref_diff_kd;
    const rbc__lint n = (rbc__lint)nx * (ny - 1), lkd = kd, ldab = kd + 1;
    const double alpha = f->cfg.density * f->h * f->h / f->cfg.dt, mu = f->cfg.viscosity;
    double *ab = f->ref_diff_ab;
    /* h*grad(lambda) on L (a,b,d) and U (a,d,c) */
    static const double gL[3][2] = {{-1, 0}, {1, -1}, {0, 1}};
    static const double gU[3][2] = {{0, -1}, {1, 0}, {-1, 1}};
    int i, j, t, r, s;
    rbc__lint info = 0;
    memset(ab, 0, (size_t)(kd + 1) * n * sizeof(double));
    for (j = 0; j < ny; ++j)
        for (i = 0; i < nx; ++i) {
            const int ip = i + 1 == nx ? 0 : i + 1;
            for (t = 0; t < 2; ++t) {
                int node[3][2];
                const double(*g)[2] = t ? gU : gL;
                node[0][0] = i; node[0][1] = j;
                if (!t) { node[1][0] = ip; node[1][1] = j; node[2][0] = ip; node[2][1] = j + 1; }
                else    { node[1][0] = ip; node[1][1] = j + 1; node[2][0] = i; node[2][1] = j + 1; }
                for (r = 0; r < 3; ++r)
                    for (s = 0; s < 3; ++s) {
                        long row, col;
                        /* |T| grad.grad = (h^2/2)(g_r.g_s)/h^2 */
                        const double kval = 0.5 * (g[r][0] * g[s][0] + g[r][1] * g[s][1]);
                        if (node[r][1] == 0 || node[r][1] == ny || node[s][1] == 0 || node[s][1] == ny)
                            continue; /* wall rows are Dirichlet */
                        row = (long)(node[r][1] - 1) * nx + node[r][0];
                        col = (long)(node[s][1] - 1) * nx + node[s][0];
                        if (row > col) continue;
                        RBC_ASSERT(col - row <= kd);
                        ab[(size_t)(kd + row - col) + (size_t)(kd + 1) * col] += mu * kval;
                    }
            }
        }
    for (j = 0; j < n; ++j) ab[(size_t)kd + (size_t)(kd + 1) * j] += alpha;
    dpbtrf_("U", &n, &lkd, ab, &ldab, &info, 1);
    if (info != 0)
        return rbc__fail(f, RBC_ERROR_LAPACK, "dpbtrf failed (info = %d) for the reference diffusion matrix",
                         (int)info);
    return RBC_SUCCESS;
}

static int rbc__diff_solve_ref(rbc_fluid *f)
{
    const int nx = f->nx, ny = f->ny;
    const rbc__lint n = (rbc__lint)nx * (ny - 1), kd = f->ref_diff_kd, ldab = kd + 1, nrhs = 2;
    double *b = f->ref_rhs;
    rbc__lint info = 0;
    rbc__diff_rhs(f, b, b + n, 1, (size_t)nx);
    dpbtrs_("U", &n, &kd, &nrhs, f->ref_diff_ab, &ldab, b, &n, &info, 1);
    if (info != 0)
        return rbc__fail(f, RBC_ERROR_LAPACK, "dpbtrs failed (info = %d) for the reference diffusion", (int)info);
    memcpy(f->u + nx, b, (size_t)n * sizeof(double));
    memcpy(f->v + nx, b + n, (size_t)n * sizeof(double));
    return RBC_SUCCESS;
}

RBC_IB_DEF int rbc_fluid_diffuse(rbc_fluid *f)
{
    int rc = (f->cfg.solver == RBC_SOLVER_FFT) ? rbc__diff_solve_fast(f) : rbc__diff_solve_ref(f);
    if (rc != RBC_SUCCESS) return rc;
    rbc__set_walls(f, f->u, f->v);
    return RBC_SUCCESS;
}

RBC_IB_DEF int rbc_fluid_step(rbc_fluid *f)
{
    int rc;
    if (!f) return RBC_ERROR_INVALID_ARGUMENT;
    f->msg[0] = 0;
    rc = rbc_fluid_project(f);
    if (rc == RBC_SUCCESS) rc = rbc_fluid_advect(f);
    if (rc == RBC_SUCCESS) rc = rbc_fluid_diffuse(f);
    if (rc != RBC_SUCCESS) return rc;
    f->nstep += 1;
    f->t = f->nstep * f->cfg.dt;
    return RBC_SUCCESS;
}

/* >>fluid_api ------------------------------------------------------------ */
RBC_IB_DEF void rbc_fluid_destroy(rbc_fluid *f)
{
    rbc__mem mem;
    int i;
    if (!f) return;
    mem = f->mem;
    rbc__free(&mem, f->u);
    rbc__free(&mem, f->v);
    rbc__free(&mem, f->p);
    rbc__free(&mem, f->fx);
    rbc__free(&mem, f->fy);
    for (i = 0; i < 8; ++i) rbc__free(&mem, f->w[i]);
    rbc__free(&mem, f->cwork);
    rbc__free(&mem, f->zbuf[0]);
    rbc__free(&mem, f->zbuf[1]);
    rbc__free(&mem, f->stencil);
    rbc__fft_free(&f->fft_fine, &mem);
    rbc__fft_free(&f->fft_coarse, &mem);
    rbc__free(&mem, f->proj_ab);
    rbc__free(&mem, f->diff_d);
    rbc__free(&mem, f->diff_e);
    rbc__free(&mem, f->ref_proj_ab);
    rbc__free(&mem, f->ref_diff_ab);
    rbc__free(&mem, f->ref_rhs);
    rbc__free(&mem, f);
}

RBC_IB_DEF int rbc_fluid_create(const rbc_fluid_config *cfg, const rbc_allocator *allocator,
                                rbc_fluid **out, char *message, size_t message_size)
{
    rbc__mem mem;
    rbc_fluid *f;
    int rc, i;
    size_t zsize;
    if (message && message_size) message[0] = 0;
    if (!out) {
        rbc__format(message, message_size, "rbc_fluid_create: out is NULL");
        return RBC_ERROR_INVALID_ARGUMENT;
    }
    *out = NULL;
    if (!cfg) {
        rbc__format(message, message_size, "rbc_fluid_create: config is NULL");
        return RBC_ERROR_INVALID_ARGUMENT;
    }
    rc = rbc__check_config(cfg, message, message_size);
    if (rc != RBC_SUCCESS) return rc;
    memset(&mem, 0, sizeof mem);
    if (allocator) mem.a = *allocator;
    if (!mem.a.alloc || !mem.a.free) mem.a.alloc = NULL, mem.a.free = NULL;
    f = (rbc_fluid *)rbc__alloc(&mem, sizeof *f);
    if (!f) {
        rbc__format(message, message_size, "rbc_fluid_create: out of memory for the fluid object");
        return RBC_ERROR_OUT_OF_MEMORY;
    }
    memset(f, 0, sizeof *f);
    f->mem = mem;
    f->cfg = *cfg;
    f->nx = cfg->nx;
    f->ny = cfg->ny;
    f->ncx = cfg->nx / 2;
    f->ncy = cfg->ny / 2 + 1;
    f->nnode = (cfg->ny + 1) * cfg->nx;
    f->ncnode = f->ncy * f->ncx;
    f->h = cfg->length / cfg->nx;
    rbc__mesh_weights(f->tri_w);
    rc = RBC_ERROR_OUT_OF_MEMORY;
#define RBC__ALLOC(ptr, count)                                   \
    do {                                                        \
        (ptr) = rbc__alloc_doubles(&mem, (size_t)(count));      \
        if (!(ptr)) goto fail;                                  \
    } while (0)
    RBC__ALLOC(f->u, f->nnode);
    RBC__ALLOC(f->v, f->nnode);
    RBC__ALLOC(f->fx, f->nnode);
    RBC__ALLOC(f->fy, f->nnode);
    RBC__ALLOC(f->p, f->ncnode);
    for (i = 0; i < 8; ++i) RBC__ALLOC(f->w[i], f->nnode);
    RBC__ALLOC(f->cwork, 2 * (size_t)f->ncnode);
    RBC__ALLOC(f->stencil, (size_t)f->ncy * 25);
    rbc__probe_stencil(f);
    if (cfg->solver == RBC_SOLVER_FFT) {
        zsize = (size_t)2 * f->nx * (f->ny - 1);
        if ((size_t)2 * f->ncnode > zsize) zsize = (size_t)2 * f->ncnode;
        RBC__ALLOC(f->zbuf[0], zsize);
        RBC__ALLOC(f->zbuf[1], zsize);
        if ((rc = rbc__fft_init(&f->fft_fine, f->nx, &mem)) != RBC_SUCCESS) goto fail;
        if ((rc = rbc__fft_init(&f->fft_coarse, f->ncx, &mem)) != RBC_SUCCESS) goto fail;
        rc = RBC_ERROR_OUT_OF_MEMORY;
        RBC__ALLOC(f->proj_ab, (size_t)(f->ncx / 2 + 1) * 2 * 3 * f->ncy);
        RBC__ALLOC(f->diff_d, (size_t)(f->nx / 2 + 1) * (f->ny - 1));
        RBC__ALLOC(f->diff_e, (size_t)(f->nx / 2 + 1) * (f->ny - 1));
        if ((rc = rbc__proj_factor_fast(f)) != RBC_SUCCESS) goto fail_msg;
        if ((rc = rbc__diff_factor_fast(f)) != RBC_SUCCESS) goto fail_msg;
    } else {
        f->ref_proj_kd = rbc__proj_ref_kd(f);
        f->ref_diff_kd = f->nx + 1;
        RBC__ALLOC(f->ref_proj_ab, (size_t)(f->ref_proj_kd + 1) * f->ncnode);
        RBC__ALLOC(f->ref_diff_ab, (size_t)(f->ref_diff_kd + 1) * f->nx * (f->ny - 1));
        RBC__ALLOC(f->ref_rhs, (size_t)2 * f->nx * (f->ny - 1));
        if ((rc = rbc__proj_factor_ref(f)) != RBC_SUCCESS) goto fail_msg;
        if ((rc = rbc__diff_factor_ref(f)) != RBC_SUCCESS) goto fail_msg;
    }
#undef RBC__ALLOC
    rbc__set_walls(f, f->u, f->v);
    *out = f;
    return RBC_SUCCESS;
fail:
    rbc__format(message, message_size, "rbc_fluid_create: out of memory (grid %d x %d)", cfg->nx, cfg->ny);
    rbc_fluid_destroy(f);
    return rc;
fail_msg:
    rbc__format(message, message_size, "rbc_fluid_create: %s", f->msg);
    rbc_fluid_destroy(f);
    return rc;
}

RBC_IB_DEF int rbc_fluid_set_velocity(rbc_fluid *f, const double *u, const double *v)
{
    int k;
    if (!f || !u || !v) return RBC_ERROR_INVALID_ARGUMENT;
    for (k = 0; k < f->nnode; ++k)
        if (!rbc__isfinite(u[k]) || !rbc__isfinite(v[k]))
            return rbc__fail(f, RBC_ERROR_NONFINITE, "rbc_fluid_set_velocity: non-finite value at node (i=%d, j=%d)",
                             k % f->nx, k / f->nx);
    memcpy(f->u, u, (size_t)f->nnode * sizeof(double));
    memcpy(f->v, v, (size_t)f->nnode * sizeof(double));
    return RBC_SUCCESS;
}

RBC_IB_DEF int rbc_fluid_set_wall_speeds(rbc_fluid *f, double bottom, double top)
{
    if (!f) return RBC_ERROR_INVALID_ARGUMENT;
    if (!rbc__isfinite(bottom) || !rbc__isfinite(top))
        return rbc__fail(f, RBC_ERROR_INVALID_ARGUMENT, "rbc_fluid_set_wall_speeds: (%g, %g) m/s must be finite",
                         bottom, top);
    f->cfg.wall_speed_bottom = bottom;
    f->cfg.wall_speed_top = top;
    return RBC_SUCCESS;
}

RBC_IB_DEF int rbc_fluid_set_body_force(rbc_fluid *f, double fx, double fy)
{
    if (!f) return RBC_ERROR_INVALID_ARGUMENT;
    if (!rbc__isfinite(fx) || !rbc__isfinite(fy))
        return rbc__fail(f, RBC_ERROR_INVALID_ARGUMENT, "rbc_fluid_set_body_force: (%g, %g) N/m^3 must be finite",
                         fx, fy);
    f->cfg.body_force_x = fx;
    f->cfg.body_force_y = fy;
    return RBC_SUCCESS;
}

RBC_IB_DEF int rbc_fluid_divergence(const rbc_fluid *f, double *out)
{
    if (!f || !out) return RBC_ERROR_INVALID_ARGUMENT;
    rbc__apply_div(f, f->u, f->v, out);
    return RBC_SUCCESS;
}

RBC_IB_DEF double rbc_fluid_kinetic_energy(const rbc_fluid *f)
{
    /* lumped mass: h^2 inside, h^2/2 on the walls */
    double e = 0;
    int k;
    for (k = 0; k < f->nnode; ++k) {
        const int j = k / f->nx;
        const double w = (j == 0 || j == f->ny) ? 0.5 : 1.0;
        e += w * (f->u[k] * f->u[k] + f->v[k] * f->v[k]);
    }
    return 0.5 * f->cfg.density * f->h * f->h * e;
}

RBC_IB_DEF double *rbc_fluid_force_x(rbc_fluid *f) { return f->fx; }
RBC_IB_DEF double *rbc_fluid_force_y(rbc_fluid *f) { return f->fy; }
RBC_IB_DEF const double *rbc_fluid_velocity_x(const rbc_fluid *f) { return f->u; }
RBC_IB_DEF const double *rbc_fluid_velocity_y(const rbc_fluid *f) { return f->v; }
RBC_IB_DEF const double *rbc_fluid_pressure(const rbc_fluid *f) { return f->p; }
RBC_IB_DEF int rbc_fluid_nx(const rbc_fluid *f) { return f->nx; }
RBC_IB_DEF int rbc_fluid_ny(const rbc_fluid *f) { return f->ny; }
RBC_IB_DEF double rbc_fluid_h(const rbc_fluid *f) { return f->h; }
RBC_IB_DEF double rbc_fluid_time(const rbc_fluid *f) { return f->t; }
RBC_IB_DEF long rbc_fluid_steps(const rbc_fluid *f) { return f->nstep; }
RBC_IB_DEF rbc_fluid_stats rbc_fluid_stats_get(const rbc_fluid *f) { return f->stats; }
RBC_IB_DEF const char *rbc_fluid_message(const rbc_fluid *f) { return f ? f->msg : "fluid is NULL"; }

#endif /* RBC_IB_IMPLEMENTATION_INCLUDED */
#endif /* RBC_IB_IMPLEMENTATION */

/*
   Revision history
     0.1.0  fluid solver: P1-iso-P2/P1, Lie splitting, wave-like advection,
            FFT + banded LAPACK solves and a banded reference solver.

   ------------------------------------------------------------------------
   This software is available under 2 licenses -- choose whichever you prefer.
   ALTERNATIVE A - MIT License
   Copyright (c) 2026 the rbc_ib.h authors
   Permission is hereby granted, free of charge, to any person obtaining a copy
   of this software and associated documentation files (the "Software"), to
   deal in the Software without restriction, including without limitation the
   rights to use, copy, modify, merge, publish, distribute, sublicense, and/or
   sell copies of the Software, and to permit persons to whom the Software is
   furnished to do so, subject to the following conditions:
   The above copyright notice and this permission notice shall be included in
   all copies or substantial portions of the Software.
   THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR
   IMPLIED, INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY,
   FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE
   AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER
   LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING
   FROM, OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS
   IN THE SOFTWARE.
   ------------------------------------------------------------------------
   ALTERNATIVE B - Public Domain (www.unlicense.org)
   This is free and unencumbered software released into the public domain.
   Anyone is free to copy, modify, publish, use, compile, sell, or distribute
   this software, either in source code form or as a compiled binary, for any
   purpose, commercial or non-commercial, and by any means.
   ------------------------------------------------------------------------
*/
