/* rbc_run - run any experiment of the paper from key=value arguments.

   Build:  make   (or: cc -O3 -march=native -I. tools/rbc_run.c -o rbc_run -llapack -lblas -lz -lm)
   Usage:  rbc_run case=shear t_end=0.02 out=out/shear ...
           rbc_run config=my.cfg shear_rate=750        (a file of key=value lines)
           rbc_run --help                              (every key, unit, default)

   Each case defaults to the paper's set-up (SPEC.md section 4):
     relax       E1: rest shape by area reduction (no fluid)
     rest        E2: a rest shape in a 20 x 20 um box of still plasma
     shear       E3: a cell at the centre of a 20 x 20 um Couette box, 500 1/s
     poiseuille  E4: cells in a 20 x 10 um channel driven by -dp/dx (Re 0.17),
                 long axis across the channel, flow stopped at t_stop
     migrate     E5: a cell 5 um above the bottom wall, 20 x 20 um, 750 1/s
   Moduli are in J/m per unit depth: the paper's "N m" values times 100
   (SPEC.md section 3). Files (SI units) go to out/: series.csv (written as
   the run goes, as series.csv.part until the end), cells_final.csv, VTK
   (fluid_*.vti, cells_*.vtp, fluid.pvd, cells.pvd, final_*.vtk ASCII) and
   PNG pictures. A bad key, value or range is reported with the key (and
   the file line) before any work. Exit status 0 on success. */
#define _POSIX_C_SOURCE 200809L
#define RBC_IB_IMPLEMENTATION
#include "../rbc_ib.h"
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "rbc_run_keys.h"

static int mkdirs(const char *path)
{
    char buf[1024];
    size_t i, n = strlen(path);
    if (n >= sizeof buf) return -1;
    strcpy(buf, path);
    for (i = 1; i <= n; ++i)
        if (buf[i] == '/' || buf[i] == 0) {
            const char c = buf[i];
            buf[i] = 0;
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
            buf[i] = c;
        }
    return 0;
}

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int main(int argc, char **argv)
{
    static kv list[512];
    int n = 0, i, k, rc;
    params p;
    char casename[32] = "shear", msg[1024], path[2048];
    rbc_relax_config rcfg;
    rbc_sim_config sc;
    rbc_sim *sim = NULL;
    double *rx = NULL, *ry = NULL, *px = NULL, *py = NULL;
    for (i = 1; i < argc; ++i) {
        char where[64];
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            help();
            return 0;
        }
        snprintf(where, sizeof where, "argument %d", i);
        if (!strncmp(argv[i], "config=", 7)) {
            if (read_config(argv[i] + 7, list, &n, 512)) return 2;
        } else if (add_pair(list, &n, 512, argv[i], where))
            return 2;
    }
    for (i = 0; i < n; ++i)
        if (!strcmp(list[i].key, "case")) snprintf(casename, sizeof casename, "%s", list[i].val);
    if (strcmp(casename, "relax") && strcmp(casename, "rest") && strcmp(casename, "shear") &&
        strcmp(casename, "poiseuille") && strcmp(casename, "migrate")) {
        fprintf(stderr, "rbc_run: case='%s': must be relax, rest, shear, poiseuille or migrate\n", casename);
        return 2;
    }
    defaults(&p, casename);
    for (i = 0; i < n; ++i)
        if (set_key(&p, &list[i])) return 2;
    for (i = 0; i < n; ++i)
        if (!strcmp(list[i].key, "re")) { /* U_max = Re mu/(rho H), -dp/dx = 8 mu U_max/H^2 */
            const double umax = p.re * p.mu / (p.rho * p.height);
            p.dpdx = 8 * p.mu * umax / (p.height * p.height);
        }
    if (p.ks < 0) p.ks = 1e4 * p.kb;
    /* the grid must fit the box in whole, even numbers of cells */
    {
        const double h = 10e-6 / p.grid, cx = p.width / h, cy = p.height / h;
        const long nx = (long)floor(cx + 0.5), ny = (long)floor(cy + 0.5);
        if (fabs(cx - nx) > 1e-6 * cx || nx % 2 || nx < 10) {
            fprintf(stderr, "rbc_run: width=%g m is %.6g cells of h = %g m: must be an even whole number >= 10 (grid)\n",
                    p.width, cx, h);
            return 2;
        }
        if (fabs(cy - ny) > 1e-6 * cy || ny % 2 || ny < 4) {
            fprintf(stderr, "rbc_run: height=%g m is %.6g cells of h = %g m: must be an even whole number >= 4 (grid)\n",
                    p.height, cy, h);
            return 2;
        }
        sc = rbc_sim_config_init();
        sc.fluid.length = p.width;
        sc.fluid.height = p.height;
        sc.fluid.nx = (int)nx;
        sc.fluid.ny = (int)ny;
    }
    if (p.y0 >= p.height) {
        fprintf(stderr, "rbc_run: y0=%g m: the cell centre must lie inside the channel (0, height=%g m)\n", p.y0, p.height);
        return 2;
    }
    if (!strcmp(casename, "relax") && p.cells < 1) p.cells = 1;
    if (p.check) { /* the cells as circles of radius r0 (all at height y0), before any work */
        if (p.cells > 0 && !(p.y0 - p.radius > 0 && p.y0 + p.radius < p.height)) {
            fprintf(stderr, "rbc_run: y0=%g m: the cells (radius=%g m) reach outside the box (0, height=%g m)\n", p.y0,
                    p.radius, p.height);
            return 2;
        }
        printf("rbc_run: case=%s: keys valid\n", casename);
        return 0;
    }
    /* rest shape */
    rcfg = rbc_relax_config_init(p.s_star);
    rcfg.membrane = rbc_membrane_init(p.nodes, p.radius, p.kb, p.s_star);
    rcfg.membrane.kl = p.kl;
    rcfg.membrane.ks = p.ks;
    rx = (double *)malloc(sizeof(double) * 4 * (size_t)p.nodes);
    if (!rx) return fprintf(stderr, "rbc_run: out of memory\n"), 1;
    ry = rx + p.nodes;
    px = ry + p.nodes;
    py = px + p.nodes;
    if (mkdirs(p.out)) {
        fprintf(stderr, "rbc_run: out=%s: cannot create the directory: %s\n", p.out, strerror(errno));
        return 1;
    }
    if (strcmp(p.restart, "none") != 0) {
        if (rbc_sim_load(p.restart, NULL, &sim, msg, sizeof msg) != RBC_SUCCESS)
            return fprintf(stderr, "rbc_run: restart=%s: %s\n", p.restart, msg), 2;
        p.cells = rbc_sim_cell_count(sim);
        fprintf(stderr, "rbc_run: restart from %s at t = %g s (%d cells); the case keys for the set-up are ignored\n",
                p.restart, rbc_sim_time(sim), p.cells);
        goto run;
    }
    fprintf(stderr, "rbc_run: case=%s, rest shape s*=%g (N=%d, r0=%g m, kl=%g, kb=%g, ks=%g J/m)...\n", casename, p.s_star,
            p.nodes, p.radius, p.kl, p.kb, p.ks);
    {
        static double hist[3 * 100000];
        int nh = 0;
        rbc_relax_result res;
        FILE *fp;
        rcfg.history_every = 200;
        rc = rbc_relax(&rcfg, rx, ry, &res, hist, 100000, &nh, msg, sizeof msg);
        if (rc != RBC_SUCCESS) return fprintf(stderr, "rbc_run: %s\n", msg), 1;
        snprintf(path, sizeof path, "%s/relax_energy.csv", p.out);
        fp = fopen(path, "w");
        if (!fp) return fprintf(stderr, "rbc_run: cannot write %s: %s\n", path, strerror(errno)), 1;
        fprintf(fp, "t,e_elastic,e_kinetic\n");
        for (k = 0; k < nh; ++k) fprintf(fp, "%.17g,%.17g,%.17g\n", hist[3 * k], hist[3 * k + 1], hist[3 * k + 2]);
        if (fclose(fp) != 0) return fprintf(stderr, "rbc_run: writing %s failed\n", path), 1;
        fprintf(stderr, "rbc_run: rest shape after %ld steps (%.2f s simulated): E = %.4e J/m\n", res.steps, res.time,
                res.energy.total);
    }
    /* fluid and cells */
    sc.fluid.dt = p.dt;
    sc.fluid.viscosity = p.mu;
    sc.fluid.density = p.rho;
    sc.fluid.wall_speed_bottom = 0.5 * p.shear_rate * p.height;
    sc.fluid.wall_speed_top = -0.5 * p.shear_rate * p.height;
    sc.fluid.body_force_x = p.dpdx;
    if (rbc_sim_create(&sc, NULL, &sim, msg, sizeof msg) != RBC_SUCCESS) return fprintf(stderr, "rbc_run: %s\n", msg), 2;
    for (k = 0; k < p.cells; ++k) {
        const double cx = (k + 0.5) * p.width / p.cells;
        const double ang = !strcmp(casename, "poiseuille") ? 90.0 : 0.0;
        rbc_polygon_place(p.nodes, rx, ry, cx, p.y0, ang, px, py);
        rc = rbc_sim_add_cell(sim, &rcfg.membrane, px, py, NULL);
        if (rc != RBC_SUCCESS) {
            fprintf(stderr, "rbc_run: cell %d at (x=%g, y0=%g m) does not fit the box (%g x %g m): %s\n", k, cx, p.y0,
                    p.width, p.height, rbc_sim_message(sim));
            return 2;
        }
    }
run:
    {
        /* relax: the rest shape alone, written once at t = 0; a restart runs
           from its time to t_end */
        const long nsteps = strcmp(casename, "relax") ? (long)floor((p.t_end - rbc_sim_time(sim)) / p.dt + 0.5) : 0;
        char **vtifiles = NULL, **vtpfiles = NULL;
        double *times = NULL, t0 = wall_s(), tlast = t0, A0[1000], P0[1000], dA[1000], dP[1000];
        int nout = 0, cap = 0, stopped = 0;
        long step, nsteps_done = -1;
        FILE *series, *fflux;
        double q0 = 0;
        char spath[2048], sfinal[2048];
        snprintf(spath, sizeof spath, "%s/series.csv.part", p.out);
        snprintf(sfinal, sizeof sfinal, "%s/series.csv", p.out);
        series = fopen(spath, "w");
        if (!series) return fprintf(stderr, "rbc_run: cannot write %s: %s\n", spath, strerror(errno)), 1;
        fputs(rbc_series_header(), series);
        snprintf(path, sizeof path, "%s/cells_initial.csv", p.out);
        if ((rc = rbc_write_cells_csv(sim, path, msg, sizeof msg)) != RBC_SUCCESS) return fprintf(stderr, "rbc_run: %s\n", msg), 1;
        {
            /* the cell-free discrete flux at this -dp/dx: the nodal parabola
               (exact for the 5-point Laplacian) plus the Couette part */
            const rbc_fluid_config fc = rbc_fluid_config_get(rbc_sim_fluid(sim));
            const double hh = fc.height / fc.ny;
            q0 = 0;
            for (k = 0; k <= fc.ny; ++k) {
                const double yy = k * hh, w = (k == 0 || k == fc.ny) ? 0.5 : 1.0;
                q0 += w * hh * (fc.body_force_x * yy * (fc.height - yy) / (2 * fc.viscosity) + fc.wall_speed_bottom +
                                (fc.wall_speed_top - fc.wall_speed_bottom) * yy / fc.height);
            }
        }
        snprintf(path, sizeof path, "%s/flux.csv", p.out);
        fflux = fopen(path, "w");
        if (!fflux) return fprintf(stderr, "rbc_run: cannot write %s: %s\n", path, strerror(errno)), 1;
        fprintf(fflux, "t,flux,flux_cell_free,ratio\n");
        for (k = 0; k < p.cells && k < 1000; ++k) {
            rbc_cell_state st;
            memset(&st, 0, sizeof st);
            rbc_sim_cell_state(sim, k, &st);
            A0[k] = st.measures.area;
            P0[k] = st.measures.perimeter;
            dA[k] = dP[k] = 0;
        }
        for (step = 0; step <= nsteps; ++step) {
            if (step > 0) {
                if (!stopped && p.t_stop > 0 && rbc_sim_time(sim) >= p.t_stop - 0.5 * p.dt) {
                    rbc_fluid_set_body_force(rbc_sim_fluid(sim), 0, 0);
                    rbc_fluid_set_wall_speeds(rbc_sim_fluid(sim), 0, 0);
                    stopped = 1;
                    fprintf(stderr, "rbc_run: flow stopped at t = %g s\n", rbc_sim_time(sim));
                }
                if ((rc = rbc_sim_step(sim)) != RBC_SUCCESS) {
                    /* the step is transactional: the state is the last good one */
                    char ck[2048];
                    fclose(series);
                    snprintf(ck, sizeof ck, "%s/last_good.ckp", p.out);
                    fprintf(stderr, "rbc_run: %s: %s (data so far in %s)\n", rbc_result_string(rc), rbc_sim_message(sim), spath);
                    if (rc == RBC_ERROR_MEMBRANE_FOLDED || rc == RBC_ERROR_MEMBRANE_SELF_INTERSECTING ||
                        rc == RBC_ERROR_NONFINITE)
                        /* the membrane forces are explicit in time: a stiff membrane needs a small dt */
                        fprintf(stderr,
                                "rbc_run: hint: the membrane forces are explicit; with kl = %g, kb = %g J/m try a smaller "
                                "dt than %g s (3e-10 J/m runs at 1e-6 s, 1e-9 J/m at 2.5e-7 s)\n",
                                p.kl, p.kb, p.dt);
                    if (rbc_sim_save(sim, ck, msg, sizeof msg) == RBC_SUCCESS)
                        fprintf(stderr, "rbc_run: the last good state (t = %g s) is in %s (restart=%s)\n", rbc_sim_time(sim), ck, ck);
                    else
                        fprintf(stderr, "rbc_run: could not save the last good state: %s\n", msg);
                    return 1;
                }
                if (p.checkpoint_every > 0 && step % p.checkpoint_every == 0) {
                    char ck[2048];
                    snprintf(ck, sizeof ck, "%s/checkpoint.ckp", p.out);
                    if (rbc_sim_save(sim, ck, msg, sizeof msg) != RBC_SUCCESS) return fprintf(stderr, "rbc_run: %s\n", msg), 1;
                }
                for (k = 0; k < p.cells && k < 1000; ++k) {
                    rbc_cell_state st;
                    memset(&st, 0, sizeof st);
                    rbc_sim_cell_state(sim, k, &st);
                    dA[k] = fmax(dA[k], fabs(st.measures.area / A0[k] - 1));
                    dP[k] = fmax(dP[k], fabs(st.measures.perimeter / P0[k] - 1));
                }
            }
            if (p.stop_center > 0 && step > 0) {
                int near = 1;
                for (k = 0; k < p.cells; ++k) {
                    rbc_cell_state st;
                    memset(&st, 0, sizeof st);
                    rbc_sim_cell_state(sim, k, &st);
                    near &= fabs(st.measures.cy - 0.5 * p.height) < p.stop_center;
                }
                if (near) {
                    fprintf(stderr, "rbc_run: every centroid within %g m of the centre line at t = %g s\n", p.stop_center,
                            rbc_sim_time(sim));
                    nsteps_done = step;
                    step = nsteps; /* write the last output now */
                }
            }
            if (step % p.every == 0 || step == nsteps) {
                {
                    const double q = rbc_fluid_flux(rbc_sim_fluid(sim));
                    const double qf = stopped ? 0.0 : q0;
                    fprintf(fflux, "%.17g,%.17g,%.17g,%.17g\n", rbc_sim_time(sim), q, qf, qf != 0 ? q / qf : 0.0);
                    fflush(fflux);
                }
                if (rbc_series_rows(series, sim) != RBC_SUCCESS) {
                    fclose(series);
                    return fprintf(stderr, "rbc_run: writing %s failed: %s\n", spath, strerror(errno)), 1;
                }
                if (p.vtk) {
                    char fv[64], fp_[64];
                    if (nout == cap) {
                        cap = cap ? 2 * cap : 64;
                        vtifiles = (char **)realloc(vtifiles, sizeof(char *) * (size_t)cap);
                        vtpfiles = (char **)realloc(vtpfiles, sizeof(char *) * (size_t)cap);
                        times = (double *)realloc(times, sizeof(double) * (size_t)cap);
                        if (!vtifiles || !vtpfiles || !times) return fprintf(stderr, "rbc_run: out of memory\n"), 1;
                    }
                    snprintf(fv, sizeof fv, "fluid_%06d.vti", nout);
                    snprintf(fp_, sizeof fp_, "cells_%06d.vtp", nout);
                    vtifiles[nout] = strdup(fv);
                    vtpfiles[nout] = strdup(fp_);
                    times[nout] = rbc_sim_time(sim);
                    snprintf(path, sizeof path, "%s/%s", p.out, fv);
                    rc = rbc_write_vti(sim, path, msg, sizeof msg);
                    snprintf(path, sizeof path, "%s/%s", p.out, fp_);
                    if (rc == RBC_SUCCESS) rc = rbc_write_vtp(sim, path, msg, sizeof msg);
                    ++nout;
                    snprintf(path, sizeof path, "%s/fluid.pvd", p.out);
                    if (rc == RBC_SUCCESS) rc = rbc_write_pvd(path, nout, times, (const char *const *)vtifiles, msg, sizeof msg);
                    snprintf(path, sizeof path, "%s/cells.pvd", p.out);
                    if (rc == RBC_SUCCESS) rc = rbc_write_pvd(path, nout, times, (const char *const *)vtpfiles, msg, sizeof msg);
                    if (rc != RBC_SUCCESS) return fprintf(stderr, "rbc_run: %s\n", msg), 1;
                }
                if (p.png) {
                    const int pwid = p.png_width, phei = (int)(p.png_width * p.height / p.width * 0.9) + 20;
                    snprintf(path, sizeof path, "%s/frame_%06ld.png", p.out, step / p.every);
                    if ((rc = rbc_render_png(sim, path, pwid, phei, msg, sizeof msg)) != RBC_SUCCESS)
                        return fprintf(stderr, "rbc_run: %s\n", msg), 1;
                }
            }
            if (wall_s() - tlast > 2.0 && step > 0) {
                const double el = wall_s() - t0, rate = step / el;
                tlast = wall_s();
                fprintf(stderr, "  t = %.4g ms of %.4g ms (%.0f %%), %.0f steps/s, ETA %.0f s\n", 1e3 * rbc_sim_time(sim),
                        1e3 * p.t_end, 100.0 * step / nsteps, rate, (nsteps - step) / rate);
            }
        }
        fclose(fflux);
        if (fclose(series) != 0 || rename(spath, sfinal) != 0)
            return fprintf(stderr, "rbc_run: finishing %s failed: %s\n", sfinal, strerror(errno)), 1;
        snprintf(path, sizeof path, "%s/cells_final.csv", p.out);
        if ((rc = rbc_write_cells_csv(sim, path, msg, sizeof msg)) == RBC_SUCCESS) {
            char g[2048];
            snprintf(g, sizeof g, "%s/final_fluid.vtk", p.out);
            snprintf(path, sizeof path, "%s/final_cells.vtk", p.out);
            rc = rbc_write_vtk_legacy(sim, g, path, msg, sizeof msg);
        }
        if (rc == RBC_SUCCESS) {
            snprintf(path, sizeof path, "%s/final.png", p.out);
            rc = rbc_render_png(sim, path, p.png_width, (int)(p.png_width * p.height / p.width * 0.9) + 20, msg, sizeof msg);
        }
        if (rc != RBC_SUCCESS) return fprintf(stderr, "rbc_run: %s\n", msg), 1;
        printf("rbc_run: case=%s done: %ld steps, t = %.6g s, %.1f s wall\n", casename, nsteps_done >= 0 ? nsteps_done : nsteps, rbc_sim_time(sim),
               wall_s() - t0);
        for (k = 0; k < p.cells && k < 1000; ++k) {
            rbc_cell_state st;
            memset(&st, 0, sizeof st);
            rbc_sim_cell_state(sim, k, &st);
            printf("  cell %d: max |dA/A| = %.2e, max |dP/P| = %.2e, angle %.2f deg, marker %.1f deg, centre (%.4g, %.4g) um, "
                   "E = %.4e J/m\n",
                   k, dA[k], dP[k], st.measures.angle_deg, st.marker_deg, 1e6 * st.measures.cx, 1e6 * st.measures.cy,
                   st.energy.total);
        }
        printf("  files in %s/: series.csv, flux.csv, cells_initial.csv, cells_final.csv, relax_energy.csv%s%s, final.png, final_*.vtk\n", p.out,
               p.vtk ? ", fluid.pvd + cells.pvd (open in ParaView)" : "", p.png ? ", frame_*.png" : "");
        for (k = 0; k < nout; ++k) free(vtifiles[k]), free(vtpfiles[k]);
        free(vtifiles);
        free(vtpfiles);
        free(times);
    }
    rbc_sim_destroy(sim);
    free(rx);
    return 0;
}
