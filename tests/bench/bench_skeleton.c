// Skeleton figures: a full-body step at 1 kHz with the right arm's three
// flexion DOF muscle-driven and the other 29 DOF kinematic, driven by the CMU
// pitch (124_01, 2.0-4.0 s resampled to 1 kHz): drive + muscle layer +
// dWorldStep, and the same frame under dWorldQuickStep (20 iterations). Also the
// all-kinematic replay step and the bench arm alone; and QuickStep's accuracy
// on the twin's whole muscle-driven throw against dWorldStep (worst excursion
// past any joint's stops, RMS of the flexion angles' difference).
#include "arm_muscles.h"
#include "bench.h"
#include "bench_arm.h"
#include "cmu_mapping.h"
#include "kinematic_drive.h"
#include "muscle_layer.h"
#include "twin_throw.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct rig {
    msyn_skeleton *sk;
    msyn_model *model;
    msyn_state *state;
    msyn_trajectory tr;
    msyn_bench_arm arm;
    msyn_model *arm_model;
    msyn_state *arm_state;
} rig;

static void excitation(int s, double u[MSYN_ARM_MUSCLES])
{
    for (int m = 0; m < MSYN_ARM_MUSCLES; m++)
        u[m] = 0.1 + 0.1 * sin(0.004 * s + m);
}

static double run(rig *r, int with_muscles)
{
    msyn_state_reset(r->state);
    msyn_skeleton_set_targets(r->sk, r->tr.q, r->tr.qd);
    msyn_skeleton_set_pose(r->sk, r->tr.q, r->tr.qd);
    double t0 = bench_now();
    for (int s = 0; s < r->tr.n; s++) {
        msyn_skeleton_set_targets(r->sk, r->tr.q + (size_t)s * 32, r->tr.qd + (size_t)s * 32);
        msyn_skeleton_drive(r->sk, 0.001);
        if (with_muscles) {
            double u[MSYN_ARM_MUSCLES];
            excitation(s, u);
            msyn_set_excitations(r->state, u);
            msyn_apply(r->model, r->state, 0.001);
        }
        msyn_skeleton_world_step(r->sk, 0.001);
    }
    return (bench_now() - t0) * 1e9 / r->tr.n;
}

static double full_body(void *arg)
{
    rig *r = arg;
    msyn_skeleton_set_all_kinematic_except(r->sk, msyn_skeleton_flexion_dofs);
    return run(r, 1);
}

static double full_body_lazy(void *arg)
{
    rig *r = arg;
    r->sk->lazy_kinematic = 1;
    double ns = full_body(arg);
    r->sk->lazy_kinematic = 0;
    return ns;
}

static double full_body_quickstep(void *arg)
{
    rig *r = arg;
    msyn_skeleton_set_stepper(r->sk, MSYN_STEPPER_QUICKSTEP, 20);
    double ns = full_body(arg);
    msyn_skeleton_set_stepper(r->sk, MSYN_STEPPER_STEP, 20);
    return ns;
}

// Worst excursion past the stops (deg) of the enabled hinges after each step
// (a servoed DOF's range widened to its recorded target), as tests/test_quickstep.c.
typedef struct stop_probe {
    msyn_skeleton *sk;
    double worst_deg;
} stop_probe;

static void probe_stops(void *ctx)
{
    stop_probe *p = ctx;
    msyn_skeleton *sk = p->sk;
    p->worst_deg = fmax(p->worst_deg, msyn_skeleton_stop_violation(sk) * 180.0 / M_PI);
}

static void quickstep_accuracy(void)
{
    static msyn_skel_throw s;
    char err[256];
    if (msyn_skel_throw_init_twin(&s, err, sizeof err)) {
        fprintf(stderr, "bench_skeleton: %s\n", err);
        return;
    }
    double *q[2] = {malloc(sizeof(double) * 3 * (size_t)s.n_target),
                    malloc(sizeof(double) * 3 * (size_t)s.n_target)};
    stop_probe p = {.sk = s.sk};
    s.sim.before_step = NULL, s.sim.after_step = probe_stops, s.sim.step_ctx = &p;
    int rc = !q[0] || !q[1];
    for (int k = 0; k < 2 && !rc; k++) {
        msyn_skeleton_set_stepper(s.sk, k ? MSYN_STEPPER_QUICKSTEP : MSYN_STEPPER_STEP, 20);
        p.worst_deg = 0; // per run: the last, QuickStep's, is reported
        rc = msyn_throw_sim_run(&s.sim, s.model, s.st, s.C0, MSYN_INPUT_EXCITATION, q[k]);
    }
    double ss = 0;
    for (int i = 0; !rc && i < 3 * s.n_target; i++)
        ss += pow((q[1][i] - q[0][i]) * 180.0 / M_PI, 2);
    if (rc) {
        fprintf(stderr, "bench_skeleton: the twin's throw diverged\n");
    } else {
        bench_report("quickstep_stop_violation_deg", p.worst_deg, "deg",
                     "twin's muscle-driven throw, 20 iterations: <= 1");
        bench_report("quickstep_vs_step_rms_deg", sqrt(ss / (3.0 * s.n_target)), "deg",
                     "flexion angles vs dWorldStep, <= 2");
    }
    free(q[0]), free(q[1]);
    msyn_skel_throw_free(&s);
}

static double all_kinematic(void *arg)
{
    rig *r = arg;
    msyn_skeleton_set_all_kinematic_except(r->sk, NULL);
    return run(r, 0);
}

static double arm_alone(void *arg)
{
    rig *r = arg;
    const double q[3] = {0.3, 0.6, 0.1};
    msyn_bench_arm_set_pose(&r->arm, q, NULL);
    msyn_state_reset(r->arm_state);
    double t0 = bench_now();
    for (int s = 0; s < r->tr.n; s++) {
        double u[MSYN_ARM_MUSCLES];
        excitation(s, u);
        msyn_set_excitations(r->arm_state, u);
        msyn_apply(r->arm_model, r->arm_state, 0.001);
        dWorldStep(r->arm.world, 0.001);
    }
    return (bench_now() - t0) * 1e9 / r->tr.n;
}

static msyn_model *muscles(const dJointID j[3])
{
    msyn_muscle_def defs[MSYN_ARM_MUSCLES];
    msyn_arm_muscle_defaults(defs, j);
    msyn_model_def md = msyn_default_model_def();
    md.muscles = defs, md.n_muscles = MSYN_ARM_MUSCLES;
    char err[256];
    msyn_model *m = msyn_model_create(&md, err, sizeof err);
    if (!m)
        fprintf(stderr, "bench_skeleton: %s\n", err);
    return m;
}

void bench_skeleton(void)
{
    static rig r;
    char err[256];
    msyn_bvh bvh;
    msyn_mocap m;
    if (msyn_bvh_read("models/data/cmu/124_01.bvh", &bvh, err, sizeof err) ||
        msyn_mocap_init(&m, &bvh, &msyn_cmu_map, err, sizeof err) ||
        msyn_mocap_trajectory(&m, 2.0, 4.0, 1000, &r.tr, err, sizeof err)) {
        fprintf(stderr, "bench_skeleton: %s\n", err);
        return;
    }
    msyn_body_spec specs[MSYN_SKEL_BODIES];
    msyn_skeleton_table(&m.dims, 72, specs, err, sizeof err);
    msyn_skeleton_def def = msyn_default_skeleton_def();
    def.bodies = specs, def.n_bodies = MSYN_SKEL_BODIES;
    r.sk = msyn_skeleton_create(&def, err, sizeof err);
    if (!r.sk || msyn_bench_arm_create(&r.arm)) {
        fprintf(stderr, "bench_skeleton: %s\n", err);
        return;
    }
    dJointID j[3];
    for (int k = 0; k < 3; k++)
        j[k] = msyn_skeleton_hinge(r.sk, msyn_skeleton_flexion_dofs[k]);
    r.model = muscles(j);
    r.arm_model = muscles(r.arm.joint);
    if (!r.model || !r.arm_model)
        return;
    r.state = msyn_state_create(r.model);
    r.arm_state = msyn_state_create(r.arm_model);
    double full = bench_median(full_body, &r, 7);
    double quick = bench_median(full_body_quickstep, &r, 7);
    double lazy = bench_median(full_body_lazy, &r, 7);
    double kin = bench_median(all_kinematic, &r, 7);
    double arm = bench_median(arm_alone, &r, 7);
    // Headline: every kinematic body posed every step (the default).
    bench_report("skeleton_step_ns", full, "ns", "right arm dynamic, 29 DOF kinematic");
    bench_report("skeleton_realtime_factor", 1e9 / (full * 1000), "x", ">= 100 at 1 kHz");
    bench_report("skeleton_quickstep_ns", quick, "ns", "the same frame, dWorldQuickStep 20 iterations");
    bench_report("skeleton_lazy_step_ns", lazy, "ns", "lazy_kinematic: only boundary bodies posed");
    bench_report("skeleton_lazy_realtime_factor", 1e9 / (lazy * 1000), "x", ">= 100 at 1 kHz");
    bench_report("skeleton_replay_step_ns", kin, "ns", "all 32 DOF kinematic");
    bench_report("skeleton_vs_arm_alone", full / arm, "ratio", "close to 1");
    msyn_state_destroy(r.state), msyn_state_destroy(r.arm_state);
    msyn_model_destroy(r.model), msyn_model_destroy(r.arm_model);
    msyn_skeleton_destroy(r.sk);
    msyn_bench_arm_destroy(&r.arm);
    msyn_trajectory_free(&r.tr);
    msyn_bvh_free(&bvh);
    quickstep_accuracy();
}
