// msyn bvh: BVH mocap -> the three right-arm flexion targets as a trajectory CSV
// (and optionally all 32 skeleton DOF), through the CMU mapping.
#include "cli.h"
#include "cmu_mapping.h"
#include "csv_table.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: msyn bvh FILE.bvh --out FLEXION.csv [--from S] [--to S] [--rate HZ]\n"
            "                [--dofs DOFS.csv]\n\n"
            "Maps a BVH motion (CMU cgspeed joint names) onto the 21-body skeleton and\n"
            "writes the right shoulder, elbow and wrist flexion (degrees) as\n"
            "time_s,shoulder_flexion_deg,elbow_flexion_deg,wrist_flexion_deg.\n"
            "Time 0 is the first motion frame (CMU frame 1; frame 0 is a T-pose).\n"
            "  --from S, --to S   time window (default: the whole motion)\n"
            "  --rate HZ          resample with cubic splines (default: the file's frame rate;\n"
            "                     `msyn pipeline` takes any rate, its step dividing the period)\n"
            "  --dofs FILE        also write all 32 DOF (degrees; root translation in m)\n"
            "Conventions: shoulder flexion is the middle angle of abduction -> flexion ->\n"
            "rotation in the thorax frame (asin of the upper arm's forward component),\n"
            "elbow flexion the included-angle complement, wrist flexion palm-ward in the\n"
            "pronated forearm frame. Exit 0 ok, 1 internal error, 2 bad input.\n");
}

// Write a trajectory's columns cols (DOF indices, -1 = time) with names; degrees except root translation.
static int write_columns(const char *path, const msyn_trajectory *tr, const int *cols,
                         const char *const *names, int nc, char *err, size_t n)
{
    msyn_table t;
    if (msyn_table_init(&t, tr->n, nc, names, NULL, NULL))
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    for (int i = 0; i < tr->n; i++)
        for (int c = 0; c < nc; c++) {
            int d = cols[c];
            double v = d < 0 ? tr->t0 + i * tr->dt : tr->q[(size_t)i * tr->n_dof + d];
            t.data[(size_t)i * nc + c] = d < 0 ? v : d < 3 ? v : v * 180.0 / M_PI;
        }
    int rc = msyn_table_write(path, &t, 9, err, n);
    msyn_table_free(&t);
    return rc;
}

// The command line.
typedef struct bvh_args {
    const char *out, *dofs, *in;
    double from, to, rate;
} bvh_args;

// The options into a; -1 to go on, else the exit status.
static int parse_args(bvh_args *a, int argc, char **argv)
{
    static const struct option opts[] = {{"out", required_argument, 0, 'o'},
                                         {"from", required_argument, 0, 'f'},
                                         {"to", required_argument, 0, 't'},
                                         {"rate", required_argument, 0, 'r'},
                                         {"dofs", required_argument, 0, 'd'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    optind = 1;
    for (int c; (c = getopt_long(argc, argv, "o:f:t:r:d:h", opts, NULL)) != -1;) {
        int bad = 0;
        if (c == 'o')
            a->out = optarg;
        else if (c == 'd')
            a->dofs = optarg;
        else if (c == 'f')
            bad = msyn_cli_double("bvh", "from", optarg, &a->from);
        else if (c == 't')
            bad = msyn_cli_double("bvh", "to", optarg, &a->to);
        else if (c == 'r')
            bad = msyn_cli_double("bvh", "rate", optarg, &a->rate);
        else if (c == 'h')
            return help(stdout), MSYN_EXIT_OK;
        else
            return help(stderr), MSYN_EXIT_BAD_INPUT;
        if (bad)
            return MSYN_EXIT_BAD_INPUT;
    }
    if (optind < argc)
        a->in = argv[optind++];
    if (!a->in || optind < argc || !a->out) {
        fprintf(stderr, "msyn bvh: %s\n",
                !a->in ? "missing FILE.bvh" : !a->out ? "missing --out FILE.csv" : "unexpected argument");
        help(stderr);
        return MSYN_EXIT_BAD_INPUT;
    }
    return -1;
}

// The flexion angles to --out and, with --dofs, every DOF; 0 or a negative code with a message.
static int write_outputs(const bvh_args *a, const msyn_mocap *m, const msyn_trajectory *tr, char *err,
                         size_t n)
{
    static const char *const names[] = {"time_s", "shoulder_flexion_deg", "elbow_flexion_deg",
                                        "wrist_flexion_deg"};
    msyn_body_spec specs[MSYN_SKEL_BODIES];
    int rc = msyn_skeleton_table(&m->dims, 72, specs, err, n);
    if (rc)
        return rc;
    // DOF indices of the flexion hinges, by name from a scratch skeleton's naming rule.
    int cols[4] = {-1, -1, -1, -1};
    int d = 6;
    for (int b = 1; b < MSYN_SKEL_BODIES; b++)
        for (int h = 0; specs[b].joint == MSYN_JOINT_HINGES && h < specs[b].n_hinges; h++, d++) {
            char nm[2 * MSYN_SK_NAME];
            snprintf(nm, sizeof nm, "%s_%s", specs[b].joint_name, specs[b].dof_name[h]);
            for (int k = 0; k < 3; k++)
                if (!strcmp(nm, msyn_skeleton_flexion_dofs[k]))
                    cols[1 + k] = d;
        }
    if ((rc = write_columns(a->out, tr, cols, names, 4, err, n)) || !a->dofs)
        return rc;
    int dc[1 + MSYN_SKEL_DOF];
    char nbuf[1 + MSYN_SKEL_DOF][2 * MSYN_SK_NAME + 8];
    const char *dn[1 + MSYN_SKEL_DOF];
    static const char *const root[6] = {"root_tx_m", "root_ty_m", "root_tz_m",
                                        "root_yaw_deg", "root_pitch_deg", "root_roll_deg"};
    dc[0] = -1, dn[0] = "time_s";
    int k = 1;
    for (int r = 0; r < 6; r++, k++)
        dc[k] = r, dn[k] = root[r];
    for (int b = 1; b < MSYN_SKEL_BODIES; b++)
        for (int h = 0; specs[b].joint == MSYN_JOINT_HINGES && h < specs[b].n_hinges; h++, k++) {
            snprintf(nbuf[k], sizeof nbuf[k], "%s_%s_deg", specs[b].joint_name, specs[b].dof_name[h]);
            dc[k] = k - 1, dn[k] = nbuf[k];
        }
    return write_columns(a->dofs, tr, dc, dn, k, err, n);
}

// The BVH's fit and trajectory, then the files; an exit status.
static int convert(bvh_args *a, const msyn_bvh *bvh)
{
    char err[512];
    msyn_mocap m;
    msyn_trajectory tr = {0};
    int status = MSYN_EXIT_BAD_INPUT;
    if (msyn_mocap_init(&m, bvh, &msyn_cmu_map, err, sizeof err)) {
        fprintf(stderr, "msyn bvh: %s: %s\n", a->in, err);
        return status;
    }
    if (a->rate == 0)
        a->rate = 1.0 / bvh->frame_time;
    if (a->from < 0 || (a->to >= 0 && a->to <= a->from) || a->rate < 0) {
        fprintf(stderr, "msyn bvh: --from/--to/--rate: need 0 <= from < to and rate > 0\n");
    } else if (msyn_mocap_trajectory(&m, a->from, a->to, a->rate, &tr, err, sizeof err)) {
        fprintf(stderr, "msyn bvh: %s: %s\n", a->in, err);
    } else if (write_outputs(a, &m, &tr, err, sizeof err)) {
        fprintf(stderr, "msyn bvh: %s\n", err);
        status = MSYN_EXIT_INTERNAL;
    } else {
        printf("%s: %d frames at %.1f Hz -> %d rows at %.1f Hz (%.3f..%.3f s); subject %.3f m\n",
               a->in, bvh->n_frames, 1.0 / bvh->frame_time, tr.n, a->rate, tr.t0,
               tr.t0 + (tr.n - 1) * tr.dt, msyn_skeleton_dims_stature(&m.dims));
        printf("wrote %s%s%s\n", a->out, a->dofs ? " and " : "", a->dofs ? a->dofs : "");
        status = MSYN_EXIT_OK;
    }
    msyn_trajectory_free(&tr);
    return status;
}

int msyn_cmd_bvh(int argc, char **argv)
{
    bvh_args a = {.to = -1};
    int status = parse_args(&a, argc, argv);
    if (status >= 0)
        return status;
    char err[512];
    msyn_bvh bvh;
    if (msyn_bvh_read(a.in, &bvh, err, sizeof err)) {
        fprintf(stderr, "msyn bvh: %s\n", err);
        return MSYN_EXIT_BAD_INPUT;
    }
    status = convert(&a, &bvh);
    msyn_bvh_free(&bvh);
    return status;
}
