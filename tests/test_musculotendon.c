// Pulley geometry (eqs. 3-7), force (eq. 9) and torque (eq. 8) at hand-computed points.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>

#include "errors.h"
#include "musculotendon.h"

#define NEAR(x, y, tol) assert_true(fabs((x) - (y)) <= (tol))

static msyn_mt_params biceps(void)
{
    return (msyn_mt_params){.f0 = 525.1, .l_opt = 0.1157, .l_tendon = 0.2723, .l_rest = 0.11,
                            .moment_arm = 0.03, .q_rest = 0.5, .v_max = 10.0,
                            .curves = MSYN_CURVES_THELEN2003};
}

static void geometry(void **s)
{
    (void)s;
    msyn_mt_params p = biceps();
    // at q = q_r the unit has its rest length l_mr + l_t
    NEAR(msyn_mt_length(&p, 0.5), 0.11 + 0.2723, 1e-15);
    // flexing by 0.2 rad shortens a flexor by r * 0.2 = 0.006 m
    NEAR(msyn_mt_length(&p, 0.7), 0.3823 - 0.006, 1e-15);
    NEAR(msyn_fiber_length(&p, 0.7), 0.104, 1e-15);
    NEAR(msyn_fiber_velocity(&p, 0.7, 2.0), -0.06, 1e-15);
    p.moment_arm = -0.022; // an extensor lengthens when the joint flexes
    NEAR(msyn_fiber_length(&p, 0.7), 0.11 + 0.0044, 1e-15);
}

static void force_and_torque(void **s)
{
    (void)s;
    msyn_mt_params p = biceps();
    // isometric at optimal length: F = a F0, torque = a F0 r
    p.l_rest = p.l_opt;
    msyn_mt_output o = msyn_mt_evaluate(&p, 0.4, 0.5, 0.0);
    NEAR(o.force, 0.4 * 525.1, 1e-12);
    NEAR(o.torque, 0.4 * 525.1 * 0.03, 1e-12);
    // stretched to l = 1.3 l_o, at rest activation: passive only, f_p = 0.0758581800...
    double lm = 1.3 * p.l_opt;
    NEAR(msyn_muscle_force(&p, 0.0, lm, 0.0), 0.07585818002124355 * 525.1, 1e-10);
    // a = 1 at l = 1.5 l_o shortening at half v_max: fp(1.5) + fl(1.5) fv(-0.5)
    lm = 1.5 * p.l_opt;
    double v = -0.5 * p.v_max * p.l_opt;
    double fp = (exp(2.5 * 5.0 / 3.0) - 1.0) / (exp(5.0) - 1.0); // k (l-1)/eps0 = 5*0.5/0.6
    double expect = (fp + 0.5737534207374327 * (1.0 / 6.0)) * 525.1;
    NEAR(msyn_muscle_force(&p, 1.0, lm, v), expect, 1e-10);
}

static void varying_moment_arm(void **s)
{
    (void)s;
    msyn_mt_params p = biceps();
    p.moment_arm_slope = 0.2; // r grows 20% per radian of flexion past q_r
    NEAR(msyn_moment_arm(&p, 1.5), 0.03 * 1.2, 1e-15);
    // length: l_mtr - r (d + s d^2 / 2) at d = 1: 0.3823 - 0.03 * 1.1
    NEAR(msyn_mt_length(&p, 1.5), 0.3823 - 0.033, 1e-15);
    // the length's derivative is -r(q): virtual work, torque = F r(q)
    double h = 1e-6, dl = (msyn_mt_length(&p, 1.2 + h) - msyn_mt_length(&p, 1.2 - h)) / (2 * h);
    NEAR(dl, -msyn_moment_arm(&p, 1.2), 1e-9);
    msyn_mt_output o = msyn_mt_evaluate(&p, 0.5, 1.2, 1.0);
    NEAR(o.torque, o.force * msyn_moment_arm(&p, 1.2), 1e-12);
    NEAR(o.fiber_velocity, -msyn_moment_arm(&p, 1.2), 1e-15);
    char err[128];
    p.moment_arm_slope = 2.0;
    assert_int_equal(msyn_mt_params_check(&p, "b", err, sizeof err), MSYN_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(geometry), cmocka_unit_test(force_and_torque),
                                       cmocka_unit_test(varying_moment_arm)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
