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
    return rc == RBC_SUCCESS ? 0 : 1;
}
