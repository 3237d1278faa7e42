/* rbc_run_keys.h - the key=value interface of tools/rbc_run.c: the keys,
   each case's defaults, the parser and the checks. Shared with the fuzz
   harness tests/fuzz_keys.c. */
#ifndef RBC_RUN_KEYS_H
#define RBC_RUN_KEYS_H
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct params {
    char casename[32], out[1024], restart[1024];
    double t_end, dt, width, height, shear_rate, mu, rho, s_star, kl, kb, ks, radius, y0, dpdx, re, t_stop, stop_center;
    int grid, nodes, cells, every, vtk, png, png_width, check, checkpoint_every;
} params;

typedef struct key {
    const char *name, *unit, *help;
    int kind; /* 0 double, 1 int, 2 string */
    size_t off;
    double lo, hi; /* allowed range (inclusive unless lo_open) */
    int lo_open;
} key;

#define KD(n, u, lo, hi, open, h) {#n, u, h, 0, offsetof(params, n), lo, hi, open}
#define KI(n, u, lo, hi, h) {#n, u, h, 1, offsetof(params, n), lo, hi, 0}
static const key keys[] = {
    {"case", "", "relax | rest | shear | poiseuille | migrate (E1..E5)", 2, offsetof(params, casename), 0, 0, 0},
    {"out", "", "output directory (created if missing)", 2, offsetof(params, out), 0, 0, 0},
    {"restart", "", "continue from this checkpoint file (its fluid, cells and time); 'none': start afresh", 2,
     offsetof(params, restart), 0, 0, 0},
    KD(t_end, "s", 0, 100, 1, "simulated time"),
    KD(dt, "s", 0, 1e-3, 1, "time step"),
    KI(grid, "1/(10 um)", 8, 4000, "grid points per 10 um (h = 10 um / grid)"),
    KD(width, "m", 0, 1e-2, 1, "channel length L (periodic)"),
    KD(height, "m", 0, 1e-2, 1, "channel height H (wall to wall)"),
    KD(shear_rate, "1/s", -1e6, 1e6, 0, "Couette shear rate: walls at -+ shear_rate H/2"),
    KD(mu, "Pa s", 0, 1e3, 1, "plasma viscosity"),
    KD(rho, "kg/m^3", 0, 1e5, 1, "plasma density"),
    KD(s_star, "", 0, 1, 1, "reduced area s_e/s_0 of the rest shape, (0, 1]"),
    KD(kl, "J/m", 0, 1, 0, "stretching modulus k_l (paper N m x 100)"),
    KD(kb, "J/m", 0, 1, 0, "bending modulus k_b (paper N m x 100)"),
    KD(ks, "J/m", 0, 1e4, 0, "area penalty k_s (default: 1e4 k_b of the case)"),
    KI(nodes, "", 3, 100000, "membrane nodes N"),
    KD(radius, "m", 0, 1e-3, 1, "radius r_0 of the initial circle"),
    KI(cells, "", 0, 1000, "number of cells, evenly spaced along x at height y0"),
    KD(y0, "m", 0, 1e-2, 1, "height of the cell centres"),
    KD(dpdx, "Pa/m", -1e12, 1e12, 0, "driving pressure gradient -dp/dx (> 0 drives toward +x)"),
    KD(re, "", 0, 1e4, 0, "Reynolds number rho U_max H/mu of the cell-free channel (sets dpdx when given)"),
    KD(t_stop, "s", 0, 100, 0, "the flow stops here (walls and dpdx set to 0); 0: never"),
    KD(stop_center, "m", 0, 1e-2, 0, "end the run once every centroid is this close to the centre line; 0: never"),
    KI(every, "steps", 1, 100000000, "output interval"),
    KI(vtk, "0/1", 0, 1, "write VTK files at every output"),
    KI(png, "0/1", 0, 1, "write PNG pictures at every output"),
    KI(png_width, "px", 120, 8000, "width of the pictures"),
    KI(check, "0/1", 0, 1, "1: validate the keys and the cell placement (as circles), then exit"),
    KI(checkpoint_every, "steps", 0, 100000000, "write out/checkpoint.ckp every so many steps; 0: never"),
};
#define NKEYS ((int)(sizeof keys / sizeof keys[0]))

static void defaults(params *p, const char *c)
{
    memset(p, 0, sizeof *p);
    snprintf(p->casename, sizeof p->casename, "%s", c);
    snprintf(p->out, sizeof p->out, "out/%s", c);
    snprintf(p->restart, sizeof p->restart, "none");
    p->dt = 1e-6;
    p->grid = 80;
    p->width = 20e-6;
    p->height = 20e-6;
    p->mu = 1.2e-3;
    p->rho = 1000;
    p->s_star = 0.55;
    p->kl = p->kb = 3e-10;
    p->ks = -1; /* 1e4 kb unless given */
    p->nodes = 76;
    p->radius = 2.8e-6;
    p->cells = 1;
    p->y0 = 10e-6;
    p->every = 1000;
    p->vtk = 1;
    p->png = 1;
    p->png_width = 800;
    p->t_end = 2e-3;
    if (!strcmp(c, "shear")) {
        p->shear_rate = 500;
        p->t_end = 0.05;
    } else if (!strcmp(c, "poiseuille")) {
        p->height = 10e-6;
        p->y0 = 5e-6;
        p->kl = p->kb = 5e-11;
        p->dpdx = 1.958e6; /* Re = 0.17 */
        p->t_stop = 5e-4;
        p->t_end = 1.5e-3;
        p->every = 50;
    } else if (!strcmp(c, "migrate")) {
        p->shear_rate = 750;
        p->kl = p->kb = 5e-11;
        p->y0 = 5e-6;
        p->t_end = 0.1;
        p->every = 5000;
    } else if (!strcmp(c, "rest")) {
        p->every = 200;
    }
}

typedef struct kv {
    char key[64], val[1024], where[1100];
} kv;

static int add_pair(kv *list, int *n, int cap, const char *text, const char *where)
{
    const char *eq = strchr(text, '=');
    size_t kl;
    if (!eq || eq == text) {
        fprintf(stderr, "rbc_run: %s: '%s' is not key=value\n", where, text);
        return -1;
    }
    kl = (size_t)(eq - text);
    while (kl > 0 && (text[kl - 1] == ' ' || text[kl - 1] == '\t')) --kl;
    if (*n >= cap || kl >= sizeof list[0].key || strlen(eq + 1) >= sizeof list[0].val) {
        fprintf(stderr, "rbc_run: %s: too many keys or too long a value\n", where);
        return -1;
    }
    memcpy(list[*n].key, text, kl);
    list[*n].key[kl] = 0;
    eq++;
    while (*eq == ' ' || *eq == '\t') ++eq;
    snprintf(list[*n].val, sizeof list[*n].val, "%s", eq);
    {
        size_t vl = strlen(list[*n].val);
        while (vl > 0 && strchr(" \t\r\n", list[*n].val[vl - 1])) list[*n].val[--vl] = 0;
    }
    snprintf(list[*n].where, sizeof list[*n].where, "%s", where);
    ++*n;
    return 0;
}

/* key=value lines of a config text ('#' comments, blank lines), named name */
static int parse_config_text(const char *text, size_t len, const char *name, kv *list, int *n, int cap)
{
    char line[2048], where[1100];
    size_t pos = 0;
    int ln = 0;
    while (pos < len) {
        size_t e = pos, l;
        char *s, *hash;
        while (e < len && text[e] != '\n') ++e;
        l = e - pos < sizeof line - 1 ? e - pos : sizeof line - 1;
        memcpy(line, text + pos, l);
        line[l] = 0;
        pos = e + 1;
        ++ln;
        if (strlen(line) != l) { /* a NUL byte inside the line */
            fprintf(stderr, "rbc_run: %s:%d: binary data in a config file\n", name, ln);
            return -1;
        }
        hash = strchr(line, '#');
        if (hash) *hash = 0;
        s = line;
        while (*s == ' ' || *s == '\t' || *s == '\r') ++s;
        if (!*s) continue;
        snprintf(where, sizeof where, "%s:%d", name, ln);
        if (!strncmp(s, "config", 6) && strchr(s, '=')) {
            fprintf(stderr, "rbc_run: %s: config= inside a config file is not allowed\n", where);
            return -1;
        }
        if (add_pair(list, n, cap, s, where)) return -1;
    }
    return 0;
}

static int read_config(const char *path, kv *list, int *n, int cap)
{
    FILE *fp = fopen(path, "rb");
    static char text[1 << 20];
    size_t len;
    if (!fp) {
        fprintf(stderr, "rbc_run: config=%s: cannot open: %s\n", path, strerror(errno));
        return -1;
    }
    len = fread(text, 1, sizeof text, fp);
    fclose(fp);
    if (len == sizeof text) {
        fprintf(stderr, "rbc_run: config=%s: larger than 1 MiB\n", path);
        return -1;
    }
    return parse_config_text(text, len, path, list, n, cap);
}

static int set_key(params *p, const kv *e)
{
    int k;
    for (k = 0; k < NKEYS; ++k)
        if (!strcmp(keys[k].name, e->key)) break;
    if (k == NKEYS) {
        fprintf(stderr, "rbc_run: %s: unknown key '%s' (rbc_run --help lists the keys)\n", e->where, e->key);
        return -1;
    }
    if (keys[k].kind == 2) {
        char *dst = (char *)p + keys[k].off;
        const size_t cap = !strcmp(keys[k].name, "case") ? sizeof p->casename
                           : !strcmp(keys[k].name, "out")  ? sizeof p->out
                                                           : sizeof p->restart;
        if (!*e->val || strlen(e->val) >= cap) {
            fprintf(stderr, "rbc_run: %s: %s='%s': empty or too long\n", e->where, e->key, e->val);
            return -1;
        }
        strcpy(dst, e->val);
        return 0;
    }
    {
        char *end;
        double v;
        errno = 0;
        v = strtod(e->val, &end);
        if (end == e->val || *end || errno == ERANGE || !(v == v) || v - v != 0) {
            fprintf(stderr, "rbc_run: %s: %s='%s' is not a number\n", e->where, e->key, e->val);
            return -1;
        }
        if (keys[k].kind == 1 && v != floor(v)) {
            fprintf(stderr, "rbc_run: %s: %s='%s' must be an integer\n", e->where, e->key, e->val);
            return -1;
        }
        if ((keys[k].lo_open ? !(v > keys[k].lo) : !(v >= keys[k].lo)) || !(v <= keys[k].hi)) {
            fprintf(stderr, "rbc_run: %s: %s=%s %s is out of range %s%g, %g]\n", e->where, e->key, e->val, keys[k].unit,
                    keys[k].lo_open ? "(" : "[", keys[k].lo, keys[k].hi);
            return -1;
        }
        if (keys[k].kind == 1) *(int *)((char *)p + keys[k].off) = (int)v;
        else *(double *)((char *)p + keys[k].off) = v;
    }
    return 0;
}

static void help(void)
{
    params d;
    int k;
    printf("rbc_run key=value ... [config=FILE]   (moduli in J/m; defaults below are case=shear's)\n\n");
    defaults(&d, "shear");
    for (k = 0; k < NKEYS; ++k) {
        char def[64];
        if (keys[k].kind == 2) snprintf(def, sizeof def, "%s", (char *)&d + keys[k].off);
        else if (keys[k].kind == 1) snprintf(def, sizeof def, "%d", *(int *)((char *)&d + keys[k].off));
        else if (!strcmp(keys[k].name, "ks")) snprintf(def, sizeof def, "%g", 1e4 * d.kb);
        else snprintf(def, sizeof def, "%g", *(double *)((char *)&d + keys[k].off));
        printf("  %-11s %-10s default %-10s %s\n", keys[k].name, keys[k].unit[0] ? keys[k].unit : "-", def, keys[k].help);
    }
    printf("\nCases: relax (E1), rest (E2), shear (E3), poiseuille (E4), migrate (E5); each sets\n"
           "the paper's values first, then the keys given override them.\n");
}

#endif
