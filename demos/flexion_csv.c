#include "flexion_csv.h"
#include "csv_table.h"
#include "errors.h"
#include "throw_sim.h"

#include <math.h>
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
    memset(f, 0, sizeof *f);
    msyn_table t;
    int rc = msyn_table_read(path, 0, &t, err, n);
    if (!rc)
        rc = msyn_table_check_time(&t, path, 2, err, n);
    static const char *const cols[3] = {"shoulder_flexion_deg", "elbow_flexion_deg",
                                        "wrist_flexion_deg"};
    int c[3];
    for (int j = 0; !rc && j < 3; j++)
        if ((c[j] = msyn_table_column(&t, cols[j])) < 0)
            rc = msyn_fail(err, n, MSYN_EPARSE, "%s:1: no column '%s'", path, cols[j]);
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
        f->q = malloc(sizeof(double) * 3 * (size_t)f->n);
        if (!f->t || !f->q)
            rc = msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    }
    for (int r = r0; !rc && r < r1; r++) {
        const double *row = t.data + (size_t)r * w;
        f->t[r - r0] = (r - r0) * dt;
        for (int j = 0; j < 3; j++)
            f->q[3 * (r - r0) + j] = row[c[j]] * M_PI / 180.0;
    }
    msyn_table_free(&t);
    if (rc)
        msyn_flexion_free(f);
    return rc;
}
