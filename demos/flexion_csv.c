#include "flexion_csv.h"
#include "csv_table.h"
#include "errors.h"
#include "throw_sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void msyn_flexion_free(msyn_flexion *f)
{
    free(f->t), free(f->q);
    memset(f, 0, sizeof *f);
}

int msyn_flexion_read(const char *path, double from, double to, double dt_sim, msyn_flexion *f,
                      char *err, size_t n)
{
    static const char *const dofs[3] = {"shoulder_flexion", "elbow_flexion", "wrist_flexion"};
    return msyn_flexion_read_dofs(path, dofs, 3, 3, from, to, dt_sim, f, NULL, err, n);
}

int msyn_flexion_read_dofs(const char *path, const char *const *dofs, int n_dofs, int n_required,
                           double from, double to, double dt_sim, msyn_flexion *f, int *present,
                           char *err, size_t n)
{
    memset(f, 0, sizeof *f);
    msyn_table t;
    int rc = msyn_table_read(path, 0, &t, err, n);
    if (!rc)
        rc = msyn_table_check_time(&t, path, 2, err, n);
    int c[MSYN_FLEXION_MAX_DOFS];
    if (n_dofs < 1 || n_dofs > MSYN_FLEXION_MAX_DOFS || n_required > n_dofs)
        rc = rc ? rc : msyn_fail(err, n, MSYN_EINVAL, "%s: %d DOF asked (1..%d)", path, n_dofs,
                                 MSYN_FLEXION_MAX_DOFS);
    for (int j = 0; !rc && j < n_dofs; j++) {
        char col[96];
        snprintf(col, sizeof col, "%s_deg", dofs[j]);
        c[j] = msyn_table_column(&t, col);
        if (present)
            present[j] = c[j] >= 0;
        if (c[j] < 0 && j < n_required)
            rc = msyn_fail(err, n, MSYN_EPARSE, "%s:1: no column '%s' (the driven DOF %s)", path,
                           col, dofs[j]);
    }
    size_t w = rc ? 0 : (size_t)t.n_cols;
    double dt = rc ? 0.0 : t.data[w] - t.data[0];
    for (int r = 1; !rc && r < t.n_rows; r++) {
        double step = t.data[(size_t)r * w] - t.data[(size_t)(r - 1) * w];
        if (fabs(step - dt) > 1e-6 * dt + 1e-9)
            rc = msyn_fail(err, n, MSYN_EPARSE,
                           "%s:%d:1 (time_s): sampling is not uniform (step %g s, the first is %g s)",
                           path, msyn_table_line(&t, r), step, dt);
    }
    double step = 0.0;
    int steps = 0;
    char why[256];
    if (!rc && dt_sim > 0 && msyn_control_step(dt, dt_sim, &step, &steps, why, sizeof why))
        rc = msyn_fail(err, n, MSYN_EINVAL, "%s: %s", path, why);
    int r0 = 0, r1 = rc ? 0 : t.n_rows;
    while (r0 < r1 && t.data[(size_t)r0 * w] < from - 1e-9)
        r0++;
    if (to >= 0)
        while (r1 > r0 && t.data[(size_t)(r1 - 1) * w] > to + 1e-9)
            r1--;
    if (!rc && r1 - r0 < 3)
        rc = msyn_fail(err, n, MSYN_EINVAL,
                       "%s: %d samples in the window, shorter than two control intervals (3 samples)",
                       path, r1 - r0);
    if (!rc) {
        f->n = r1 - r0;
        f->period = dt;
        f->dt = step;
        f->steps = steps;
        f->t_offset = t.data[(size_t)r0 * w];
        f->t = malloc(sizeof(double) * (size_t)f->n);
        f->n_dofs = n_dofs;
        f->q = malloc(sizeof(double) * (size_t)n_dofs * (size_t)f->n);
        if (!f->t || !f->q)
            rc = msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    }
    for (int r = r0; !rc && r < r1; r++) {
        const double *row = t.data + (size_t)r * w;
        f->t[r - r0] = (r - r0) * dt;
        for (int j = 0; j < n_dofs; j++)
            f->q[(size_t)n_dofs * (size_t)(r - r0) + (size_t)j] =
                c[j] >= 0 ? row[c[j]] * M_PI / 180.0 : NAN;
    }
    msyn_table_free(&t);
    if (rc)
        msyn_flexion_free(f);
    return rc;
}
