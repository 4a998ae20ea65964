// Activation dynamics (eq. 11) against the analytic step response, for steps
// from 0.1 ms to 10 ms, and with unequal activation/deactivation constants.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>

#include "activation.h"

// Step u: 0 -> 1 at t = 0 from rest, tau_ne != tau: the two-pole response
//   a(t) = 1 - (tn e^{-t/tn} - ta e^{-t/ta}) / (tn - ta)
static double step_response(double t, double tn, double ta)
{
    return 1.0 - (tn * exp(-t / tn) - ta * exp(-t / ta)) / (tn - ta);
}

static void step_all_dt(void **s)
{
    (void)s;
    msyn_activation_params p = msyn_default_activation_params();
    const double dts[] = {1e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2};
    for (int k = 0; k < 6; k++) {
        double e = 0, a = 0, dt = dts[k], worst = 0;
        int n = (int)lround(0.3 / dt);
        for (int i = 1; i <= n; i++) {
            msyn_activation_step(&p, 1.0, dt, &e, &a);
            worst = fmax(worst, fabs(a - step_response(i * dt, p.tau_ne, p.tau_act)));
            assert_true(a >= 0.0 && a <= 1.0);
        }
        assert_true(worst < 1e-12);
    }
}

static void equal_time_constants(void **s)
{
    (void)s;
    // tau_ne == tau_act: a(t) = 1 - (1 + t/tau) e^{-t/tau}
    msyn_activation_params p = {0.02, 0.02, 0.02};
    double e = 0, a = 0;
    for (int i = 1; i <= 100; i++) {
        msyn_activation_step(&p, 1.0, 0.002, &e, &a);
        double t = i * 0.002;
        assert_true(fabs(a - (1.0 - (1.0 + t / 0.02) * exp(-t / 0.02))) < 1e-12);
    }
}

static void slower_deactivation(void **s)
{
    (void)s;
    // After a long activation, u -> 0: e falls fast (1 ms), a follows with tau_deact.
    msyn_activation_params p = {0.001, 0.01, 0.05};
    double e = 1, a = 1;
    for (int i = 0; i < 100; i++)
        msyn_activation_step(&p, 0.0, 0.001, &e, &a);
    // exact for the deactivation branch: e - a < 0 throughout
    double t = 0.1, expect = (0.05 * exp(-t / 0.05) - 0.001 * exp(-t / 0.001)) / (0.05 - 0.001);
    assert_true(fabs(a - expect) < 1e-12);
    // a faster activation constant would have decayed much further
    assert_true(a > exp(-t / 0.01) * 10);
    // 10 ms steps through a switch of branch stay in [0, 1] and converge
    e = a = 0;
    for (int i = 0; i < 200; i++) {
        msyn_activation_step(&p, i < 50 ? 1.0 : 0.0, 0.01, &e, &a);
        assert_true(a >= 0.0 && a <= 1.0 + 1e-15);
    }
    assert_true(a < 1e-2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(step_all_dt),
                                       cmocka_unit_test(equal_time_constants),
                                       cmocka_unit_test(slower_deactivation)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
