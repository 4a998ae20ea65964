// The scene demo: the muscle-driven arm strikes a stack of boxes and a hanging
// pendulum for 6 s; the muscle layer stays finite and within bounds, and the
// bodies never hold more energy than they started with plus the muscles' work.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>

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

static int sh(const char *fmt, const char *a, const char *b)
{
    char cmd[1024];
    snprintf(cmd, sizeof cmd, fmt, a, b);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void command_line(void **s)
{
    (void)s;
    const char *msyn = getenv("MSYN");
    if (!msyn)
        skip();
    char dir[] = "/tmp/msyn_scene_XXXXXX", p[256];
    assert_non_null(mkdtemp(dir));
    struct stat sb;
    assert_int_equal(sh("%s scene --duration 1 --out %s/ok > /dev/null", msyn, dir), 0);
    snprintf(p, sizeof p, "%s/ok/scene.csv", dir);
    assert_int_equal(stat(p, &sb), 0);
    snprintf(p, sizeof p, "%s/ok/scene.json", dir);
    assert_int_equal(stat(p, &sb), 0);
    const char *bad[] = {"%s scene --duration -1 --out %s/bad 2> /dev/null",
                         "%s scene --boxes 99 --out %s/bad 2> /dev/null",
                         "%s scene --friction x --out %s/bad 2> /dev/null"};
    for (int i = 0; i < 3; i++)
        assert_int_equal(sh(bad[i], msyn, dir), 2);
    snprintf(p, sizeof p, "%s/bad", dir);
    assert_int_not_equal(stat(p, &sb), 0);
    assert_int_equal(sh("rm -rf %s%s", dir, ""), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(strikes_without_blow_up),
        cmocka_unit_test(stronger_swing_stays_stable),
        cmocka_unit_test(command_line),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
