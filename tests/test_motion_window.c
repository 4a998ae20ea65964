// The window an object moves in: a synthetic box carried from 1.0 to 2.0 s
// (two markers, noise, one marker lost for a while, a pause mid-way) found to
// the frame; the real box lift's box (pyomeca recording, 8 markers, mm) found
// where its markers show it lifted and put down; bad input named.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "c3d.h"
#include "errors.h"
#include "motion_window.h"

enum { F = 300 }; // 3 s at 100 Hz

static void synthetic_carry_found_to_the_frame(void **s)
{
    (void)s;
    static double a[3 * F], b[3 * F];
    srand(7);
    for (int f = 0; f < F; f++) {
        double t = f / 100.0, x = 0;
        if (t > 1.0) // 0.3 m/s from 1.0 to 1.4 s, still to 1.45, on to 2.0 s
            x = 0.3 * (fmin(t, 1.4) - 1.0) + (t > 1.45 ? 0.3 * (fmin(t, 2.0) - 1.45) : 0);
        for (int k = 0; k < 3; k++) {
            double noise = 1e-4 * ((double)rand() / RAND_MAX - 0.5);
            a[3 * f + k] = (k == 0 ? x : 0.1 * k) + noise;
            b[3 * f + k] = (k == 0 ? x + 0.2 : 0.1 * k) - noise;
        }
        if (f >= 120 && f < 160) // marker b lost
            b[3 * f] = b[3 * f + 1] = b[3 * f + 2] = NAN;
    }
    const double *xyz[2] = {a, b};
    double on, off;
    char err[200];
    assert_int_equal(msyn_motion_window(xyz, 2, F, 100, 0.05, 0.1, &on, &off, err, sizeof err), 0);
    // the central difference sees motion from the frame before 1.0 s to the one after 2.0 s
    assert_true(fabs(on - 1.0) <= 0.0100001 && fabs(off - 2.0) <= 0.0200001);
    // without the bridge, the longer spell alone: 1.45 .. 2.0 s
    assert_int_equal(msyn_motion_window(xyz, 2, F, 100, 0.05, 0.0, &on, &off, err, sizeof err), 0);
    assert_true(fabs(on - 1.45) <= 0.0100001 && fabs(off - 2.0) <= 0.0200001);
}

static void real_box_lift(void **s)
{
    (void)s;
    msyn_c3d c;
    char err[300];
    assert_int_equal(msyn_c3d_read("models/data/pyomeca/markers_analogs.c3d", &c, err, sizeof err), 0);
    static const char *const box[8] = {"boite:gauche_ext", "boite:gauche_int", "boite:droite_int",
                                       "boite:droite_ext", "boite:avant_gauche", "boite:avant_droit",
                                       "boite:arriere_droit", "boite:arriere_gauche"};
    double *xyz[8];
    for (int m = 0; m < 8; m++) {
        xyz[m] = malloc(sizeof(double) * 3 * (size_t)c.n_frames);
        assert_int_equal(msyn_c3d_marker(&c, box[m], xyz[m], err, sizeof err), 0);
    }
    double on, off;
    assert_int_equal(msyn_motion_window((const double *const *)xyz, 8, c.n_frames, c.point_rate,
                                        20.0, 0.1, &on, &off, err, sizeof err), 0);
    // an independent reading (a script over `msyn c3d --markers`: the median
    // central-difference speed of the 8 box markers) crosses 20 mm/s at 1.54 s
    // (lifted) and is last above it at 4.16 s, the window ending a frame later
    // (let go: the box settles while the hand leaves it at about 4.05 s)
    assert_true(fabs(on - 1.54) < 0.015);
    assert_true(fabs(off - 4.17) < 0.015);
    for (int m = 0; m < 8; m++)
        free(xyz[m]);
    msyn_c3d_free(&c);
}

static void bad_input_named(void **s)
{
    (void)s;
    static double still[3 * F], lost[3 * F];
    for (int f = 0; f < 3 * F; f++)
        lost[f] = NAN;
    const double *a[1] = {still}, *b[1] = {lost};
    double on, off;
    char err[200];
    assert_int_equal(msyn_motion_window(a, 1, F, 100, 0.05, 0.1, &on, &off, err, sizeof err),
                     MSYN_EINVAL);
    assert_non_null(strstr(err, "no frame moves"));
    assert_int_equal(msyn_motion_window(b, 1, F, 100, 0.05, 0.1, &on, &off, err, sizeof err),
                     MSYN_EINVAL);
    assert_non_null(strstr(err, "no marker is seen"));
    assert_int_equal(msyn_motion_window(a, 1, 2, 100, 0.05, 0.1, &on, &off, err, sizeof err),
                     MSYN_EINVAL);
    assert_int_equal(msyn_motion_window(a, 1, F, 0, 0.05, 0.1, &on, &off, err, sizeof err),
                     MSYN_EINVAL);
    assert_non_null(strstr(err, "rate"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(synthetic_carry_found_to_the_frame),
        cmocka_unit_test(real_box_lift),
        cmocka_unit_test(bad_input_named),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
