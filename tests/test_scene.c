// The scene demo: the muscle-driven arm strikes a stack of boxes and a hanging
// pendulum for 6 s; the muscle layer stays finite and within bounds, and the
// bodies never hold more energy than they started with plus the muscles' work.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>

#include "scene_job.h"

static void strikes_without_blow_up(void **s)
{
    (void)s;
    msyn_scene_job_def d = msyn_default_scene_job_def();
    msyn_scene_job_result r;
    char err[256];
    assert_int_equal(msyn_scene_job_run(&d, &r, err, sizeof err), 0);
    print_message("%.0f s: %ld arm-box and %ld arm-pendulum contacts (%d steps with the arm "
                  "touching), %ld box-box; E0 %.2f J, max E - E0 - W_muscle %.3f J; "
                  "activations [%.3f, %.3f], max |F| %.0f N\n",
                  d.duration, r.arm_box_contacts, r.arm_pendulum_contacts,
                  r.steps_with_arm_contact, r.box_box_contacts, r.energy0, r.max_excess_J,
                  r.min_activation, r.max_activation, r.max_force_N);
    assert_true(d.duration >= 5.0);
    assert_int_equal(r.n_rows, 601);
    assert_true(r.all_finite);
    assert_true(r.arm_box_contacts > 0 && r.arm_pendulum_contacts > 0);
    assert_true(r.steps_with_arm_contact > 100);
    assert_true(r.min_activation >= 0.0 && r.max_activation <= 1.0);
    assert_true(r.max_force_N < 1e4); // the strongest muscle's F0 is 1219 N
    // contacts and joints only dissipate: energy gained is at most the muscles' work
    assert_true(r.max_excess_J < 0.5);
    for (int i = 0; i < r.n_rows * MSYN_SCENE_LOG_COLS; i++)
        assert_true(isfinite(r.log[i]));
    // the last row's energy and work agree with the bound too
    const double *last = r.log + (size_t)(r.n_rows - 1) * MSYN_SCENE_LOG_COLS;
    assert_true(last[MSYN_SCENE_LOG_COLS - 2] - r.energy0 - last[MSYN_SCENE_LOG_COLS - 1] < 0.5);
    msyn_scene_job_free(&r);
}

static void stronger_swing_stays_stable(void **s)
{
    (void)s;
    // every muscle at full activation in turn: co-contraction slams the arm into the stack
    msyn_scene_job_def d = msyn_default_scene_job_def();
    d.duration = 5.0;
    for (int i = 0; i < MSYN_ARM_MUSCLES; i++)
        d.activation[i] = 1.0;
    d.activation[1] = 0.0;
    msyn_scene_job_result r;
    char err[256];
    assert_int_equal(msyn_scene_job_run(&d, &r, err, sizeof err), 0);
    print_message("full flexion: E excess %.3f J, max |F| %.0f N, %ld arm contacts\n",
                  r.max_excess_J, r.max_force_N, r.arm_box_contacts + r.arm_pendulum_contacts);
    assert_true(r.all_finite);
    assert_true(r.max_excess_J < 0.5);
    msyn_scene_job_free(&r);
    d.activation[0] = 2.0;
    assert_int_equal(msyn_scene_job_run(&d, &r, err, sizeof err), MSYN_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(strikes_without_blow_up),
        cmocka_unit_test(stronger_swing_stays_stable),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
