// The recorded twin: deterministic for a seed (the bundled files regenerate
// bit for bit), truth within the documented perturbations, sane recordings.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_dir.h"
#include "arm_muscles.h"
#include "twin.h"


static char *slurp(const char *path, long *len)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    fseek(fp, 0, SEEK_END);
    *len = ftell(fp);
    rewind(fp);
    char *b = malloc((size_t)*len + 1);
    if (fread(b, 1, (size_t)*len, fp) != (size_t)*len)
        *len = -1;
    fclose(fp);
    return b;
}

static void bundled_data_regenerates(void **s)
{
    (void)s;
    static msyn_twin tw;
    char err[512];
    msyn_twin_def d = msyn_default_twin_def();
    assert_int_equal(msyn_twin_make(&d, &tw, err, sizeof err), 0);
    assert_int_equal(msyn_twin_write(&tw, test_dir, err, sizeof err), 0);
    const char *files[4] = {"emg.csv", "target.csv", "kinematics.csv", "truth.json"};
    for (int i = 0; i < 4; i++) {
        char a[300], b[300];
        snprintf(a, sizeof a, "%s/%s", test_dir, files[i]);
        snprintf(b, sizeof b, "models/data/twin/%s", files[i]);
        long la, lb;
        char *x = slurp(a, &la), *y = slurp(b, &lb);
        assert_non_null(x);
        assert_non_null(y);
        if (la != lb || memcmp(x, y, (size_t)la) != 0)
            fail_msg("%s differs from the bundled %s (run make data after a deliberate change)", a, b);
        free(x), free(y);
    }
    msyn_twin_free(&tw);
}

static void truth_and_recordings(void **s)
{
    (void)s;
    static msyn_twin a, b;
    char err[512];
    msyn_twin_def d = msyn_default_twin_def();
    d.seed = 7, d.n_throws = 4, d.duration = 1.2;
    assert_int_equal(msyn_twin_make(&d, &a, err, sizeof err), 0);
    assert_int_equal(msyn_twin_make(&d, &b, err, sizeof err), 0);
    assert_int_equal(a.n_emg, b.n_emg);
    assert_memory_equal(a.emg, b.emg, sizeof(double) * (size_t)a.n_emg * MSYN_TWIN_MUSCLES);
    assert_memory_equal(a.target, b.target, sizeof(double) * 3 * (size_t)a.n_target);
    // the throws tile the record, each 1.2 s +- 10%
    int total = 0;
    for (int i = 0; i < a.n_throws; i++) {
        assert_true(a.throw_duration[i] >= 1.08 - 1e-3 && a.throw_duration[i] <= 1.32 + 1e-3);
        assert_true(a.throw_amplitude[i] >= 0.9 && a.throw_amplitude[i] <= 1.1);
        total += (int)lround(a.throw_duration[i] * 1000);
    }
    assert_int_equal(total, a.n_emg);
    assert_int_equal(a.n_target, 121);
    // P*: the defaults perturbed within the documented ranges, on the mismatched muscle
    static msyn_param_set def;
    msyn_arm_param_defaults(&def);
    for (int i = 0; i < 6; i++) {
        const msyn_muscle_def *t = &a.truth.muscles[i], *o = &def.muscles[i];
        assert_true(t->f0 >= 0.7 * o->f0 && t->f0 <= 1.3 * o->f0);
        assert_true(t->moment_arm / o->moment_arm >= 0.8 && t->moment_arm / o->moment_arm <= 1.2);
        assert_true(t->l_rest / t->l_opt > 0.85 && t->l_rest / t->l_opt < 1.15);
        assert_true(fabs(t->q_rest - o->q_rest) <= 20 * M_PI / 180 + 1e-12);
        assert_int_equal(t->curves, MSYN_CURVES_THELEN2003);
        assert_true(t->moment_arm_slope != 0.0 && fabs(t->moment_arm_slope) < 0.16);
    }
    // W* columns have unit maximum; the EMG is in volts (around a millivolt)
    for (int j = 0; j < MSYN_TWIN_SYNERGIES; j++) {
        double top = 0;
        for (int m = 0; m < MSYN_TWIN_MUSCLES; m++)
            top = fmax(top, a.W[m * MSYN_TWIN_SYNERGIES + j]);
        assert_true(fabs(top - 1.0) < 1e-15);
    }
    double peak = 0;
    for (long k = 0; k < (long)a.n_emg * MSYN_TWIN_MUSCLES; k++)
        peak = fmax(peak, fabs(a.emg[k]));
    assert_true(peak > 1e-4 && peak < 2e-2);
    // the recorded throw moves every flexion by tens of degrees, inside the joints' ranges
    for (int j = 0; j < 3; j++) {
        double lo = INFINITY, hi = -INFINITY;
        for (int k = 0; k < a.n_target; k++) {
            double q = a.target_clean[3 * k + j] * 180 / M_PI;
            lo = fmin(lo, q), hi = fmax(hi, q);
            assert_true(fabs(a.target[3 * k + j] - a.target_clean[3 * k + j]) < 5 * 0.5 * M_PI / 180);
        }
        assert_true(hi - lo > 20.0);
        assert_true(lo > -95 && hi < 185);
    }
    // another seed makes another twin
    msyn_twin_free(&b);
    d.seed = 8;
    assert_int_equal(msyn_twin_make(&d, &b, err, sizeof err), 0);
    assert_true(b.truth.muscles[0].f0 != a.truth.muscles[0].f0);
    msyn_twin_free(&a);
    msyn_twin_free(&b);
}

static void refuses_bad_settings(void **s)
{
    (void)s;
    static msyn_twin tw;
    char err[512];
    msyn_twin_def d = msyn_default_twin_def();
    d.n_throws = 0;
    assert_true(msyn_twin_make(&d, &tw, err, sizeof err) < 0);
    msyn_twin_free(&tw);
    d = msyn_default_twin_def();
    d.bvh_path = "/nonexistent.bvh";
    assert_true(msyn_twin_make(&d, &tw, err, sizeof err) < 0);
    assert_non_null(strstr(err, "/nonexistent.bvh"));
    msyn_twin_free(&tw);
    d = msyn_default_twin_def();
    d.bvh_start = 5.0; // past the pitch's end
    assert_true(msyn_twin_make(&d, &tw, err, sizeof err) < 0);
    assert_non_null(strstr(err, "outside the motion"));
    msyn_twin_free(&tw);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(bundled_data_regenerates),
                                       cmocka_unit_test(truth_and_recordings),
                                       cmocka_unit_test(refuses_bad_settings)};
    return cmocka_run_group_tests(tests, test_dir_setup, test_dir_teardown);
}
