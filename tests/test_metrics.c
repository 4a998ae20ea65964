// r^2, RMSE and correlation at hand-computed points.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>

#include "metrics.h"

static void hand_computed(void **s)
{
    (void)s;
    const double ref[4] = {1, 2, 3, 4}, y[4] = {1, 2, 3, 5};
    // SS_tot = 5, SS_res = 1
    assert_true(fabs(msyn_r2(ref, 1, y, 1, 4) - 0.8) < 1e-15);
    assert_true(fabs(msyn_rmse(ref, 1, y, 1, 4) - 0.5) < 1e-15);
    // cov = (-1.5*-1.75 + -0.5*-0.75 + 0.5*0.25 + 1.5*2.25)/.. : r = 6.5/sqrt(5*8.75)
    assert_true(fabs(msyn_correlation(ref, 1, y, 1, 4) - 6.5 / sqrt(5 * 8.75)) < 1e-15);
    assert_true(msyn_r2(ref, 1, ref, 1, 4) == 1.0);
    assert_true(fabs(msyn_variance(ref, 1, 4) - 1.25) < 1e-15); // SS_tot / n = 5 / 4
    // strided: every other value of an interleaved array
    const double inter[8] = {1, 9, 2, 9, 3, 9, 4, 9};
    assert_true(msyn_r2(ref, 1, inter, 2, 4) == 1.0);
    assert_true(fabs(msyn_variance(inter, 2, 4) - 1.25) < 1e-15);
    const double flat[3] = {2, 2, 2};
    assert_true(isnan(msyn_r2(flat, 1, ref, 1, 3)));
    assert_true(isnan(msyn_correlation(flat, 1, ref, 1, 3)));
    // r^2 can be negative: worse than the mean
    const double bad[4] = {4, 3, 2, 1};
    assert_true(fabs(msyn_r2(ref, 1, bad, 1, 4) - (1 - 20.0 / 5)) < 1e-15);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(hand_computed)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
