// Muscle curves at hand-computed points (values from the closed forms,
// evaluated independently in Python at full precision).
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>

#include "curves.h"

#define NEAR(x, y, tol) assert_true(fabs((x) - (y)) <= (tol))

static void degroote_force_length(void **s)
{
    (void)s;
    // Normalised so f_l(1) = 1 exactly (raw published fit: 0.99933347...).
    assert_true(msyn_curve_fl(MSYN_CURVES_DEGROOTE2016, 1.0) == 1.0);
    NEAR(msyn_curve_fl(MSYN_CURVES_DEGROOTE2016, 0.5), 0.05369726212802794, 1e-14);
    NEAR(msyn_curve_fl(MSYN_CURVES_DEGROOTE2016, 0.8), 0.8353653165084016, 1e-14);
    NEAR(msyn_curve_fl(MSYN_CURVES_DEGROOTE2016, 1.2), 0.7930162144286342, 1e-14);
    NEAR(msyn_curve_fl(MSYN_CURVES_DEGROOTE2016, 1.5), 0.22435557857236088, 1e-14);
}

static void degroote_passive(void **s)
{
    (void)s;
    assert_true(msyn_curve_fp(MSYN_CURVES_DEGROOTE2016, 0.7) == 0.0);
    assert_true(msyn_curve_fp(MSYN_CURVES_DEGROOTE2016, 1.0) == 0.0);
    // (e^2 - 1)/(e^4 - 1) = 1/(1 + e^2)
    NEAR(msyn_curve_fp(MSYN_CURVES_DEGROOTE2016, 1.3), 1.0 / (1.0 + exp(2.0)), 1e-15);
    NEAR(msyn_curve_fp(MSYN_CURVES_DEGROOTE2016, 1.6), 1.0, 1e-14);
}

static void degroote_force_velocity(void **s)
{
    (void)s;
    assert_true(msyn_curve_fv(MSYN_CURVES_DEGROOTE2016, 0.0) == 1.0);
    NEAR(msyn_curve_fv(MSYN_CURVES_DEGROOTE2016, -1.0), 0.01205370601032187, 1e-14);
    NEAR(msyn_curve_fv(MSYN_CURVES_DEGROOTE2016, -0.5), 0.2432690936755725, 1e-14);
    NEAR(msyn_curve_fv(MSYN_CURVES_DEGROOTE2016, 0.5), 1.5813307185616317, 1e-14);
    NEAR(msyn_curve_fv(MSYN_CURVES_DEGROOTE2016, 1.0), 1.7847681870012584, 1e-14);
    // never negative, even far past v_max
    assert_true(msyn_curve_fv(MSYN_CURVES_DEGROOTE2016, -3.0) >= 0.0);
}

static void thelen_curves(void **s)
{
    (void)s;
    assert_true(msyn_curve_fl(MSYN_CURVES_THELEN2003, 1.0) == 1.0);
    NEAR(msyn_curve_fl(MSYN_CURVES_THELEN2003, 0.6), 0.7007840105925328, 1e-15);
    NEAR(msyn_curve_fl(MSYN_CURVES_THELEN2003, 1.5), 0.5737534207374327, 1e-15);
    assert_true(msyn_curve_fp(MSYN_CURVES_THELEN2003, 1.0) == 0.0);
    NEAR(msyn_curve_fp(MSYN_CURVES_THELEN2003, 1.3), 0.07585818002124355, 1e-15);
    NEAR(msyn_curve_fp(MSYN_CURVES_THELEN2003, 1.6), 1.0, 1e-14);
    // Hill hyperbola (1 + v)/(1 - v/0.25): 0 at -1, 1/6 at -0.5, 1 at 0
    NEAR(msyn_curve_fv(MSYN_CURVES_THELEN2003, -1.0), 0.0, 1e-15);
    NEAR(msyn_curve_fv(MSYN_CURVES_THELEN2003, -0.5), 1.0 / 6.0, 1e-15);
    assert_true(msyn_curve_fv(MSYN_CURVES_THELEN2003, 0.0) == 1.0);
    // eccentric: k = 10/0.8 = 12.5, (1 + 0.5 k 1.8)/(1 + 0.5 k) = 12.25/7.25
    NEAR(msyn_curve_fv(MSYN_CURVES_THELEN2003, 0.5), 12.25 / 7.25, 1e-14);
    // plateau tends to F_len = 1.8
    NEAR(msyn_curve_fv(MSYN_CURVES_THELEN2003, 1e9), 1.8, 1e-6);
}

static void curve_names(void **s)
{
    (void)s;
    assert_int_equal(msyn_curve_set_from_name("degroote2016"), MSYN_CURVES_DEGROOTE2016);
    assert_int_equal(msyn_curve_set_from_name("thelen2003"), MSYN_CURVES_THELEN2003);
    assert_int_equal(msyn_curve_set_from_name("rengifo2010"), -1);
    assert_string_equal(msyn_curve_set_name(MSYN_CURVES_THELEN2003), "thelen2003");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(degroote_force_length), cmocka_unit_test(degroote_passive),
        cmocka_unit_test(degroote_force_velocity), cmocka_unit_test(thelen_curves),
        cmocka_unit_test(curve_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
