// The bench arm: hinge sign convention, and a passive arm conserving energy.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>

#include "bench_arm.h"

static void positive_angle_is_flexion(void **s)
{
    (void)s;
    msyn_bench_arm arm;
    assert_int_equal(msyn_bench_arm_create(&arm), 0);
    const double q[3] = {0.3, 0.5, -0.2}, qd[3] = {1.0, -2.0, 0.5};
    msyn_bench_arm_set_pose(&arm, q, qd);
    for (int k = 0; k < 3; k++) {
        assert_true(fabs(dJointGetHingeAngle(arm.joint[k]) - q[k]) < 1e-12);
        assert_true(fabs(dJointGetHingeAngleRate(arm.joint[k]) - qd[k]) < 1e-12);
    }
    // the upper arm swung forward: its centre is in front of the shoulder (+x)
    assert_true(dBodyGetPosition(arm.body[0])[0] > 0.0);
    // the joint constraints are satisfied by the pose: one step barely moves anchors
    dVector3 a1, a2;
    dJointGetHingeAnchor(arm.joint[1], a1);
    dJointGetHingeAnchor2(arm.joint[1], a2);
    assert_true(fabs(a1[0] - a2[0]) + fabs(a1[2] - a2[2]) < 1e-12);
    msyn_bench_arm_destroy(&arm);
}

// Released from rest with no muscles, no damping and no stops, the mechanical
// energy above the hanging pose stays within 0.5% over 2 s.
static void passive_arm_conserves_energy(void **s)
{
    (void)s;
    msyn_bench_arm arm;
    assert_int_equal(msyn_bench_arm_create(&arm), 0);
    for (int k = 0; k < 3; k++) {
        dJointSetHingeParam(arm.joint[k], dParamLoStop, -dInfinity);
        dJointSetHingeParam(arm.joint[k], dParamHiStop, dInfinity);
    }
    const double rest[3] = {0, 0, 0}, q0[3] = {1.0, 0.6, 0.4};
    msyn_bench_arm_set_pose(&arm, rest, NULL);
    double e_rest = msyn_bench_arm_energy(&arm);
    msyn_bench_arm_set_pose(&arm, q0, NULL);
    double e0 = msyn_bench_arm_energy(&arm), worst = 0;
    const double dt = 0.001;
    for (int i = 0; i < 2000; i++) {
        dWorldStep(arm.world, dt);
        worst = fmax(worst, fabs(msyn_bench_arm_energy(&arm) - e0));
    }
    double rel = worst / (e0 - e_rest);
    print_message("energy above rest %.4f J, worst drift %.5f J (%.3f%%)\n", e0 - e_rest, worst,
                  100 * rel);
    assert_true(e0 - e_rest > 5.0);
    assert_true(rel < 0.005);
    msyn_bench_arm_destroy(&arm);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(positive_angle_is_flexion),
                                       cmocka_unit_test(passive_arm_conserves_energy)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
