/* The paper's section 3.3 in make test (full resolution, short): E4. */

typedef struct e4_result {
    double para_rest, para_flow, e_rest, e_flow_max, e_end, da_max, dp_max, dp_end, shape_end;
} e4_result;

/* ncell cells (s* = 0.55, k = 5e-11 J/m), long axis across the channel, in
   an L x 10 um channel driven by -dp/dx = 1.958e6 Pa/m (Re = rho U_max H/mu
   = 0.17, U_max the centre-line speed without cells); the flow stops at
   0.5 ms; cell 0 is measured. */
static void e4_run(double L, int ncell, double t_end, e4_result *r)
{
    rbc_sim_config c = rbc_sim_config_init();
    rbc_relax_config rc = rbc_relax_config_init(0.55);
    rbc_sim *s = NULL;
    double x[76], y[76], px[76], py[76], x0[76], y0[76];
    const double *cx = NULL, *cy = NULL;
    char msg[512];
    rbc_cell_state st;
    long step, nsteps = (long)(t_end / 1e-6 + 0.5);
    int k, n;
    memset(r, 0, sizeof *r);
    memset(&st, 0, sizeof st);
    c.fluid.length = L;
    c.fluid.height = 10e-6;
    c.fluid.nx = (int)(L / 0.125e-6 + 0.5);
    c.fluid.ny = 80;
    c.fluid.body_force_x = 1.958e6;
    rc.membrane = rbc_membrane_init(76, 2.8e-6, 5e-11, 0.55);
    CHECK(rbc_relax(&rc, x, y, NULL, NULL, 0, NULL, msg, sizeof msg) == RBC_SUCCESS, "%s", msg);
    CHECK(rbc_sim_create(&c, NULL, &s, msg, sizeof msg) == RBC_SUCCESS, "%s", msg);
    if (!s) return;
    for (k = 0; k < ncell; ++k) {
        rbc_polygon_place(76, x, y, (k + 0.5) * L / ncell, 5e-6, 90.0, px, py);
        CHECK(rbc_sim_add_cell(s, &rc.membrane, px, py, NULL) == RBC_SUCCESS, "%s", rbc_sim_message(s));
    }
    n = 0;
    rbc_sim_cell_nodes(s, 0, &cx, &cy, &n);
    if (!cx || n != 76) return;
    memcpy(x0, cx, sizeof x0);
    memcpy(y0, cy, sizeof y0);
    rbc_sim_cell_state(s, 0, &st);
    r->e_rest = st.energy.total;
    r->para_rest = rbc_polygon_parachute(76, cx, cy);
    {
        const double A0 = st.measures.area, P0 = st.measures.perimeter;
        for (step = 1; step <= nsteps; ++step) {
            if (step == 501) rbc_fluid_set_body_force(rbc_sim_fluid(s), 0, 0); /* the flow stops at 0.5 ms */
            if (rbc_sim_step(s) != RBC_SUCCESS) {
                CHECK(0, "step %ld: %s", step, rbc_sim_message(s));
                break;
            }
            rbc_sim_cell_state(s, 0, &st);
            r->da_max = fmax(r->da_max, fabs(st.measures.area / A0 - 1));
            r->dp_max = fmax(r->dp_max, fabs(st.measures.perimeter / P0 - 1));
            if (step <= 500) r->e_flow_max = fmax(r->e_flow_max, st.energy.total);
            if (step == 500) r->para_flow = rbc_polygon_parachute(76, cx, cy);
        }
        r->e_end = st.energy.total;
        r->dp_end = fabs(st.measures.perimeter / P0 - 1);
        r->shape_end = rbc_polygon_distance(76, cx, cy, 76, x0, y0);
    }
    rbc_sim_destroy(s);
}

/* E4, one cell in 20 x 10 um (Hct 0.068): a parachute while the flow runs;
   after the stop the energy returns to within 1 % of its rest minimum and
   the shape to within h of the rest shape; area within 0.1 % all along. The
   perimeter stretches under this flow (reported), and relaxes back. */
static void test_e4_parachute_recovery(void)
{
    e4_result r;
    const double h = 0.125e-6;
    e4_run(20e-6, 1, 10e-3, &r);
    NOTE("E4 Hct 0.068: parachute measure %.4f at rest -> %.4f at 0.5 ms; energy %.4e -> max %.4e (flow) -> %.4e J/m "
         "at 10 ms (%.2e of rest); shape %.3f h from rest; max |dA/A| %.1e; perimeter max +%.2f %%, end %.1e",
         r.para_rest, r.para_flow, r.e_rest, r.e_flow_max, r.e_end, r.e_end / r.e_rest - 1, r.shape_end / h, r.da_max,
         100 * r.dp_max, r.dp_end);
    CHECK(r.para_flow > r.para_rest + 0.05, "no parachute: measure %.4f -> %.4f", r.para_rest, r.para_flow);
    CHECK(r.e_flow_max > 2 * r.e_rest, "the flow did not deform the cell (E %.3g -> %.3g)", r.e_rest, r.e_flow_max);
    CHECK(fabs(r.e_end / r.e_rest - 1) < 0.01, "energy not back to its minimum: %.4g of rest", r.e_end / r.e_rest);
    CHECK(r.shape_end < h, "shape %.3g h from the rest shape", r.shape_end / h);
    CHECK(r.da_max <= 1e-3, "area drift %.3g", r.da_max);
    CHECK(r.dp_end < 1e-3, "perimeter did not relax back (%.3g)", r.dp_end);
}

/* E4 at Hct 0.27 (two cells 5 um apart in 10 x 10 um) against Hct 0.068:
   the crowded cells are less deformed (paper, 3.3). */
static void test_e4_hematocrit(void)
{
    e4_result lo, hi;
    e4_run(20e-6, 1, 0.5e-3, &lo);
    e4_run(10e-6, 2, 0.5e-3, &hi);
    NOTE("E4 parachute measure at 0.5 ms: Hct 0.068 %.4f, Hct 0.27 %.4f (rest %.4f); energy %.3e vs %.3e J/m",
         lo.para_flow, hi.para_flow, lo.para_rest, lo.e_flow_max, hi.e_flow_max);
    CHECK(hi.para_flow < lo.para_flow, "Hct 0.27 is not less deformed: %.4f vs %.4f", hi.para_flow, lo.para_flow);
}

#define PAPER_TESTS                                                                        \
    {"E4: parachute in Poiseuille flow, recovery after the stop", test_e4_parachute_recovery}, \
    {"E4: less deformed at Hct 0.27 than at 0.068", test_e4_hematocrit},
