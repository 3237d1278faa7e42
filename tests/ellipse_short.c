/* ellipse_short - a short check of the relaxing ellipse (tools/ellipse.c,
   docs/ellipse.md), about 3 s.

   Build:  cc -O2 -I. tests/ellipse_short.c -o build/ellipse_short -llapack -lblas -lz -lm
   Run:    build/ellipse_short        (exit status 0 pass, 1 fail)

   The set-up of tools/ellipse.c (20 x 20 um box periodic in x with walls at
   rest at y = 0 and H, plasma at rest, membrane with continuum moduli and
   no area penalty, k_s = 0, nodes on the ellipse a = 1.1 r0, b = r0/1.1),
   Lie scheme, dt = 1 us, to t = 1.2 ms, at grid 40 and grid 80 (h = 0.25
   and 0.125 um). Checks, and why:
   1. The largest area deficit 1 - min_t area(t)/A0 falls by a factor of at
      least 1.4 from h = 0.25 to 0.125 um. The area lost is the immersed
      boundary's leak: the interpolated velocity is not discretely
      divergence-free, an O(h) error for the cosine kernel, so halving h
      should halve the leak asymptotically (factor 2). This run gives 1.76
      (the study of docs/ellipse.md at dt = 0.25 us: 1.68 here, and
      pre-asymptotic 1.13 from grid 20 to 40, 1.80 from 80 to 160); 1.4
      (order >= 0.49) leaves room for that and fails if the leak stops
      decreasing with h.
   2. The mode D = a_x - a_y never changes sign and decreases at every
      recorded step after the first 10 us (the viscous time r0^2/nu =
      6.5 us is ~150 times shorter than the decay time ~1 ms: the mode is
      overdamped, so an oscillation or a growth is a failure).
   3. After its minimum the area comes back (area(1.2 ms) > min area): the
      membrane has no tension at its rest circle, and the compressed springs
      push the lost area back through the same leak (docs/ellipse.md). */
#define _POSIX_C_SOURCE 200809L
#define RBC_IB_IMPLEMENTATION
#include "../rbc_ib.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define PI 3.14159265358979323846

typedef struct result {
    double deficit, area_end_rel, area_min_rel;
    int sign_changes, increases, ok;
} result;

static void axes(int n, const double *x, const double *y, double *ax, double *ay)
{
    double xm = 0, ym = 0, A = 0, Cx = 0, Cy = 0, Ixx = 0, Iyy = 0;
    int i;
    for (i = 0; i < n; ++i) xm += x[i], ym += y[i];
    xm /= n, ym /= n;
    for (i = 0; i < n; ++i) {
        const int j = i + 1 == n ? 0 : i + 1;
        const double xi = x[i] - xm, yi = y[i] - ym, xj = x[j] - xm, yj = y[j] - ym, c = xi * yj - xj * yi;
        A += c, Cx += (xi + xj) * c, Cy += (yi + yj) * c;
        Ixx += (xi * xi + xi * xj + xj * xj) * c, Iyy += (yi * yi + yi * yj + yj * yj) * c;
    }
    A *= 0.5, Cx /= 6 * A, Cy /= 6 * A;
    *ax = 2 * sqrt(Ixx / (12 * A) - Cx * Cx);
    *ay = 2 * sqrt(Iyy / (12 * A) - Cy * Cy);
}

static result run(int grid)
{
    const double L = 20e-6, r0 = 2.8e-6, l0p = 2 * r0 * sin(PI / 76), dt = 1e-6, t_end = 1.2e-3;
    const int N = rbc_membrane_nodes_for_grid(r0, 10e-6 / grid);
    const rbc_membrane m = rbc_membrane_init_continuum(N, r0, 3e-10 / l0p, 3e-10 * l0p / 4, 0.0, 1.0);
    rbc_sim_config sc = rbc_sim_config_init();
    rbc_sim *sim = NULL;
    result r = {0, 0, 1, 0, 0, 0};
    double x[400], y[400], A0 = 0, dprev = 0;
    const double *px, *py;
    char msg[512];
    long step, nsteps = (long)(t_end / dt + 0.5);
    int i, n;
    sc.fluid.length = sc.fluid.height = L;
    sc.fluid.nx = sc.fluid.ny = 2 * grid;
    sc.fluid.density = 1000, sc.fluid.viscosity = 1.2e-3, sc.fluid.dt = dt;
    sc.fluid.scheme = RBC_SCHEME_LIE;
    if (N > 400) return r;
    for (i = 0; i < N; ++i) x[i] = 0.5 * L + 1.1 * r0 * cos(2 * PI * i / N), y[i] = 0.5 * L + r0 / 1.1 * sin(2 * PI * i / N);
    if (rbc_sim_create(&sc, NULL, &sim, msg, sizeof msg) != RBC_SUCCESS) {
        fprintf(stderr, "create: %s\n", msg);
        return r;
    }
    if (rbc_sim_add_cell(sim, &m, x, y, NULL) != RBC_SUCCESS) {
        fprintf(stderr, "add_cell: %s\n", rbc_sim_message(sim));
        rbc_sim_destroy(sim);
        return r;
    }
    for (step = 0; step <= nsteps; ++step) {
        rbc_measures ms;
        double ax, ay, d;
        if (step > 0 && rbc_sim_step(sim) != RBC_SUCCESS) {
            fprintf(stderr, "grid %d step %ld: %s\n", grid, step, rbc_sim_message(sim));
            rbc_sim_destroy(sim);
            return r;
        }
        rbc_sim_cell_nodes(sim, 0, &px, &py, &n);
        rbc_polygon_measures(n, px, py, &ms);
        axes(n, px, py, &ax, &ay);
        d = ax - ay;
        if (step == 0) A0 = ms.area, dprev = d;
        if (ms.area / A0 < r.area_min_rel) r.area_min_rel = ms.area / A0;
        r.area_end_rel = ms.area / A0;
        if (!(d > 0)) ++r.sign_changes;
        if (step * dt > 10e-6 && d > dprev) ++r.increases;
        dprev = d;
    }
    r.deficit = 1 - r.area_min_rel;
    r.ok = 1;
    rbc_sim_destroy(sim);
    return r;
}

int main(void)
{
    const result a = run(40), b = run(80);
    int fail = 0;
    if (!a.ok || !b.ok) return 1;
    printf("grid 40: area deficit %.6e, area(end)/A0 %.9f, D sign changes %d, D increases %d\n", a.deficit,
           a.area_end_rel, a.sign_changes, a.increases);
    printf("grid 80: area deficit %.6e, area(end)/A0 %.9f, D sign changes %d, D increases %d\n", b.deficit,
           b.area_end_rel, b.sign_changes, b.increases);
    printf("deficit ratio %.3f (need >= 1.4), observed order %.2f\n", a.deficit / b.deficit,
           log(a.deficit / b.deficit) / log(2.0));
    if (!(a.deficit / b.deficit >= 1.4)) fprintf(stderr, "FAIL 1: the area deficit does not fall with h\n"), fail = 1;
    if (a.sign_changes || b.sign_changes || a.increases || b.increases)
        fprintf(stderr, "FAIL 2: the mode is not monotonically decaying\n"), fail = 1;
    if (!(a.area_end_rel > a.area_min_rel && b.area_end_rel > b.area_min_rel))
        fprintf(stderr, "FAIL 3: the area does not come back after its minimum\n"), fail = 1;
    printf("%s\n", fail ? "ellipse_short: FAIL" : "ellipse_short: pass");
    return fail;
}
