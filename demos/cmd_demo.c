// msyn demo: the bench arm driven by a burst of biceps, then triceps
// excitation; prints peak angles and torques, writes a CSV and a PNG plot.
#include "arm_muscles.h"
#include "bench_arm.h"
#include "cli.h"
#include "csv_table.h"
#include "muscle_layer.h"
#include "plot.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(FILE *fp)
{
    fprintf(fp, "usage: msyn demo [--out DIR]\n\n"
                "Bench arm (3 hinge links, 6 Hill muscles) under gravity: biceps (m3)\n"
                "excited 0.2-0.6 s, triceps (m4) 0.8-1.2 s, all others at rest, 2 s at 1 ms.\n"
                "Writes DIR/arm.csv and DIR/arm.png (default DIR: out/demo).\n");
}

int msyn_cmd_demo(int argc, char **argv)
{
    const char *out = "out/demo";
    static const struct option opts[] = {{"out", required_argument, 0, 'o'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    optind = 1;
    for (int c; (c = getopt_long(argc, argv, "o:h", opts, NULL)) != -1;) {
        if (c == 'o')
            out = optarg;
        else if (c == 'h')
            return help(stdout), MSYN_EXIT_OK;
        else
            return help(stderr), MSYN_EXIT_BAD_INPUT;
    }
    if (optind < argc) {
        fprintf(stderr, "msyn demo: unexpected argument '%s'\n", argv[optind]);
        return MSYN_EXIT_BAD_INPUT;
    }
    if (msyn_cli_mkdir("demo", out))
        return MSYN_EXIT_BAD_INPUT;

    msyn_bench_arm arm;
    if (msyn_bench_arm_create(&arm))
        return MSYN_EXIT_INTERNAL;
    msyn_muscle_def defs[MSYN_ARM_MUSCLES];
    msyn_arm_muscle_defaults(defs, arm.joint);
    msyn_model_def md = msyn_default_model_def();
    md.muscles = defs;
    md.n_muscles = MSYN_ARM_MUSCLES;
    char err[256];
    msyn_model *model = msyn_model_create(&md, err, sizeof err);
    msyn_state *st = model ? msyn_state_create(model) : NULL;
    if (!st) {
        fprintf(stderr, "msyn demo: %s\n", model ? "out of memory" : err);
        msyn_model_destroy(model);
        msyn_bench_arm_destroy(&arm);
        return MSYN_EXIT_INTERNAL;
    }

    const double dt = 0.001, duration = 2.0;
    const int steps = (int)lround(duration / dt), every = 10, rows = steps / every + 1;
    const char *names[] = {"time_s",    "shoulder_deg", "elbow_deg", "wrist_deg", "m3_force_N",
                           "m4_force_N", "elbow_torque_Nm"};
    msyn_table t;
    if (msyn_table_init(&t, rows, 7, names, NULL, NULL)) {
        msyn_state_destroy(st), msyn_model_destroy(model), msyn_bench_arm_destroy(&arm);
        return MSYN_EXIT_INTERNAL;
    }
    double peak_q[3] = {-INFINITY, -INFINITY, -INFINITY}, low_q[3] = {INFINITY, INFINITY, INFINITY};
    double peak_tau = 0, peak_f[2] = {0, 0};
    int rc = 0, row = 0;
    for (int s = 0; s <= steps && !rc; s++) {
        double time = s * dt, u[MSYN_ARM_MUSCLES] = {0};
        u[2] = time >= 0.2 && time < 0.6 ? 1.0 : 0.0;
        u[3] = time >= 0.8 && time < 1.2 ? 1.0 : 0.0;
        msyn_set_excitations(st, u);
        rc = msyn_apply(model, st, dt);
        if (rc)
            break;
        double tau_elbow = st->torque[2] + st->torque[3];
        for (int k = 0; k < 3; k++) {
            double q = st->q[2 * k] * 180.0 / M_PI;
            peak_q[k] = fmax(peak_q[k], q);
            low_q[k] = fmin(low_q[k], q);
        }
        peak_tau = fmax(peak_tau, fabs(tau_elbow));
        peak_f[0] = fmax(peak_f[0], st->force[2]);
        peak_f[1] = fmax(peak_f[1], st->force[3]);
        if (s % every == 0 && row < rows) {
            double *r = t.data + row++ * 7;
            r[0] = time;
            for (int k = 0; k < 3; k++)
                r[1 + k] = st->q[2 * k] * 180.0 / M_PI;
            r[4] = st->force[2], r[5] = st->force[3], r[6] = tau_elbow;
        }
        if (s < steps)
            dWorldStep(arm.world, dt);
    }
    msyn_state_destroy(st);
    msyn_model_destroy(model);
    msyn_bench_arm_destroy(&arm);
    if (rc) {
        fprintf(stderr, "msyn demo: simulation diverged\n");
        msyn_table_free(&t);
        return MSYN_EXIT_INTERNAL;
    }
    t.n_rows = row;

    printf("bench arm, 6 muscles, %.1f s at %.0f ms: biceps burst 0.2-0.6 s, triceps 0.8-1.2 s\n",
           duration, dt * 1e3);
    printf("%-10s %12s %12s\n", "joint", "min (deg)", "max (deg)");
    for (int k = 0; k < 3; k++)
        printf("%-10s %12.2f %12.2f\n", msyn_arm_dof_short[k], low_q[k], peak_q[k]);
    printf("peak biceps force %.1f N, triceps force %.1f N, |elbow muscle torque| %.2f N m\n",
           peak_f[0], peak_f[1], peak_tau);

    char path[4200], path2[4200];
    int bad = msyn_table_write(msyn_cli_path(path, sizeof path, out, "arm.csv"), &t, 9, err,
                               sizeof err);
    if (!bad) {
        double *x = malloc(sizeof(double) * (size_t)row * 7);
        for (int c = 0; c < 7; c++)
            for (int r = 0; r < row; r++)
                x[c * row + r] = t.data[r * 7 + c];
        msyn_series ang[3], frc[2];
        for (int k = 0; k < 3; k++)
            ang[k] = (msyn_series){msyn_arm_dof_short[k], x, x + (1 + k) * row, row, 0, k};
        frc[0] = (msyn_series){"biceps (m3)", x, x + 4 * row, row, 0, 3};
        frc[1] = (msyn_series){"triceps (m4)", x, x + 5 * row, row, 0, 4};
        msyn_panel panels[2] = {{"Bench arm: joint angles", "time (s)", "angle (deg)", ang, 3},
                                {"Muscle forces", "time (s)", "force (N)", frc, 2}};
        bad = msyn_plot_lines(msyn_cli_path(path2, sizeof path2, out, "arm.png"), 900, 700, panels,
                              2, 1, err, sizeof err);
        free(x);
    }
    msyn_table_free(&t);
    if (bad) {
        fprintf(stderr, "msyn demo: %s\n", err);
        return MSYN_EXIT_INTERNAL;
    }
    printf("wrote %s and %s\n", path, path2);
    return MSYN_EXIT_OK;
}
