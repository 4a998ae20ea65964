#include "kinematics_input.h"
#include "cli.h"
#include "cmu_mapping.h"
#include "csv_table.h"
#include "resample.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

// The right arm's DOF other than the flexions (shoulder abduction and rotation,
// pronation, wrist deviation).
static const char *const arm_others[4] = {"r_shoulder_abduction", "r_shoulder_internal_rotation",
                                          "r_elbow_pronation", "r_wrist_radial_deviation"};

static int bad(const char *cmd, const char *msg)
{
    fprintf(stderr, "msyn %s: %s\n", cmd, msg);
    return MSYN_EXIT_BAD_INPUT;
}

// Samples (n x n_dof at times ts from the window's start) to the simulation rate.
static int spline(const msyn_skeleton *sk, const double *ts, double *vals, int n, double span,
                  double dt, int hold_arm, msyn_kinematics *k)
{
    int nd = sk->n_dof;
    for (int h = 0; hold_arm && h < 4; h++) { // held at their value at the window's start
        int d = msyn_skeleton_find_dof(sk, arm_others[h]), i0 = 0;
        while (i0 + 1 < n && ts[i0 + 1] <= 0.0)
            i0++;
        for (int i = 0; i < n; i++)
            vals[(size_t)i * (size_t)nd + (size_t)d] = vals[(size_t)i0 * (size_t)nd + (size_t)d];
    }
    k->n = (int)lround(span / dt) + 1;
    k->t = malloc(sizeof(double) * (size_t)k->n);
    k->vq = malloc(sizeof(double) * (size_t)k->n * (size_t)nd);
    k->vqd = malloc(sizeof(double) * (size_t)k->n * (size_t)nd);
    double *col = malloc(sizeof(double) * (size_t)n), *y = malloc(sizeof(double) * (size_t)k->n);
    double *dy = malloc(sizeof(double) * (size_t)k->n);
    int rc = !k->t || !k->vq || !k->vqd || !col || !y || !dy ? MSYN_ENOMEM : 0;
    for (int s = 0; !rc && s < k->n; s++)
        k->t[s] = s * dt;
    for (int d = 0; !rc && d < nd; d++) {
        for (int i = 0; i < n; i++)
            col[i] = vals[(size_t)i * (size_t)nd + (size_t)d];
        rc = msyn_resample_cubic(ts, col, n, k->t, k->n, y, dy);
        for (int s = 0; s < k->n; s++) {
            k->vq[(size_t)s * (size_t)nd + (size_t)d] = y[s];
            k->vqd[(size_t)s * (size_t)nd + (size_t)d] = dy[s];
        }
    }
    free(col), free(y), free(dy);
    k->q = (msyn_signal){.n_samples = k->n, .n_channels = nd, .time = k->t, .value = k->vq};
    k->qd = (msyn_signal){.n_samples = k->n, .n_channels = nd, .time = k->t, .value = k->vqd};
    return rc ? MSYN_EXIT_INTERNAL : 0;
}

static int from_csv(const char *cmd, const char *path, const msyn_skeleton *sk, double t0,
                    double span, double dt, int hold_arm, msyn_kinematics *k)
{
    char err[512];
    msyn_table t;
    if (msyn_table_read(path, 0, &t, err, sizeof err) ||
        msyn_table_check_time(&t, path, 2, err, sizeof err)) {
        msyn_table_free(&t);
        return bad(cmd, err);
    }
    int nd = sk->n_dof, *dof = malloc(sizeof(int) * (size_t)t.n_cols);
    double *scale = malloc(sizeof(double) * (size_t)t.n_cols);
    for (int c = 1; c < t.n_cols; c++) {
        char name[96];
        snprintf(name, sizeof name, "%s", t.names[c]);
        char *u = strrchr(name, '_');
        int is_m = u && !strcmp(u, "_m"), is_deg = u && !strcmp(u, "_deg");
        if (u && (is_m || is_deg))
            *u = '\0';
        dof[c] = is_m || is_deg ? msyn_skeleton_find_dof(sk, name) : -1;
        if (dof[c] < 0 || (is_m && dof[c] >= 3) || (is_deg && dof[c] < 3)) {
            snprintf(err, sizeof err,
                     "%s:1:%d: column '%s' names no DOF of the skeleton (<dof>_deg, root_t?_m)", path,
                     c + 1, t.names[c]);
            free(dof), free(scale), msyn_table_free(&t);
            return bad(cmd, err);
        }
        scale[c] = is_m ? 1.0 : M_PI / 180.0;
    }
    double first = t.data[0], last = t.data[(size_t)(t.n_rows - 1) * (size_t)t.n_cols];
    if (first > t0 + 1e-9 || last < t0 + span - 1e-9) {
        snprintf(err, sizeof err, "%s: its times %g..%g s do not cover %g..%g s", path, first, last,
                 t0, t0 + span);
        free(dof), free(scale), msyn_table_free(&t);
        return bad(cmd, err);
    }
    double *ts = malloc(sizeof(double) * (size_t)t.n_rows);
    double *vals = calloc((size_t)t.n_rows * (size_t)nd, sizeof(double));
    for (int r = 0; r < t.n_rows; r++) {
        ts[r] = t.data[(size_t)r * (size_t)t.n_cols] - t0;
        for (int c = 1; c < t.n_cols; c++)
            vals[(size_t)r * (size_t)nd + (size_t)dof[c]] =
                t.data[(size_t)r * (size_t)t.n_cols + (size_t)c] * scale[c];
    }
    int rc = spline(sk, ts, vals, t.n_rows, span, dt, hold_arm, k);
    free(ts), free(vals), free(dof), free(scale), msyn_table_free(&t);
    return rc;
}

static int from_bvh(const char *cmd, const char *path, const msyn_skeleton *sk, double t0,
                    double span, double dt, int hold_arm, msyn_kinematics *k)
{
    char err[512];
    msyn_bvh bvh;
    if (msyn_bvh_read(path, &bvh, err, sizeof err))
        return bad(cmd, err);
    msyn_mocap mc;
    if (msyn_mocap_init(&mc, &bvh, &msyn_cmu_map, err, sizeof err)) {
        msyn_bvh_free(&bvh);
        return bad(cmd, err);
    }
    // time 0 is BVH frame 1 (frame 0 is CMU's T-pose), as `msyn bvh` writes it
    double t1 = t0 + span, ft = bvh.frame_time;
    int f0 = 1 + (int)floor(t0 / ft) - 2, f1 = 1 + (int)ceil(t1 / ft) + 3;
    if (f0 < 1)
        f0 = 1;
    if (f1 > bvh.n_frames)
        f1 = bvh.n_frames;
    if ((f0 - 1) * ft > t0 + 1e-9 || (f1 - 2) * ft < t1 - 1e-9) {
        snprintf(err, sizeof err, "%s: %d frames (%g s) do not cover %g..%g s", path, bvh.n_frames,
                 (bvh.n_frames - 1) * ft, t0, t1);
        msyn_bvh_free(&bvh);
        return bad(cmd, err);
    }
    int nf = f1 - f0;
    double *q = malloc(sizeof(double) * (size_t)nf * MSYN_SKEL_DOF);
    double *ts = malloc(sizeof(double) * (size_t)nf);
    msyn_mocap_dofs(&mc, f0, f1, q);
    for (int f = 0; f < nf; f++)
        ts[f] = (f0 + f - 1) * ft - t0;
    int rc = spline(sk, ts, q, nf, span, dt, hold_arm, k);
    free(q), free(ts);
    msyn_bvh_free(&bvh);
    return rc;
}

int msyn_kinematics_load(const char *cmd, const char *csv, const char *bvh, const msyn_skeleton *sk,
                         double t0, double span, double dt, int hold_arm, msyn_kinematics *out)
{
    memset(out, 0, sizeof *out);
    return csv ? from_csv(cmd, csv, sk, t0, span, dt, hold_arm, out)
               : from_bvh(cmd, bvh, sk, t0, span, dt, hold_arm, out);
}

void msyn_kinematics_free(msyn_kinematics *k)
{
    free(k->t), free(k->vq), free(k->vqd);
    memset(k, 0, sizeof *k);
}
