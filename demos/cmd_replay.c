// msyn replay: play a BVH on the 21-body skeleton with every DOF kinematic;
// write the joint trajectories as CSV and a contact sheet PNG of key frames.
#include "cli.h"
#include "cmu_mapping.h"
#include "contact_sheet.h"
#include "csv_table.h"
#include "kinematic_drive.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: msyn replay FILE.bvh --out DIR [--from S] [--to S] [--rate HZ]\n"
            "                   [--frames N] [--mass KG]\n\n"
            "Fits the 21-body skeleton's segment lengths to the BVH (CMU joint names),\n"
            "drives all 32 DOF kinematically from the mocap resampled at --rate (1000 Hz),\n"
            "steps ODE, and writes DIR/joints.csv (time_s + the 32 DOF as simulated;\n"
            "degrees, root translation in m) and DIR/contact_sheet.png (side and front\n"
            "views at N key frames, default 8). --mass sets the body mass (72 kg).\n");
}

enum { MAX_SEG = 24, MAX_KEY = 16 };

static void key_segments(const msyn_skeleton *sk, msyn_sheet_segment *seg, int *n_seg)
{
    int k = 0;
    for (int b = 0; b < sk->n_bodies && k < MAX_SEG - 1; b++) {
        msyn_sheet_segment *s = &seg[k++];
        msyn_skeleton_joint_centre(sk, b, s->a);
        msyn_skeleton_distal_end(sk, b, s->b);
        s->radius = sk->spec[b].radius;
        const char *nm = sk->spec[b].name;
        s->group = !strncmp(nm, "r_", 2) ? 1 : !strncmp(nm, "l_", 2) ? 2 : 0;
        if (b == 0) {
            // The pelvis as the bar between the hip joint centres.
            int r = msyn_skeleton_find_body(sk, "r_thigh"), l = msyn_skeleton_find_body(sk, "l_thigh");
            if (r >= 0 && l >= 0) {
                msyn_skeleton_joint_centre(sk, r, s->a);
                msyn_skeleton_joint_centre(sk, l, s->b);
                s->radius = 0.06;
            }
        }
    }
    *n_seg = k;
}

// One run (on the heap): the arguments, the mocap, the skeleton, the frames.
typedef struct replay_job {
    const char *out, *in;
    double from, to, rate, mass;
    long n_key;
    msyn_bvh bvh;
    int have_bvh;
    msyn_mocap m;
    msyn_trajectory tr;
    msyn_skeleton *sk;
    msyn_table t;
    msyn_sheet_segment seg[MAX_KEY][MAX_SEG];
    msyn_sheet_frame frames[MAX_KEY];
    int keyi[MAX_KEY], n_frames;
    double rms_deg, fwd[2];
} replay_job;

// The options into j; -1 to go on, else the exit status.
static int parse_args(replay_job *j, int argc, char **argv)
{
    static const struct option opts[] = {{"out", required_argument, 0, 'o'},
                                         {"from", required_argument, 0, 'f'},
                                         {"to", required_argument, 0, 't'},
                                         {"rate", required_argument, 0, 'r'},
                                         {"frames", required_argument, 0, 'n'},
                                         {"mass", required_argument, 0, 'm'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    optind = 1;
    for (int c; (c = getopt_long(argc, argv, "o:f:t:r:n:m:h", opts, NULL)) != -1;) {
        int bad = 0;
        if (c == 'o')
            j->out = optarg;
        else if (c == 'f')
            bad = msyn_cli_double("replay", "from", optarg, &j->from);
        else if (c == 't')
            bad = msyn_cli_double("replay", "to", optarg, &j->to);
        else if (c == 'r')
            bad = msyn_cli_double("replay", "rate", optarg, &j->rate);
        else if (c == 'm')
            bad = msyn_cli_double("replay", "mass", optarg, &j->mass);
        else if (c == 'n')
            bad = msyn_cli_int("replay", "frames", optarg, 1, MAX_KEY, &j->n_key);
        else if (c == 'h')
            return help(stdout), MSYN_EXIT_OK;
        else
            return help(stderr), MSYN_EXIT_BAD_INPUT;
        if (bad)
            return MSYN_EXIT_BAD_INPUT;
    }
    if (optind < argc)
        j->in = argv[optind++];
    if (!j->in || optind < argc || !j->out) {
        fprintf(stderr, "msyn replay: %s\n",
                !j->in ? "missing FILE.bvh" : !j->out ? "missing --out DIR" : "unexpected argument");
        help(stderr);
        return MSYN_EXIT_BAD_INPUT;
    }
    if (!(j->rate >= 10 && j->rate <= 1e5) || !(j->mass > 0 && j->mass < 500) || j->from < 0 ||
        (j->to >= 0 && j->to <= j->from)) {
        fprintf(stderr, "msyn replay: need 10 <= --rate <= 1e5, 0 < --mass < 500, 0 <= --from < --to\n");
        return MSYN_EXIT_BAD_INPUT;
    }
    return -1;
}

// The BVH, its fit and trajectory, the fitted skeleton all kinematic, the
// output table; 0 or an exit status.
static int load(replay_job *j)
{
    char err[512];
    if (msyn_bvh_read(j->in, &j->bvh, err, sizeof err)) {
        fprintf(stderr, "msyn replay: %s\n", err);
        return MSYN_EXIT_BAD_INPUT;
    }
    j->have_bvh = 1;
    if (msyn_mocap_init(&j->m, &j->bvh, &msyn_cmu_map, err, sizeof err) ||
        msyn_mocap_trajectory(&j->m, j->from, j->to, j->rate, &j->tr, err, sizeof err)) {
        fprintf(stderr, "msyn replay: %s: %s\n", j->in, err);
        return MSYN_EXIT_BAD_INPUT;
    }
    if (msyn_cli_mkdir("replay", j->out))
        return MSYN_EXIT_BAD_INPUT;
    msyn_body_spec specs[MSYN_SKEL_BODIES];
    if (msyn_skeleton_table(&j->m.dims, j->mass, specs, err, sizeof err)) {
        fprintf(stderr, "msyn replay: %s\n", err);
        return MSYN_EXIT_INTERNAL;
    }
    msyn_skeleton_def def = msyn_default_skeleton_def();
    def.bodies = specs, def.n_bodies = MSYN_SKEL_BODIES;
    if (!(j->sk = msyn_skeleton_create(&def, err, sizeof err)) ||
        msyn_skeleton_set_all_kinematic_except(j->sk, NULL)) {
        fprintf(stderr, "msyn replay: %s\n", j->sk ? "cannot mark DOF kinematic" : err);
        return MSYN_EXIT_INTERNAL;
    }
    const char *names[1 + MSYN_SKEL_DOF];
    char nbuf[MSYN_SKEL_DOF][MSYN_SK_NAME + 8];
    names[0] = "time_s";
    for (int d = 0; d < MSYN_SKEL_DOF; d++) {
        snprintf(nbuf[d], sizeof nbuf[d], "%s_%s", j->sk->dof_name[d], d < 3 ? "m" : "deg");
        names[1 + d] = nbuf[d];
    }
    if (msyn_table_init(&j->t, j->tr.n, 1 + MSYN_SKEL_DOF, names, NULL, NULL)) {
        fprintf(stderr, "msyn replay: out of memory\n");
        return MSYN_EXIT_INTERNAL;
    }
    return 0;
}

// Key frames at equal steps of the motion's angular path length (dense where
// the body moves fast: the throw, not the stance); 0 or an exit status.
static int key_frames(replay_job *j)
{
    const msyn_trajectory *tr = &j->tr;
    double total = 0, *cum = malloc(sizeof(double) * (size_t)tr->n);
    if (!cum) {
        fprintf(stderr, "msyn replay: out of memory\n");
        return MSYN_EXIT_INTERNAL;
    }
    cum[0] = 0;
    for (int i = 1; i < tr->n; i++) {
        double s2 = 0;
        for (int d = 3; d < MSYN_SKEL_DOF; d++) {
            double e = tr->q[(size_t)i * MSYN_SKEL_DOF + d] - tr->q[(size_t)(i - 1) * MSYN_SKEL_DOF + d];
            s2 += e * e;
        }
        cum[i] = total += sqrt(s2);
    }
    for (int k = 0, i = 0; k < j->n_key; k++) {
        double want = j->n_key > 1 ? total * k / (j->n_key - 1) : 0;
        while (i < tr->n - 1 && cum[i] < want)
            i++;
        j->keyi[k] = i;
    }
    free(cum);
    return 0;
}

// Every sample driven and stepped: the table's rows, the tracking error, the
// key frames' segments, the mean pelvis heading; 0 or an exit status.
static int drive(replay_job *j)
{
    char err[512];
    const msyn_trajectory *tr = &j->tr;
    msyn_skeleton *sk = j->sk;
    double se = 0;
    int key = 0;
    for (int i = 0; i < tr->n; i++) {
        const double *q = tr->q + (size_t)i * MSYN_SKEL_DOF, *qd = tr->qd + (size_t)i * MSYN_SKEL_DOF;
        msyn_skeleton_set_targets(sk, q, qd);
        msyn_skeleton_drive(sk, tr->dt);
        double *row = j->t.data + (size_t)i * (1 + MSYN_SKEL_DOF);
        row[0] = tr->t0 + i * tr->dt;
        for (int d = 0; d < MSYN_SKEL_DOF; d++) {
            double v = msyn_skeleton_dof(sk, d);
            double e = d < 3 ? 0 : remainder(v - q[d], 2 * M_PI);
            se += e * e;
            row[1 + d] = d < 3 ? v : (q[d] + e) * 180.0 / M_PI;
        }
        const dReal *R = dBodyGetRotation(sk->body[0]);
        j->fwd[0] += R[0], j->fwd[1] += R[4]; // pelvis x axis, world x and y
        while (key < j->n_key && i == j->keyi[key]) {
            key_segments(sk, j->seg[key], &j->frames[key].n_seg);
            j->frames[key].seg = j->seg[key];
            j->frames[key].time = row[0];
            key++;
        }
        if (msyn_skeleton_step(sk, tr->dt, err, sizeof err)) {
            fprintf(stderr, "msyn replay: t = %.3f s: %s\n", row[0], err);
            return MSYN_EXIT_INTERNAL;
        }
    }
    j->n_frames = key;
    j->rms_deg = sqrt(se / ((double)tr->n * (MSYN_SKEL_DOF - 3))) * 180.0 / M_PI;
    return 0;
}

// joints.csv and the contact sheet, viewed along the root's travel if it
// travels (a pitch: toward the target), else along the mean pelvis heading.
static int write_outputs(replay_job *j)
{
    char err[512], path[4200], png[4200], title[256];
    const msyn_trajectory *tr = &j->tr;
    const double *q0 = tr->q, *q1 = tr->q + (size_t)(tr->n - 1) * MSYN_SKEL_DOF;
    double dx = q1[0] - q0[0], dy = q1[1] - q0[1], fwd[2] = {j->fwd[0], j->fwd[1]};
    if (hypot(dx, dy) > 0.3)
        fwd[0] = dx, fwd[1] = dy;
    double nf = hypot(fwd[0], fwd[1]);
    double axis[3] = {nf > 0 ? fwd[0] / nf : 1, nf > 0 ? fwd[1] / nf : 0, 0};
    snprintf(title, sizeof title, "msyn replay %s: %.2f-%.2f s, %d key frames (red right, blue left)",
             j->in, tr->t0, tr->t0 + (tr->n - 1) * tr->dt, j->n_frames);
    if (msyn_table_write(msyn_cli_path(path, sizeof path, j->out, "joints.csv"), &j->t, 9, err,
                         sizeof err) ||
        msyn_contact_sheet(msyn_cli_path(png, sizeof png, j->out, "contact_sheet.png"), title,
                           j->frames, j->n_frames, axis, err, sizeof err)) {
        fprintf(stderr, "msyn replay: %s\n", err);
        return MSYN_EXIT_INTERNAL;
    }
    printf("%s: subject %.3f m, %.1f kg; %d samples at %.0f Hz, all 32 DOF kinematic\n", j->in,
           msyn_skeleton_dims_stature(&j->m.dims), j->mass, tr->n, j->rate);
    printf("kinematic tracking RMS over 26 angular DOF: %.3g deg\n", j->rms_deg);
    printf("wrote %s and %s\n", path, png);
    return 0;
}

int msyn_cmd_replay(int argc, char **argv)
{
    replay_job *j = calloc(1, sizeof *j);
    if (!j) {
        fprintf(stderr, "msyn replay: out of memory\n");
        return MSYN_EXIT_INTERNAL;
    }
    j->to = -1, j->rate = 1000, j->mass = 72, j->n_key = 8;
    int status = parse_args(j, argc, argv);
    if (status < 0 && !(status = load(j)) && !(status = key_frames(j)) && !(status = drive(j)))
        status = write_outputs(j);
    msyn_table_free(&j->t);
    msyn_skeleton_destroy(j->sk);
    msyn_trajectory_free(&j->tr);
    if (j->have_bvh)
        msyn_bvh_free(&j->bvh);
    free(j);
    return status;
}
