// Tabulated De Groote curves against the exact forms, and the curve slopes
// against central differences.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>

#include "curve_table.h"
#include "curves.h"

static void table_matches_exact(void **s)
{
    (void)s;
    msyn_curve_tables t;
    assert_int_equal(msyn_curve_tables_build(&t), 0);
    double worst_l = 0, worst_v = 0, worst_p = 0;
    for (double l = 0.5; l <= 2.4; l += 1e-4 / 3) // relative: f_p grows to ~77
        worst_p = fmax(worst_p, fabs(msyn_lut_fp(&t, l) - msyn_curve_fp(MSYN_CURVES_DEGROOTE2016, l)) /
                                    fmax(1.0, msyn_curve_fp(MSYN_CURVES_DEGROOTE2016, l)));
    for (double l = 0.0; l <= 2.6; l += 1e-4 / 3)
        worst_l = fmax(worst_l, fabs(msyn_lut_fl(&t, l) - msyn_curve_fl(MSYN_CURVES_DEGROOTE2016, l)));
    for (double v = -1.3; v <= 1.8; v += 1e-4 / 3)
        worst_v = fmax(worst_v, fabs(msyn_lut_fv(&t, v) - msyn_curve_fv(MSYN_CURVES_DEGROOTE2016, v)));
    print_message("max |table - exact|: f_l %.3g, f_v %.3g, f_p (relative) %.3g\n", worst_l,
                  worst_v, worst_p);
    assert_true(worst_p < 2e-9);
    assert_true(worst_l < 2e-9);
    assert_true(worst_v < 2e-9);
    // exact at knots, in particular at the reference points
    assert_true(msyn_lut_fl(&t, 1.0) == 1.0);
    assert_true(msyn_lut_fv(&t, 0.0) == 1.0);
    // the last knot of each table (x = hi) is its exact value too
    assert_true(msyn_lut_fl(&t, t.fl.hi) == msyn_curve_fl(MSYN_CURVES_DEGROOTE2016, t.fl.hi));
    assert_true(msyn_lut_fp(&t, t.fp.hi) == msyn_curve_fp(MSYN_CURVES_DEGROOTE2016, t.fp.hi));
    assert_true(msyn_lut_fv(&t, t.fv.hi) == msyn_curve_fv(MSYN_CURVES_DEGROOTE2016, t.fv.hi));
    msyn_curve_tables_free(&t);
}

static void slopes_match_differences(void **s)
{
    (void)s;
    const msyn_curve_set sets[2] = {MSYN_CURVES_DEGROOTE2016, MSYN_CURVES_THELEN2003};
    const double h = 1e-6;
    for (int k = 0; k < 2; k++) {
        for (double l = 0.4; l < 1.9; l += 0.01) {
            double fd = (msyn_curve_fl(sets[k], l + h) - msyn_curve_fl(sets[k], l - h)) / (2 * h);
            assert_true(fabs(fd - msyn_curve_fl_slope(sets[k], l)) < 1e-6);
        }
        for (double l = 1.01; l < 1.9; l += 0.01) {
            double fd = (msyn_curve_fp(sets[k], l + h) - msyn_curve_fp(sets[k], l - h)) / (2 * h);
            assert_true(fabs(fd - msyn_curve_fp_slope(sets[k], l)) < 1e-5 * fmax(1.0, fd));
        }
        for (double v = -0.95; v < 1.4; v += 0.01) {
            if (fabs(v) < 2 * h)
                continue; // Thelen's kink at 0
            double fd = (msyn_curve_fv(sets[k], v + h) - msyn_curve_fv(sets[k], v - h)) / (2 * h);
            assert_true(fabs(fd - msyn_curve_fv_slope(sets[k], v)) < 1e-5);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(table_matches_exact),
                                       cmocka_unit_test(slopes_match_differences)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
