// msyn angles: a C3D recording and a marker map -> the right arm's flexion
// target (target.csv) and, optionally, its other DOF and the thorax's
// orientation (kinematics.csv), as `msyn pipeline` reads them.
#include "c3d.h"
#include "angles_csv.h"
#include "cli.h"
#include "csv_table.h"
#include "errors.h"
#include "marker_map.h"
#include "plot.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(FILE *fp)
{
    fprintf(
        fp,
        "usage: msyn angles FILE.c3d --map MAP.json --out TARGET.csv [--kinematics K.csv]\n"
        "                   [--plot ANGLES.png]\n\n"
        "Right-arm joint angles from markers, ISB frames (Wu et al. 2005) split into the\n"
        "skeleton's hinge angles. MAP.json names the file's label of each landmark:\n"
        "  {\"markers\": {\"STER\": ..., \"XIPH\": ..., \"C7\": ..., \"T8\": ..., \"AC\": ...,\n"
        "   \"EL\": ..., \"EM\": ..., \"RS\": ..., \"US\": ..., \"MCP2\": ..., \"MCP5\": ...,\n"
        "   \"GH\": (optional)}, \"max_gap_frames\": 10, \"gh_below_ac_m\": 0.05, \"lab_up\": \"+Z\"}\n"
        "Without GH the glenohumeral centre is AC moved gh_below_ac_m down the thorax's\n"
        "long axis. Gaps of up to max_gap_frames inside the recording are filled by a\n"
        "cubic spline; a longer gap is an error naming the marker and frames.\n"
        "  --out FILE         time_s,shoulder_flexion_deg,elbow_flexion_deg,wrist_flexion_deg\n"
        "  --kinematics FILE  time_s, root_yaw/pitch/roll_deg (the thorax in the lab),\n"
        "                     r_shoulder_abduction_deg, r_shoulder_internal_rotation_deg,\n"
        "                     r_elbow_pronation_deg, r_wrist_radial_deviation_deg\n"
        "  --plot FILE        the seven angles against time (PNG)\n"
        "One row per C3D frame, time 0 at the first. Exit 0 ok, 1 internal error, 2 bad input.\n");
}

// The seven angles, one panel each, in degrees against time.
static int plot_angles(const msyn_arm_motion *mo, const char *path)
{
    double *t = malloc(sizeof(double) * (size_t)mo->n * (1 + MSYN_ISB_DOF));
    if (!t)
        return fprintf(stderr, "msyn angles: out of memory\n"), MSYN_EXIT_INTERNAL;
    msyn_series s[MSYN_ISB_DOF];
    msyn_panel p[MSYN_ISB_DOF];
    for (int d = 0; d < MSYN_ISB_DOF; d++) {
        double *y = t + (size_t)mo->n * (1 + d);
        for (int r = 0; r < mo->n; r++)
            t[r] = r / mo->rate, y[r] = mo->q[(size_t)r * MSYN_ISB_DOF + d] * 180 / M_PI;
        s[d] = (msyn_series){msyn_isb_dof_names[d], t, y, mo->n, 0, 0};
        p[d] = (msyn_panel){msyn_isb_dof_names[d], "time (s)", "deg", &s[d], 1};
    }
    char err[512];
    int rc = msyn_plot_lines(path, 1200, 1000, p, MSYN_ISB_DOF, 2, err, sizeof err);
    free(t);
    if (rc)
        fprintf(stderr, "msyn angles: %s\n", err);
    return rc ? MSYN_EXIT_BAD_INPUT : MSYN_EXIT_OK;
}

static void report(const char *in, const msyn_arm_motion *mo, const msyn_marker_map *map)
{
    printf("%s: %d frames at %g Hz\n", in, mo->n, mo->rate);
    for (int d = 0; d < MSYN_ISB_DOF; d++) {
        double lo = INFINITY, hi = -INFINITY;
        for (int r = 0; r < mo->n; r++)
            lo = fmin(lo, mo->q[(size_t)r * MSYN_ISB_DOF + d]),
            hi = fmax(hi, mo->q[(size_t)r * MSYN_ISB_DOF + d]);
        printf("  %-30s %8.2f .. %8.2f deg\n", msyn_isb_dof_names[d], lo * 180 / M_PI, hi * 180 / M_PI);
    }
    for (int k = 0; k < MSYN_LM_COUNT; k++)
        if (mo->filled[k])
            printf("  %s (%s): %d missing samples filled\n", map->label[k], msyn_landmark_names[k],
                   mo->filled[k]);
}

int msyn_cmd_angles(int argc, char **argv)
{
    static const struct option opts[] = {{"map", required_argument, 0, 'm'},
                                         {"out", required_argument, 0, 'o'},
                                         {"kinematics", required_argument, 0, 'k'},
                                         {"plot", required_argument, 0, 'p'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    const char *mp = NULL, *out = NULL, *kin = NULL, *in = NULL, *png = NULL;
    optind = 1;
    for (int ch; (ch = getopt_long(argc, argv, "m:o:k:p:h", opts, NULL)) != -1;) {
        if (ch == 'm')
            mp = optarg;
        else if (ch == 'o')
            out = optarg;
        else if (ch == 'k')
            kin = optarg;
        else if (ch == 'p')
            png = optarg;
        else if (ch == 'h')
            return help(stdout), MSYN_EXIT_OK;
        else
            return help(stderr), MSYN_EXIT_BAD_INPUT;
    }
    if (optind < argc)
        in = argv[optind++];
    if (!in || optind < argc || !mp || !out) {
        fprintf(stderr, "msyn angles: %s\n",
                !in    ? "missing FILE.c3d"
                : !mp  ? "missing --map MAP.json"
                : !out ? "missing --out TARGET.csv"
                       : "unexpected argument");
        return help(stderr), MSYN_EXIT_BAD_INPUT;
    }
    char err[512];
    msyn_marker_map map;
    msyn_c3d c;
    msyn_arm_motion mo;
    int rc = msyn_marker_map_read(mp, &map, err, sizeof err);
    if (!rc && !(rc = msyn_c3d_read(in, &c, err, sizeof err))) {
        rc = msyn_arm_motion_from_c3d(&c, &map, in, mp, &mo, err, sizeof err);
        msyn_c3d_free(&c);
    }
    if (rc) {
        fprintf(stderr, "msyn angles: %s\n", err);
        return rc == MSYN_ENOMEM ? MSYN_EXIT_INTERNAL : MSYN_EXIT_BAD_INPUT;
    }
    int status = msyn_angles_write(&mo, out, kin, "angles");
    if (status == MSYN_EXIT_OK && png)
        status = plot_angles(&mo, png);
    if (status == MSYN_EXIT_OK) {
        report(in, &mo, &map);
        printf("wrote %s%s%s%s%s\n", out, kin ? ", " : "", kin ? kin : "", png ? ", " : "",
               png ? png : "");
    }
    msyn_arm_motion_free(&mo);
    return status;
}
