// The discrete activation filter (eqs. 14-17): unit static gain and the step
// response equal to the continuous second-order one at the sample instants.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>

#include "activation_filter.h"
#include "errors.h"

static void unit_static_gain(void **s)
{
    (void)s;
    const double te[] = {0.001, 0.00833, 0.01, 0.02};
    for (int i = 0; i < 4; i++) {
        msyn_activation_filter f;
        assert_int_equal(msyn_activation_filter_design(te[i], 0.001, 0.05, &f), 0);
        assert_true(fabs(f.gain - 1.0) < 1e-12);
        assert_true(fabs(f.a0 - exp(-te[i] / 0.001) * exp(-te[i] / 0.05)) < 1e-15);
    }
}

static void step_matches_continuous(void **s)
{
    (void)s;
    const double te = 0.01, tn = 0.001, ta = 0.05;
    msyn_activation_filter f;
    assert_int_equal(msyn_activation_filter_design(te, tn, ta, &f), 0);
    enum { N = 60 };
    double x[N], y[N];
    for (int k = 0; k < N; k++)
        x[k] = 1.0; // step applied at k = 0, held (zero-order hold)
    msyn_activation_filter_apply(&f, x, y, N, 1);
    for (int k = 0; k < N; k++) {
        double t = k * te;
        double c = 1.0 - (tn * exp(-t / tn) - ta * exp(-t / ta)) / (tn - ta);
        assert_true(fabs(y[k] - c) < 1e-12);
    }
    // in place, and a constant signal in steady state stays constant
    for (int k = 0; k < N; k++)
        x[k] = 0.37;
    msyn_activation_filter_apply(&f, x, x, N, 0);
    for (int k = 0; k < N; k++)
        assert_true(fabs(x[k] - 0.37) < 1e-14);
}

static void bad_arguments(void **s)
{
    (void)s;
    msyn_activation_filter f;
    assert_int_equal(msyn_activation_filter_design(0.0, 0.001, 0.05, &f), MSYN_EINVAL);
    assert_int_equal(msyn_activation_filter_design(0.01, -1.0, 0.05, &f), MSYN_EINVAL);
    assert_int_equal(msyn_activation_filter_design(0.01, 0.05, 0.05, &f), MSYN_EINVAL);
    assert_int_equal(msyn_activation_filter_design(NAN, 0.001, 0.05, &f), MSYN_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(unit_static_gain),
                                       cmocka_unit_test(step_matches_continuous),
                                       cmocka_unit_test(bad_arguments)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
