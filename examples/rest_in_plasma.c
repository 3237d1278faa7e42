/* rest_in_plasma.c - the paper's E2: a rest shape (s* = 0.55) in a
   20 x 20 um box of still plasma at the paper's grid for 2 ms; prints the
   node drift and the energy change, writes plasma.vtp/.vti/.png.

   Build (from the repository top):
       cc -O3 -march=native -I. examples/rest_in_plasma.c -o rest_in_plasma -llapack -lblas -lz -lm
*/
#define RBC_IB_IMPLEMENTATION
#include "rbc_ib.h"
#include <math.h>
#include <stdio.h>

int main(void)
{
    rbc_relax_config rc = rbc_relax_config_init(0.55);
    rbc_sim_config sc = rbc_sim_config_init(); /* 20 x 20 um, h = 0.125 um, dt = 1 us, walls at rest */
    rbc_sim *sim;
    rbc_cell_state s0, s1;
    double x[76], y[76], px[76], py[76], drift = 0;
    const double *cx, *cy;
    char msg[512];
    int n, i;
    if (rbc_relax(&rc, x, y, NULL, NULL, 0, NULL, msg, sizeof msg)) return fprintf(stderr, "%s\n", msg), 1;
    rbc_polygon_place(76, x, y, 10e-6, 10e-6, 0.0, px, py);
    if (rbc_sim_create(&sc, NULL, &sim, msg, sizeof msg) || rbc_sim_add_cell(sim, &rc.membrane, px, py, NULL))
        return fprintf(stderr, "set-up failed\n"), 1;
    rbc_sim_cell_state(sim, 0, &s0);
    for (n = 0; n < 2000; ++n)
        if (rbc_sim_step(sim)) return fprintf(stderr, "%s\n", rbc_sim_message(sim)), 1;
    rbc_sim_cell_state(sim, 0, &s1);
    rbc_sim_cell_nodes(sim, 0, &cx, &cy, &n);
    for (i = 0; i < n; ++i) drift = fmax(drift, hypot(cx[i] - px[i], cy[i] - py[i]));
    printf("after 2 ms: max node drift %.3e m (%.5f h), energy %.6e -> %.6e J/m\n", drift, drift / 0.125e-6,
           s0.energy.total, s1.energy.total);
    if (rbc_write_vtp(sim, "plasma.vtp", msg, sizeof msg) || rbc_write_vti(sim, "plasma.vti", msg, sizeof msg) ||
        rbc_render_png(sim, "plasma.png", 600, 560, msg, sizeof msg))
        return fprintf(stderr, "%s\n", msg), 1;
    rbc_sim_destroy(sim);
    return 0;
}
