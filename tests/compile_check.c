/* Compiles the header with its implementation under strict warnings (the
   Makefile builds this as C99 and as C++ with gcc and clang, -Werror), and
   uses every public function so that a missing definition is a link error. */
#define RBC_IB_IMPLEMENTATION
#include "../rbc_ib.h"
#include <stdio.h>

int main(void)
{
    rbc_fluid_config c = rbc_fluid_config_init();
    rbc_fluid *f = NULL;
    char msg[256];
    int rc;
    c.nx = 10;
    c.ny = 10;
    c.length = c.height = 10e-6;
    rc = rbc_fluid_create(&c, NULL, &f, msg, sizeof msg);
    if (rc != RBC_SUCCESS) {
        printf("%s: %s\n", rbc_result_string(rc), msg);
        return 1;
    }
    rbc_fluid_set_wall_speeds(f, 1e-3, -1e-3);
    rbc_fluid_set_body_force(f, 0, 0);
    rbc_fluid_force_x(f)[0] = 0;
    rbc_fluid_force_y(f)[0] = 0;
    rc = rbc_fluid_step(f);
    if (rc == RBC_SUCCESS) rc = rbc_fluid_project(f);
    if (rc == RBC_SUCCESS) rc = rbc_fluid_advect(f);
    if (rc == RBC_SUCCESS) rc = rbc_fluid_diffuse(f);
    if (rc == RBC_SUCCESS) rc = rbc_fluid_set_velocity(f, rbc_fluid_velocity_x(f), rbc_fluid_velocity_y(f));
    {
        double div[60];
        rbc_fluid_divergence(f, div);
    }
    printf("compile check: %s, t = %g s after %ld steps, E = %g J/m, p0 = %g, grid %d x %d h = %g, Q = %d, %s\n",
           rbc_result_string(rc), rbc_fluid_time(f), rbc_fluid_steps(f), rbc_fluid_kinetic_energy(f),
           rbc_fluid_pressure(f)[0], rbc_fluid_nx(f), rbc_fluid_ny(f), rbc_fluid_h(f),
           rbc_fluid_stats_get(f).advection_substeps, rbc_fluid_message(f));
    rbc_fluid_destroy(f);
    {
        /* the cell API: a small, quickly relaxed membrane in a small box */
        rbc_relax_config rc = rbc_relax_config_init(0.9);
        rbc_sim_config sc = rbc_sim_config_init();
        rbc_sim *s = NULL;
        rbc_cell_state st;
        rbc_energy e;
        double x[12], y[12], px[12], py[12], fx[12], fy[12];
        const double *nx_, *ny_;
        int n = 0, idx = -1;
        rc.membrane = rbc_membrane_init(12, 1e-6, 3e-10, 0.9);
        rc.max_steps = 2000; /* not converged is a result code, not a crash */
        (void)rbc_relax(&rc, x, y, NULL, NULL, 0, NULL, msg, sizeof msg);
        rbc_membrane_forces(&rc.membrane, x, y, fx, fy, &e);
        rbc_polygon_check(12, x, y);
        rbc_polygon_place(12, x, y, 5e-6, 5e-6, 0.0, px, py);
        sc.fluid.nx = sc.fluid.ny = 20;
        sc.fluid.length = sc.fluid.height = 10e-6;
        if (rbc_sim_create(&sc, NULL, &s, msg, sizeof msg) == RBC_SUCCESS) {
            rbc_sim_add_cell(s, &rc.membrane, px, py, &idx);
            rbc_sim_step(s);
            rbc_sim_cell_nodes(s, 0, &nx_, &ny_, &n);
            rbc_sim_cell_state(s, 0, &st);
            printf("cells: %d, n = %d, t = %g, %s, fluid %p\n", rbc_sim_cell_count(s), n, rbc_sim_time(s),
                   rbc_sim_message(s), (void *)rbc_sim_fluid(s));
            rbc_sim_destroy(s);
        }
    }
    return rc == RBC_SUCCESS ? 0 : 1;
}
