// The muscle layer in ODE: torques felt by a held joint, a muscle-driven
// elbow settling where torques balance, synergy inputs, and refused definitions.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "arm_muscles.h"
#include "bench_arm.h"
#include "muscle_layer.h"

static msyn_model *make_model(const msyn_muscle_def *defs, int n, char *err, size_t len)
{
    msyn_model_def md = msyn_default_model_def();
    md.muscles = defs;
    md.n_muscles = n;
    return msyn_model_create(&md, err, len);
}

// One body on a hinge through its centre of mass, held at 0 by its stops, no
// gravity: the stop's reaction about the axis must equal -a F0 r.
static void isometric_torque_feedback(void **s)
{
    (void)s;
    dInitODE2(0);
    dWorldID w = dWorldCreate();
    dWorldSetCFM(w, 0.0);
    dBodyID b = dBodyCreate(w);
    dMass m;
    dMassSetCapsuleTotal(&m, 1.2, 3, 0.035, 0.27);
    dBodySetMass(b, &m);
    dJointID j = dJointCreateHinge(w, 0);
    dJointAttach(j, b, 0);
    dJointSetHingeAnchor(j, 0, 0, 0);
    dJointSetHingeAxis(j, 0, -1, 0);
    dJointSetHingeParam(j, dParamLoStop, 0.0);
    dJointSetHingeParam(j, dParamHiStop, 0.0);
    dJointSetHingeParam(j, dParamStopCFM, 0.0);
    dJointFeedback fb;
    dJointSetFeedback(j, &fb);

    msyn_muscle_def d = msyn_default_muscle_def();
    d.joint = j;
    d.l_rest = d.l_opt; // optimal length at q = q_rest = 0
    char err[200];
    msyn_model *model = make_model(&d, 1, err, sizeof err);
    assert_non_null(model);
    msyn_state *st = msyn_state_create(model);
    const double acts[] = {0.0, 0.25, 0.6, 1.0};
    for (int k = 0; k < 4; k++) {
        msyn_set_activations(st, &acts[k]);
        assert_int_equal(msyn_apply(model, st, 0.001), 0);
        dWorldStep(w, 0.001);
        double expect = acts[k] * d.f0 * d.moment_arm;
        double felt = -(fb.t1[0] * 0 + fb.t1[1] * -1 + fb.t1[2] * 0); // reaction about the axis
        assert_true(fabs(st->torque[0] - expect) <= 1e-12 * fmax(1.0, expect));
        if (expect == 0.0)
            assert_true(fabs(felt) < 1e-12);
        else
            assert_true(fabs(felt - expect) <= 1e-9 * expect);
    }
    msyn_state_destroy(st);
    msyn_model_destroy(model);
    dWorldDestroy(w);
    dCloseODE();
}

// Elbow torque balance: sum_j F_j(q, 0) r_j = g sin(q) (m_f L_f/2 + m_h (L_f + L_h/2)).
static double elbow_balance(const msyn_mt_params *p, const double *a, double q)
{
    double tau = 0;
    for (int j = 0; j < 2; j++)
        tau += msyn_mt_evaluate(&p[j], a[j], q, 0.0).torque;
    double lever = msyn_bench_mass[1] * 0.5 * msyn_bench_length[1] +
                   msyn_bench_mass[2] * (msyn_bench_length[1] + 0.5 * msyn_bench_length[2]);
    return tau - 9.81 * sin(q) * lever;
}

static void elbow_settles_at_balance(void **s)
{
    (void)s;
    msyn_bench_arm arm;
    assert_int_equal(msyn_bench_arm_create(&arm), 0);
    // hold shoulder and wrist at 0: forearm + hand swing on the elbow alone
    for (int k = 0; k < 3; k += 2) {
        dJointSetHingeParam(arm.joint[k], dParamLoStop, 0.0);
        dJointSetHingeParam(arm.joint[k], dParamHiStop, 0.0);
    }
    msyn_muscle_def defs[MSYN_ARM_MUSCLES];
    msyn_arm_muscle_defaults(defs, arm.joint);
    char err[200];
    msyn_model *model = make_model(defs + 2, 2, err, sizeof err); // biceps m3, triceps m4
    assert_non_null(model);
    msyn_state *st = msyn_state_create(model);
    const double a[2] = {0.3, 0.2};

    // independent answer: bisection on the torque balance over the elbow's range
    double lo = 0.01, hi = 2.5;
    assert_true(elbow_balance(model->params, a, lo) > 0 && elbow_balance(model->params, a, hi) < 0);
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if (elbow_balance(model->params, a, mid) > 0)
            lo = mid;
        else
            hi = mid;
    }
    double q_star = 0.5 * (lo + hi);

    msyn_set_activations(st, a);
    for (int i = 0; i < 15000; i++) { // 15 s: damping comes from f_v alone
        assert_int_equal(msyn_apply(model, st, 0.001), 0);
        dWorldStep(arm.world, 0.001);
    }
    double q = dJointGetHingeAngle(arm.joint[1]);
    print_message("elbow settles at %.4f deg, torque balance root %.4f deg\n", q * 180 / M_PI,
                  q_star * 180 / M_PI);
    assert_true(fabs(q - q_star) < 0.05 * M_PI / 180.0);
    assert_true(fabs(dJointGetHingeAngleRate(arm.joint[1])) < 1e-3);
    msyn_state_destroy(st);
    msyn_model_destroy(model);
    msyn_bench_arm_destroy(&arm);
}

static void synergy_inputs(void **s)
{
    (void)s;
    msyn_bench_arm arm;
    assert_int_equal(msyn_bench_arm_create(&arm), 0);
    msyn_muscle_def defs[MSYN_ARM_MUSCLES];
    msyn_arm_muscle_defaults(defs, arm.joint);
    // W: 6 muscles x 2 synergies (flexors, extensors)
    const double W[12] = {1, 0, 0, 1, 0.8, 0, 0, 0.9, 0.5, 0, 0, 0.6};
    msyn_model_def md = msyn_default_model_def();
    md.muscles = defs;
    md.n_muscles = 6;
    md.synergies = W;
    md.n_synergies = 2;
    char err[200];
    msyn_model *model = msyn_model_create(&md, err, sizeof err);
    assert_non_null(model);
    msyn_state *st = msyn_state_create(model);
    const double c[2] = {0.5, 2.0};
    assert_int_equal(msyn_set_synergy_coeffs(model, st, c, MSYN_INPUT_ACTIVATION), 0);
    const double expect[6] = {0.5, 1.0, 0.4, 1.0, 0.25, 1.0}; // W c clipped to [0, 1]
    for (int i = 0; i < 6; i++)
        assert_true(fabs(st->activation[i] - expect[i]) < 1e-15);
    // as excitations: activations rise through eq. 11, not at once
    msyn_state_reset(st);
    assert_int_equal(msyn_set_synergy_coeffs(model, st, c, MSYN_INPUT_EXCITATION), 0);
    assert_int_equal(msyn_apply(model, st, 0.01), 0);
    assert_true(st->activation[0] > 0.0 && st->activation[0] < 0.5 * 0.25);
    msyn_state_destroy(st);
    msyn_model_destroy(model);
    msyn_bench_arm_destroy(&arm);
}

static void refuses_bad_definitions(void **s)
{
    (void)s;
    dInitODE2(0);
    dWorldID w = dWorldCreate();
    dBodyID b = dBodyCreate(w);
    dJointID hinge = dJointCreateHinge(w, 0), slider = dJointCreateSlider(w, 0);
    dJointAttach(hinge, b, 0);
    dJointAttach(slider, b, 0);
    struct {
        const char *field, *message;
        msyn_muscle_def d;
    } cases[8];
    for (int i = 0; i < 8; i++) {
        cases[i].d = msyn_default_muscle_def();
        cases[i].d.joint = hinge;
    }
    cases[0].d.f0 = NAN, cases[0].message = "f0 = nan";
    cases[1].d.f0 = -10, cases[1].message = "f0 = -10";
    cases[2].d.l_rest = 0.79 * cases[2].d.l_opt, cases[2].message = "l_rest/l_opt = 0.79";
    cases[3].d.l_rest = 1.2 * cases[3].d.l_opt, cases[3].message = "outside (0.8, 1.2)";
    cases[4].d.joint = NULL, cases[4].message = "joint is null";
    cases[5].d.joint = slider, cases[5].message = "not a hinge";
    cases[6].d.moment_arm = 0, cases[6].message = "moment_arm = 0";
    cases[7].d.axis_sign = 0, cases[7].message = "axis_sign 0";
    for (int i = 0; i < 8; i++) {
        char err[200] = "";
        msyn_model *m = make_model(&cases[i].d, 1, err, sizeof err);
        assert_null(m);
        assert_non_null(strstr(err, cases[i].message));
        assert_non_null(strstr(err, "muscle muscle:"));
    }
    // duplicate names, bad time constants, negative synergy weights
    msyn_muscle_def two[2] = {msyn_default_muscle_def(), msyn_default_muscle_def()};
    two[0].joint = two[1].joint = hinge;
    char err[200];
    assert_null(make_model(two, 2, err, sizeof err));
    assert_non_null(strstr(err, "name used twice"));
    msyn_model_def md = msyn_default_model_def();
    md.muscles = two;
    md.n_muscles = 1;
    md.activation.tau_act = 0;
    assert_null(msyn_model_create(&md, err, sizeof err));
    assert_non_null(strstr(err, "tau_act"));
    md.activation = msyn_default_activation_params();
    const double W[2] = {0.5, -0.1};
    md.synergies = W;
    md.n_synergies = 2;
    assert_null(msyn_model_create(&md, err, sizeof err));
    assert_non_null(strstr(err, "W[0][1]"));
    assert_null(make_model(NULL, 0, err, sizeof err));
    dWorldDestroy(w);
    dCloseODE();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(isometric_torque_feedback), cmocka_unit_test(elbow_settles_at_balance),
        cmocka_unit_test(synergy_inputs), cmocka_unit_test(refuses_bad_definitions)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
