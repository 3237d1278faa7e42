/* Writes the files that check_vtk.py reads back with the VTK library:
   an asymmetric PNG and its raw pixels, and three outputs of a two-cell run
   (one cell across the periodic edge): .vti, .vtp, .pvd, series.csv,
   legacy .vtk. Usage: io_fixture DIR */
#define RBC_IB_IMPLEMENTATION
#include "../rbc_ib.h"
#include <stdio.h>
#include <stdlib.h>

static int fail(const char *what, const char *msg)
{
    fprintf(stderr, "io_fixture: %s: %s\n", what, msg);
    return 1;
}

int main(int argc, char **argv)
{
    char msg[512], path[1024], name[3][64], *names[3];
    const int W = 37, H = 23; /* odd sizes: a flip or a transpose shows */
    unsigned char *rgb = (unsigned char *)malloc(3 * W * H);
    rbc_sim_config c = rbc_sim_config_init();
    rbc_relax_config rc = rbc_relax_config_init(0.7);
    rbc_sim *s;
    double x[24], y[24], px[24], py[24], times[3];
    FILE *fp;
    int i, j, k;
    if (argc < 2 || !rgb) return 2;
    for (j = 0; j < H; ++j)
        for (i = 0; i < W; ++i) {
            rgb[3 * (j * W + i)] = (unsigned char)(7 * i);
            rgb[3 * (j * W + i) + 1] = (unsigned char)(11 * j);
            rgb[3 * (j * W + i) + 2] = (unsigned char)((i == 3 && j == 1) ? 255 : (i * j) % 7);
        }
    snprintf(path, sizeof path, "%s/test.png", argv[1]);
    if (rbc_write_png(path, W, H, rgb, msg, sizeof msg)) return fail("png", msg);
    snprintf(path, sizeof path, "%s/test.rgb", argv[1]);
    fp = fopen(path, "wb");
    if (!fp || fwrite(rgb, 1, 3 * W * H, fp) != (size_t)(3 * W * H) || fclose(fp)) return fail("rgb", path);
    c.fluid.nx = c.fluid.ny = 40;
    c.fluid.length = c.fluid.height = 20e-6;
    c.fluid.wall_speed_bottom = 5e-3;
    c.fluid.wall_speed_top = -5e-3;
    rc.membrane = rbc_membrane_init(24, 2.8e-6, 3e-10, 0.7);
    if (rbc_relax(&rc, x, y, NULL, NULL, 0, NULL, msg, sizeof msg)) return fail("relax", msg);
    if (rbc_sim_create(&c, NULL, &s, msg, sizeof msg)) return fail("sim", msg);
    rbc_polygon_place(24, x, y, 1e-6, 10e-6, 20.0, px, py); /* across x = 0 */
    if (rbc_sim_add_cell(s, &rc.membrane, px, py, NULL)) return fail("cell 0", rbc_sim_message(s));
    rbc_polygon_place(24, x, y, 12e-6, 8e-6, -10.0, px, py);
    if (rbc_sim_add_cell(s, &rc.membrane, px, py, NULL)) return fail("cell 1", rbc_sim_message(s));
    snprintf(path, sizeof path, "%s/series.csv", argv[1]);
    fp = fopen(path, "w");
    if (!fp) return fail("series", path);
    fputs(rbc_series_header(), fp);
    for (k = 0; k < 3; ++k) {
        for (i = 0; i < 5; ++i)
            if (rbc_sim_step(s)) return fail("step", rbc_sim_message(s));
        rbc_series_rows(fp, s);
        snprintf(name[k], sizeof name[k], "cells_%d.vtp", k);
        names[k] = name[k];
        times[k] = rbc_sim_time(s);
        snprintf(path, sizeof path, "%s/%s", argv[1], name[k]);
        if (rbc_write_vtp(s, path, msg, sizeof msg)) return fail("vtp", msg);
        snprintf(path, sizeof path, "%s/fluid_%d.vti", argv[1], k);
        if (rbc_write_vti(s, path, msg, sizeof msg)) return fail("vti", msg);
    }
    fclose(fp);
    snprintf(path, sizeof path, "%s/cells.pvd", argv[1]);
    if (rbc_write_pvd(path, 3, times, (const char *const *)names, msg, sizeof msg)) return fail("pvd", msg);
    {
        char g[1024];
        snprintf(g, sizeof g, "%s/grid.vtk", argv[1]);
        snprintf(path, sizeof path, "%s/cells.vtk", argv[1]);
        if (rbc_write_vtk_legacy(s, g, path, msg, sizeof msg)) return fail("legacy", msg);
    }
    snprintf(path, sizeof path, "%s/frame.png", argv[1]);
    if (rbc_render_png(s, path, 300, 250, msg, sizeof msg)) return fail("render", msg);
    rbc_sim_destroy(s);
    free(rgb);
    return 0;
}
