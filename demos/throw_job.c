#include "throw_job.h"
#include "bench_arm.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

msyn_arm_throw_def msyn_default_arm_throw_def(void)
{
    msyn_arm_throw_def d = {.dt = 1e-3, .q0 = {-40 * M_PI / 180, 30 * M_PI / 180, 0},
                            .activation = {0.9, 0, 0, 0.3, 0, 0}, .push_time = 0.35,
                            .settle = 1.0, .max_time = 6.0};
    d.ball = msyn_default_ball_def();
    return d;
}

void msyn_arm_throw_free(msyn_arm_throw_result *res)
{
    free(res->path);
    memset(res, 0, sizeof *res);
}

static int add_path(msyn_arm_throw_result *res, double t, const double *p)
{
    if (res->n_path == res->cap_path) {
        int cap = res->cap_path ? 2 * res->cap_path : 256;
        double *np = realloc(res->path, (size_t)cap * 4 * sizeof *np);
        if (!np)
            return MSYN_ENOMEM;
        res->path = np;
        res->cap_path = cap;
    }
    double *r = res->path + 4 * (size_t)res->n_path++;
    r[0] = t;
    r[1] = p[0];
    r[2] = p[1];
    r[3] = p[2];
    return 0;
}

int msyn_arm_throw_run(const msyn_arm_throw_def *def, msyn_arm_throw_result *res, char *err,
                       size_t n)
{
    memset(res, 0, sizeof *res);
    res->path_dt = 0.01;
    if (!(def->dt > 0 && def->dt <= 0.01) || !(def->push_time >= 0) || !(def->settle >= 0) ||
        !(def->max_time > 0) || !isfinite(def->max_time))
        return msyn_fail(err, n, MSYN_EINVAL, "throw: dt %g s must be in (0, 0.01], times >= 0",
                         def->dt);
    for (int i = 0; i < MSYN_ARM_MUSCLES; i++)
        if (!(def->activation[i] >= 0 && def->activation[i] <= 1))
            return msyn_fail(err, n, MSYN_EINVAL, "throw: activation of m%d %g is outside [0, 1]",
                             i + 1, def->activation[i]);
    msyn_bench_arm arm;
    if (msyn_bench_arm_create(&arm))
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    msyn_model *model = msyn_arm_model_create(arm.joint, err, n);
    msyn_state *st = model ? msyn_state_create(model) : NULL;
    int rc = model ? 0 : MSYN_EINVAL;
    msyn_ball ball;
    memset(&ball, 0, sizeof ball);
    if (!rc && !st)
        rc = msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    if (!rc) {
        msyn_bench_arm_set_pose(&arm, def->q0, NULL);
        rc = msyn_ball_create(&ball, arm.world, arm.body[2], &def->ball, err, n);
    }
    const double zero[MSYN_ARM_MUSCLES] = {0};
    double t = 0, next_path = 0, landed_at = INFINITY;
    res->min_centre_z = INFINITY;
    while (!rc && t < def->max_time && t < landed_at + def->settle) {
        const dReal *p = dBodyGetPosition(ball.body);
        if (t >= next_path - 1e-9) {
            rc = add_path(res, t, p);
            next_path += res->path_dt;
        }
        res->min_centre_z = fmin(res->min_centre_z, p[2]);
        msyn_set_activations(st, t < def->push_time ? def->activation : zero);
        if (msyn_apply(model, st, def->dt)) {
            rc = msyn_fail(err, n, MSYN_EDIVERGED, "throw: t = %.3f s: the muscle state diverged", t);
            break;
        }
        msyn_ball_step(&ball, t, def->dt);
        t += def->dt;
        res->steps++;
        if (ball.report.landed && !isfinite(landed_at))
            landed_at = ball.report.landing_time_s;
        const dReal *q = dBodyGetPosition(ball.body);
        if (!isfinite(q[0]) || !isfinite(q[1]) || !isfinite(q[2]))
            rc = msyn_fail(err, n, MSYN_EDIVERGED, "throw: t = %.3f s: the ball diverged", t);
    }
    if (!rc) {
        res->min_centre_z = fmin(res->min_centre_z, dBodyGetPosition(ball.body)[2]);
        res->report = ball.report;
    }
    if (ball.body)
        msyn_ball_destroy(&ball);
    msyn_state_destroy(st);
    msyn_model_destroy(model);
    msyn_bench_arm_destroy(&arm);
    return rc;
}
