// msyn twin: generate a recorded-twin data set with known truth.
#include "cli.h"
#include "plot.h"
#include "twin.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: msyn twin [--seed S] [--throws N] [--duration S] [--bvh F.bvh --bvh-start S]\n"
            "                 --out DIR\n\n"
            "Generate a recorded twin (a simulated \"recorded human\" with known truth):\n"
            "  DIR/emg.csv         10 raw-like EMG channels at 1 kHz (V), N concatenated throws\n"
            "  DIR/target.csv      the recorded throw: time_s + shoulder/elbow/wrist flexion (deg)\n"
            "  DIR/kinematics.csv  every other DOF of that throw (deg; root translation m)\n"
            "  DIR/truth.json      hidden truth P*, W*, C*, throw boundaries (the pipeline never reads it)\n"
            "  DIR/twin.png        the recorded throw and C*(t)\n"
            "  --seed S        random seed (default 1: the bundled models/data/twin)\n"
            "  --throws N      concatenated throws in the EMG (default 22)\n"
            "  --duration S    nominal throw duration (default 1.5)\n"
            "  --bvh F.bvh     real throw for the non-muscle DOF (default models/data/cmu/124_01.bvh)\n"
            "  --bvh-start S   where the throw window starts in it (default 2.3)\n");
}

static int figure(const msyn_twin *tw, const char *dir)
{
    int n = tw->n_target;
    double *x = malloc(sizeof(double) * (size_t)n * 9);
    if (!x)
        return -1;
    for (int k = 0; k < n; k++) {
        x[k] = k / tw->def.target_rate;
        for (int j = 0; j < 3; j++)
            x[(1 + j) * n + k] = tw->target[3 * k + j] * 180 / M_PI;
        for (int j = 0; j < 5; j++)
            x[(4 + j) * n + k] = msyn_twin_coeff(tw, j, (double)k / (n - 1));
    }
    static const char *const dof[3] = {"shoulder", "elbow", "wrist"};
    static const char *const phase[5] = {"c1 wind-up", "c2 cocking", "c3 acceleration", "c4 release",
                                         "c5 follow-through"};
    msyn_series a[3], c[5];
    for (int j = 0; j < 3; j++)
        a[j] = (msyn_series){dof[j], x, x + (1 + j) * n, n, 0, j};
    for (int j = 0; j < 5; j++)
        c[j] = (msyn_series){phase[j], x, x + (4 + j) * n, n, 0, j};
    msyn_panel p[2] = {{"Recorded twin: flexion angles", "time (s)", "angle (deg)", a, 3},
                       {"True synergy coefficients C*(t)", "time (s)", "c", c, 5}};
    char path[4200], err[256];
    snprintf(path, sizeof path, "%s/twin.png", dir);
    int rc = msyn_plot_lines(path, 900, 750, p, 2, 1, err, sizeof err);
    free(x);
    return rc;
}

// Make the twin and write its files and figure; an exit status.
static int make_and_write(const msyn_twin_def *def, msyn_twin *tw, const char *out)
{
    char err[512];
    int rc = msyn_twin_make(def, tw, err, sizeof err);
    if (rc) {
        fprintf(stderr, "msyn twin: %s\n", err);
        return rc == MSYN_EIO || rc == MSYN_EPARSE || rc == MSYN_EINVAL ? MSYN_EXIT_BAD_INPUT
                                                                         : MSYN_EXIT_INTERNAL;
    }
    if (msyn_cli_mkdir("twin", out) || (rc = msyn_twin_write(tw, out, err, sizeof err)) != 0 ||
        figure(tw, out)) {
        if (rc)
            fprintf(stderr, "msyn twin: %s\n", err);
        return MSYN_EXIT_INTERNAL;
    }
    printf("twin seed %llu: %d throws, %d EMG samples x %d channels, %d target samples; wrote %s\n",
           (unsigned long long)def->seed, tw->n_throws, tw->n_emg, MSYN_TWIN_MUSCLES, tw->n_target, out);
    return MSYN_EXIT_OK;
}

int msyn_cmd_twin(int argc, char **argv)
{
    msyn_twin_def def = msyn_default_twin_def();
    const char *out = NULL;
    static const struct option opts[] = {
        {"seed", required_argument, 0, 's'},     {"throws", required_argument, 0, 'n'},
        {"duration", required_argument, 0, 'd'}, {"bvh", required_argument, 0, 'b'},
        {"bvh-start", required_argument, 0, 'B'}, {"out", required_argument, 0, 'o'},
        {"help", no_argument, 0, 'h'},           {0, 0, 0, 0}};
    optind = 1;
    long v;
    for (int c; (c = getopt_long(argc, argv, "h", opts, NULL)) != -1;) {
        switch (c) {
        case 's':
            if (msyn_cli_int("twin", "seed", optarg, 0, 2147483647L, &v))
                return MSYN_EXIT_BAD_INPUT;
            def.seed = (uint64_t)v;
            break;
        case 'n':
            if (msyn_cli_int("twin", "throws", optarg, 1, MSYN_TWIN_MAX_THROWS, &v))
                return MSYN_EXIT_BAD_INPUT;
            def.n_throws = (int)v;
            break;
        case 'd':
            if (msyn_cli_double("twin", "duration", optarg, &def.duration))
                return MSYN_EXIT_BAD_INPUT;
            break;
        case 'b': def.bvh_path = optarg; break;
        case 'B':
            if (msyn_cli_double("twin", "bvh-start", optarg, &def.bvh_start))
                return MSYN_EXIT_BAD_INPUT;
            break;
        case 'o': out = optarg; break;
        case 'h': help(stdout); return MSYN_EXIT_OK;
        default: help(stderr); return MSYN_EXIT_BAD_INPUT;
        }
    }
    if (optind < argc || !out) {
        fprintf(stderr, "msyn twin: %s\n", out ? "unexpected argument" : "--out is required");
        return MSYN_EXIT_BAD_INPUT;
    }
    if (!(def.duration >= 0.5 && def.duration <= 5.0)) {
        fprintf(stderr, "msyn twin: --duration %g s is outside [0.5, 5]\n", def.duration);
        return MSYN_EXIT_BAD_INPUT;
    }
    msyn_twin *tw = calloc(1, sizeof *tw); // large
    if (!tw) {
        fprintf(stderr, "msyn twin: out of memory\n");
        return MSYN_EXIT_INTERNAL;
    }
    int status = make_and_write(&def, tw, out);
    msyn_twin_free(tw);
    free(tw);
    return status;
}
