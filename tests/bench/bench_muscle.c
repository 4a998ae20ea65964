// Muscle-layer figures: the layer's own work per step, and the bench arm's
// step with and without it (the foundation issue's targets).
#include "arm_muscles.h"
#include "bench.h"
#include "bench_arm.h"
#include "muscle_layer.h"

#include <math.h>
#include <stdio.h>

enum { STEPS = 20000 };

typedef struct rig {
    msyn_bench_arm arm;
    msyn_model *model;
    msyn_state *state;
    double u[STEPS][MSYN_ARM_MUSCLES]; // the host's excitations, made before timing
} rig;

static void excite(rig *r, int s) { msyn_set_excitations(r->state, r->u[s]); }

static void reset(rig *r)
{
    const double q[3] = {0.3, 0.6, 0.1};
    msyn_bench_arm_set_pose(&r->arm, q, NULL);
    msyn_state_reset(r->state);
}

static double muscle_apply(void *arg)
{
    rig *r = arg;
    reset(r);
    double t0 = bench_now();
    for (int s = 0; s < STEPS; s++) {
        excite(r, s);
        msyn_apply(r->model, r->state, 0.001);
    }
    double ns = (bench_now() - t0) * 1e9 / STEPS;
    for (int b = 0; b < MSYN_BENCH_LINKS; b++) // drop the accumulated torques
        dBodySetTorque(r->arm.body[b], 0, 0, 0);
    return ns;
}

static double arm_step(void *arg)
{
    rig *r = arg;
    reset(r);
    double t0 = bench_now();
    for (int s = 0; s < STEPS; s++) {
        excite(r, s);
        msyn_apply(r->model, r->state, 0.001);
        dWorldStep(r->arm.world, 0.001);
    }
    return (bench_now() - t0) * 1e9 / STEPS;
}

static double ode_arm_step(void *arg)
{
    rig *r = arg;
    reset(r);
    double t0 = bench_now();
    for (int s = 0; s < STEPS; s++)
        dWorldStep(r->arm.world, 0.001);
    return (bench_now() - t0) * 1e9 / STEPS;
}

void bench_muscle(void)
{
    static rig r;
    for (int s = 0; s < STEPS; s++)
        for (int i = 0; i < MSYN_ARM_MUSCLES; i++)
            r.u[s][i] = 0.5 + 0.5 * sin(0.01 * s + i);
    if (msyn_bench_arm_create(&r.arm))
        return;
    char err[200];
    r.model = msyn_arm_model_create(r.arm.joint, err, sizeof err);
    r.state = r.model ? msyn_state_create(r.model) : NULL;
    if (!r.state) {
        fprintf(stderr, "bench_muscle: %s\n", err);
        return;
    }
    double apply = bench_median(muscle_apply, &r, 7);
    double ode = bench_median(ode_arm_step, &r, 7);
    double arm = bench_median(arm_step, &r, 7);
    bench_report("muscle_apply_ns", apply, "ns", "<= 10% of ode_arm_step_ns");
    bench_report("ode_arm_step_ns", ode, "ns", "");
    bench_report("arm_step_ns", arm, "ns", "");
    bench_report("muscle_apply_fraction", apply / ode, "ratio", "<= 0.10");
    msyn_state_destroy(r.state);
    msyn_model_destroy(r.model);
    msyn_bench_arm_destroy(&r.arm);
}
