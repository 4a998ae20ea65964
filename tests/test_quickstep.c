// The skeleton under dWorldQuickStep at ODE's default 20 iterations: the
// twin's whole muscle-driven throw (its hidden truth: muscles, W, C(t), every
// other DOF from the recorded kinematics) stays with the same throw under
// dWorldStep (flexion angles within 2 deg RMS over the throw) and no joint goes
// more than 1 deg past its stops.
// Before the link bodies carried a share of their segment's inertia under
// QuickStep, it diverged within 0.4 s of this throw. Also: the stepper choice,
// its validation, and the link masses it sets.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kinematic_drive.h"
#include "twin_throw.h"
#include "skeleton_table.h"

// Worst excursion beyond the stops (deg) over every enabled hinge, after every step.
// A servoed DOF follows recorded data, which may itself leave the table's range:
// its range is widened to include its target.
typedef struct probe {
    msyn_skeleton *sk;
    double worst_deg;
    int steps;
} probe;

static void after_step(void *ctx)
{
    probe *p = ctx;
    msyn_skeleton *sk = p->sk;
    p->steps++;
    p->worst_deg = fmax(p->worst_deg, msyn_skeleton_stop_violation(sk) * 180.0 / M_PI);
}

static int run(msyn_skel_throw *s, msyn_stepper stepper, double *q, probe *p)
{
    assert_int_equal(msyn_skeleton_set_stepper(s->sk, stepper, 20), 0);
    p->sk = s->sk, p->worst_deg = 0, p->steps = 0;
    s->sim.before_step = NULL;
    s->sim.after_step = after_step;
    s->sim.step_ctx = p;
    int rc = msyn_throw_sim_run(&s->sim, s->model, s->st, s->C0, MSYN_INPUT_EXCITATION, q);
    s->sim.after_step = NULL;
    return rc;
}

static void twin_throw_under_quickstep(void **unused)
{
    (void)unused;
    static msyn_skel_throw s;
    char err[256];
    assert_int_equal(msyn_skel_throw_init_twin(&s, err, sizeof err), 0);
    assert_int_equal(s.sk->stepper, MSYN_STEPPER_STEP); // the default
    int nt = s.n_target;
    double *q_step = malloc(sizeof(double) * 3 * (size_t)nt);
    double *q_quick = malloc(sizeof(double) * 3 * (size_t)nt);
    assert_non_null(q_step);
    assert_non_null(q_quick);
    probe ps, pq;
    assert_int_equal(run(&s, MSYN_STEPPER_STEP, q_step, &ps), 0);
    assert_int_equal(run(&s, MSYN_STEPPER_QUICKSTEP, q_quick, &pq), 0);
    assert_int_equal(dWorldGetQuickStepNumIterations(s.sk->world), 20);
    assert_int_equal(pq.steps, ps.steps);
    assert_int_equal(ps.steps, (nt - 1) * s.sim.steps_per_sample);
    double ss = 0, ss_j[3] = {0, 0, 0};
    for (int k = 0; k < nt; k++)
        for (int j = 0; j < 3; j++) {
            double e = (q_quick[3 * k + j] - q_step[3 * k + j]) * 180.0 / M_PI;
            ss += e * e, ss_j[j] += e * e;
        }
    double rms = sqrt(ss / (3.0 * nt));
    print_message("stop violation: dWorldStep %.3f deg, QuickStep(20) %.3f deg; flexion RMS "
                  "QuickStep vs dWorldStep %.3f deg (shoulder %.3f, elbow %.3f, wrist %.3f)\n",
                  ps.worst_deg, pq.worst_deg, rms, sqrt(ss_j[0] / nt), sqrt(ss_j[1] / nt),
                  sqrt(ss_j[2] / nt));
    assert_true(rms <= 2.0);
    // ODE engages a stop only once a step has crossed it, so either stepper may
    // overshoot by up to one step's travel (the elbow meets its stop at 25 rad/s,
    // 2.9 deg per 2 ms step); on this throw both stay within 1 deg.
    assert_true(ps.worst_deg <= 1.0);
    assert_true(pq.worst_deg <= 1.0);
    free(q_step);
    free(q_quick);
    msyn_skel_throw_free(&s);
}

static void stepper_choice(void **unused)
{
    (void)unused;
    msyn_body_spec specs[MSYN_SKEL_BODIES];
    msyn_skeleton_dims dims = msyn_skeleton_dims_dumas(1.86);
    char err[256];
    assert_int_equal(msyn_skeleton_table(&dims, 72, specs, err, sizeof err), 0);
    msyn_skeleton_def def = msyn_default_skeleton_def();
    assert_int_equal(def.stepper, MSYN_STEPPER_STEP);
    assert_int_equal(def.quickstep_iterations, 20);
    def.bodies = specs, def.n_bodies = MSYN_SKEL_BODIES;
    def.stepper = MSYN_STEPPER_QUICKSTEP, def.quickstep_iterations = 0;
    assert_null(msyn_skeleton_create(&def, err, sizeof err));
    assert_non_null(strstr(err, "quickstep_iterations"));
    def.quickstep_iterations = 7, def.quickstep_link_inertia_fraction = 0.5;
    assert_null(msyn_skeleton_create(&def, err, sizeof err));
    assert_non_null(strstr(err, "quickstep_link_inertia_fraction"));
    def.quickstep_link_inertia_fraction = 0.25, def.quickstep_link_fraction = 0;
    assert_null(msyn_skeleton_create(&def, err, sizeof err));
    assert_non_null(strstr(err, "quickstep_link_fraction"));
    def.quickstep_link_fraction = 0.03;
    msyn_skeleton *sk = msyn_skeleton_create(&def, err, sizeof err);
    assert_non_null(sk);
    assert_int_equal(sk->stepper, MSYN_STEPPER_QUICKSTEP);
    msyn_skeleton_world_step(sk, 0.001);
    assert_int_equal(dWorldGetQuickStepNumIterations(sk->world), 7);
    assert_int_equal(msyn_skeleton_set_stepper(sk, MSYN_STEPPER_QUICKSTEP, 0), MSYN_EINVAL);
    assert_int_equal(msyn_skeleton_set_stepper(sk, (msyn_stepper)2, 20), MSYN_EINVAL);
    // Under QuickStep the shoulder's two links take 3% of the upper arm's mass
    // and 25% of its inertia each; the total mass stays the table's.
    int ua = msyn_skeleton_find_body(sk, "r_upper_arm");
    dMass seg, link;
    dBodyGetMass(sk->body[ua], &seg);
    int ln = -1;
    for (int i = sk->n_bodies; i < sk->n_nodes && ln < 0; i++)
        if (sk->node_segment[i] == ua)
            ln = i;
    assert_true(ln >= 0);
    dBodyGetMass(sk->node_body[ln], &link);
    assert_true(fabs(seg.mass - 0.94 * specs[ua].mass) < 1e-12);
    assert_true(fabs(seg.I[0] - 0.5 * specs[ua].inertia[0]) < 1e-15);
    assert_true(fabs(link.mass - 0.03 * specs[ua].mass) < 1e-12);
    assert_true(fabs(link.I[5] - 0.25 * specs[ua].inertia[1]) < 1e-15);
    assert_true(fabs(msyn_skeleton_total_mass(sk) - 72.0) < 1e-9);
    // Back to dWorldStep: 1% links of a 2 cm sphere's inertia, 0.4 m (0.02 m)^2.
    assert_int_equal(msyn_skeleton_set_stepper(sk, MSYN_STEPPER_STEP, 0), 0);
    assert_int_equal(sk->stepper, MSYN_STEPPER_STEP);
    assert_int_equal(sk->quickstep_iterations, 7);
    dBodyGetMass(sk->body[ua], &seg);
    dBodyGetMass(sk->node_body[ln], &link);
    assert_true(fabs(seg.mass - 0.98 * specs[ua].mass) < 1e-12);
    assert_true(fabs(seg.I[0] - 0.98 * specs[ua].inertia[0]) < 1e-15);
    assert_true(fabs(link.I[0] - 0.4 * link.mass * 0.02 * 0.02) < 1e-18);
    assert_true(fabs(msyn_skeleton_total_mass(sk) - 72.0) < 1e-9);
    msyn_skeleton_destroy(sk);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(twin_throw_under_quickstep),
        cmocka_unit_test(stepper_choice),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
