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

int msyn_cmd_replay(int argc, char **argv)
{
    const char *out = NULL, *in = NULL;
    double from = 0, to = -1, rate = 1000, mass = 72;
    long n_key = 8;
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
            out = optarg;
        else if (c == 'f')
            bad = msyn_cli_double("replay", "from", optarg, &from);
        else if (c == 't')
            bad = msyn_cli_double("replay", "to", optarg, &to);
        else if (c == 'r')
            bad = msyn_cli_double("replay", "rate", optarg, &rate);
        else if (c == 'm')
            bad = msyn_cli_double("replay", "mass", optarg, &mass);
        else if (c == 'n')
            bad = msyn_cli_int("replay", "frames", optarg, 1, MAX_KEY, &n_key);
        else if (c == 'h')
            return help(stdout), MSYN_EXIT_OK;
        else
            return help(stderr), MSYN_EXIT_BAD_INPUT;
        if (bad)
            return MSYN_EXIT_BAD_INPUT;
    }
    if (optind < argc)
        in = argv[optind++];
    if (!in || optind < argc || !out) {
        fprintf(stderr, "msyn replay: %s\n",
                !in ? "missing FILE.bvh" : !out ? "missing --out DIR" : "unexpected argument");
        help(stderr);
        return MSYN_EXIT_BAD_INPUT;
    }
    if (!(rate >= 10 && rate <= 1e5) || !(mass > 0 && mass < 500) || from < 0 ||
        (to >= 0 && to <= from)) {
        fprintf(stderr, "msyn replay: need 10 <= --rate <= 1e5, 0 < --mass < 500, 0 <= --from < --to\n");
        return MSYN_EXIT_BAD_INPUT;
    }
    char err[512];
    msyn_bvh bvh;
    if (msyn_bvh_read(in, &bvh, err, sizeof err)) {
        fprintf(stderr, "msyn replay: %s\n", err);
        return MSYN_EXIT_BAD_INPUT;
    }
    int status = MSYN_EXIT_BAD_INPUT;
    msyn_mocap m;
    msyn_trajectory tr = {0};
    msyn_skeleton *sk = NULL;
    msyn_table t = {0};
    msyn_sheet_segment seg[MAX_KEY][MAX_SEG];
    msyn_sheet_frame frames[MAX_KEY];
    if (msyn_mocap_init(&m, &bvh, &msyn_cmu_map, err, sizeof err) ||
        msyn_mocap_trajectory(&m, from, to, rate, &tr, err, sizeof err)) {
        fprintf(stderr, "msyn replay: %s: %s\n", in, err);
        goto done;
    }
    if (msyn_cli_mkdir("replay", out))
        goto done;
    status = MSYN_EXIT_INTERNAL;
    msyn_body_spec specs[MSYN_SKEL_BODIES];
    if (msyn_skeleton_table(&m.dims, mass, specs, err, sizeof err)) {
        fprintf(stderr, "msyn replay: %s\n", err);
        goto done;
    }
    msyn_skeleton_def def = msyn_default_skeleton_def();
    def.bodies = specs, def.n_bodies = MSYN_SKEL_BODIES;
    if (!(sk = msyn_skeleton_create(&def, err, sizeof err)) ||
        msyn_skeleton_set_all_kinematic_except(sk, NULL)) {
        fprintf(stderr, "msyn replay: %s\n", sk ? "cannot mark DOF kinematic" : err);
        goto done;
    }
    const char *names[1 + MSYN_SKEL_DOF];
    char nbuf[MSYN_SKEL_DOF][MSYN_SK_NAME + 8];
    names[0] = "time_s";
    for (int d = 0; d < MSYN_SKEL_DOF; d++) {
        snprintf(nbuf[d], sizeof nbuf[d], "%s_%s", sk->dof_name[d], d < 3 ? "m" : "deg");
        names[1 + d] = nbuf[d];
    }
    if (msyn_table_init(&t, tr.n, 1 + MSYN_SKEL_DOF, names, NULL, NULL)) {
        fprintf(stderr, "msyn replay: out of memory\n");
        goto done;
    }
    // Key frames at equal steps of the motion's angular path length (dense where
    // the body moves fast: the throw, not the stance).
    int keyi[MAX_KEY];
    {
        double total = 0, *cum = malloc(sizeof(double) * (size_t)tr.n);
        if (!cum) {
            fprintf(stderr, "msyn replay: out of memory\n");
            goto done;
        }
        cum[0] = 0;
        for (int i = 1; i < tr.n; i++) {
            double s2 = 0;
            for (int d = 3; d < MSYN_SKEL_DOF; d++) {
                double e = tr.q[(size_t)i * MSYN_SKEL_DOF + d] - tr.q[(size_t)(i - 1) * MSYN_SKEL_DOF + d];
                s2 += e * e;
            }
            cum[i] = total += sqrt(s2);
        }
        for (int k = 0, i = 0; k < n_key; k++) {
            double want = n_key > 1 ? total * k / (n_key - 1) : 0;
            while (i < tr.n - 1 && cum[i] < want)
                i++;
            keyi[k] = i;
        }
        free(cum);
    }
    double se = 0, fwd[2] = {0, 0};
    int key = 0;
    for (int i = 0; i < tr.n; i++) {
        const double *q = tr.q + (size_t)i * MSYN_SKEL_DOF, *qd = tr.qd + (size_t)i * MSYN_SKEL_DOF;
        msyn_skeleton_set_targets(sk, q, qd);
        msyn_skeleton_drive(sk, tr.dt);
        double *row = t.data + (size_t)i * (1 + MSYN_SKEL_DOF);
        row[0] = tr.t0 + i * tr.dt;
        for (int d = 0; d < MSYN_SKEL_DOF; d++) {
            double v = msyn_skeleton_dof(sk, d);
            double e = d < 3 ? 0 : remainder(v - q[d], 2 * M_PI);
            se += e * e;
            row[1 + d] = d < 3 ? v : (q[d] + e) * 180.0 / M_PI;
        }
        const dReal *R = dBodyGetRotation(sk->body[0]);
        fwd[0] += R[0], fwd[1] += R[4]; // pelvis x axis, world x and y
        while (key < n_key && i == keyi[key]) {
            key_segments(sk, seg[key], &frames[key].n_seg);
            frames[key].seg = seg[key];
            frames[key].time = row[0];
            key++;
        }
        if (msyn_skeleton_step(sk, tr.dt, err, sizeof err)) {
            fprintf(stderr, "msyn replay: t = %.3f s: %s\n", row[0], err);
            goto done;
        }
    }
    double rms = sqrt(se / ((double)tr.n * (MSYN_SKEL_DOF - 3))) * 180.0 / M_PI;
    char path[4200], png[4200], title[256];
    // View along the root's travel if it travels (a pitch: toward the target),
    // else along the mean pelvis heading.
    {
        const double *q0 = tr.q, *q1 = tr.q + (size_t)(tr.n - 1) * MSYN_SKEL_DOF;
        double dx = q1[0] - q0[0], dy = q1[1] - q0[1];
        if (hypot(dx, dy) > 0.3)
            fwd[0] = dx, fwd[1] = dy;
    }
    double nf = hypot(fwd[0], fwd[1]);
    double axis[3] = {nf > 0 ? fwd[0] / nf : 1, nf > 0 ? fwd[1] / nf : 0, 0};
    snprintf(title, sizeof title, "msyn replay %s: %.2f-%.2f s, %d key frames (red right, blue left)",
             in, tr.t0, tr.t0 + (tr.n - 1) * tr.dt, key);
    if (msyn_table_write(msyn_cli_path(path, sizeof path, out, "joints.csv"), &t, 9, err,
                         sizeof err) ||
        msyn_contact_sheet(msyn_cli_path(png, sizeof png, out, "contact_sheet.png"), title, frames,
                           key, axis, err, sizeof err)) {
        fprintf(stderr, "msyn replay: %s\n", err);
        goto done;
    }
    printf("%s: subject %.3f m, %.1f kg; %d samples at %.0f Hz, all 32 DOF kinematic\n", in,
           msyn_skeleton_dims_stature(&m.dims), mass, tr.n, rate);
    printf("kinematic tracking RMS over 26 angular DOF: %.3g deg\n", rms);
    printf("wrote %s and %s\n", path, png);
    status = MSYN_EXIT_OK;
done:
    msyn_table_free(&t);
    msyn_skeleton_destroy(sk);
    msyn_trajectory_free(&tr);
    msyn_bvh_free(&bvh);
    return status;
}
