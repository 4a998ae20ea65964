// BVH parser and forward kinematics (CMU 124_01 and synthetic files), every
// malformed-input message with its line number, rotation helpers, the
// cubic-spline resampler and the start-rate estimate.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bvh.h"
#include "errors.h"
#include "resample.h"
#include "rotation.h"

#define CMU "models/data/cmu/124_01.bvh"

static void cmu_file(void **s)
{
    (void)s;
    msyn_bvh b;
    char err[256];
    assert_int_equal(msyn_bvh_read(CMU, &b, err, sizeof err), 0);
    assert_int_equal(b.n_joints, 31);
    assert_int_equal(b.n_channels, 96);
    assert_int_equal(b.n_frames, 644);
    assert_true(fabs(b.frame_time - 0.0083333) < 1e-12);
    assert_string_equal(b.joint[0].name, "Hips");
    assert_int_equal(b.joint[0].n_channels, 6);
    assert_int_equal(b.joint[0].channel[0], MSYN_BVH_XPOS);
    assert_int_equal(b.joint[0].channel[3], MSYN_BVH_ZROT);
    assert_int_equal(b.joint[0].channel[5], MSYN_BVH_XROT);
    int rt = msyn_bvh_find(&b, "RThumb");
    assert_true(rt > 0 && b.joint[rt].has_end);
    assert_true(fabs(b.motion[95] - 0.0) < 1e-12);
    assert_true(fabs(b.motion[96 + 3] - -38.6894) < 1e-12); // frame 1, root Zrotation
    // Frame 0 is the T-pose with a zero root rotation: LeftUpLeg = root + offsets.
    double pos[31 * 3], rot[31 * 9], end[31 * 3];
    msyn_bvh_fk(&b, 0, pos, rot, end);
    int lu = msyn_bvh_find(&b, "LeftUpLeg");
    assert_true(fabs(pos[3 * lu] - (8.7674 + 1.43652)) < 1e-9);
    assert_true(fabs(pos[3 * lu + 1] - (16.9633 - 1.81092)) < 1e-9);
    assert_true(fabs(pos[3 * lu + 2] - (-4.4069 + 0.91346)) < 1e-9);
    // Bone lengths are frame-invariant.
    int fa = msyn_bvh_find(&b, "RightForeArm"), ha = msyn_bvh_find(&b, "RightHand");
    for (int f = 1; f < b.n_frames; f += 50) {
        msyn_bvh_fk(&b, f, pos, rot, end);
        double d = 0;
        for (int k = 0; k < 3; k++)
            d += pow(pos[3 * ha + k] - pos[3 * fa + k], 2);
        assert_true(fabs(sqrt(d) - 3.28364) < 1e-9);
    }
    msyn_bvh_free(&b);
}

static const char *tiny =
    "HIERARCHY\n"
    "ROOT r\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Xrotation Zrotation Yrotation\n"
    "  JOINT a\n  {\n    OFFSET 0 1 0\n    CHANNELS 1 Yrotation\n"
    "    JOINT b\n    {\n      OFFSET 1 0 0\n      CHANNELS 0\n"
    "      End Site\n      {\n        OFFSET 0 0 2\n      }\n    }\n  }\n}\n"
    "MOTION\nFrames: 2\nFrame Time: 0.01\n"
    "1 2 3 0 0 0 90\n"
    "0 0 0 30 40 50 0\n";

static void any_order_and_count(void **s)
{
    (void)s;
    msyn_bvh b;
    char err[256];
    assert_int_equal(msyn_bvh_parse(tiny, "tiny", &b, err, sizeof err), 0);
    assert_int_equal(b.n_joints, 3);
    assert_int_equal(b.n_channels, 7);
    assert_int_equal(b.joint[2].n_channels, 0);
    double pos[9], rot[27], end[9];
    // Frame 0: root at (1,2,3); joint a rotated 90 deg about Y: b's offset (1,0,0) -> (0,0,-1).
    msyn_bvh_fk(&b, 0, pos, rot, end);
    assert_true(fabs(pos[3 * 1 + 1] - 3) < 1e-12);
    assert_true(fabs(pos[3 * 2 + 0] - 1) < 1e-12 && fabs(pos[3 * 2 + 2] - 2) < 1e-12);
    // End Site (0,0,2) of b, rotated with a: -> (2,0,0) from b.
    assert_true(fabs(end[3 * 2 + 0] - 3) < 1e-12 && fabs(end[3 * 2 + 2] - 2) < 1e-12);
    // Frame 1: the root's local rotation is Rx(30) Rz(40) Ry(50), in file order.
    double r[9], a[9], bb[9], c[9], t[9], want[9];
    msyn_bvh_local_rotation(&b, 1, 0, r);
    msyn_rot_coord(0, 30 * M_PI / 180, a), msyn_rot_coord(2, 40 * M_PI / 180, bb);
    msyn_rot_coord(1, 50 * M_PI / 180, c);
    msyn_rot_mul(a, bb, t), msyn_rot_mul(t, c, want);
    for (int i = 0; i < 9; i++)
        assert_true(fabs(r[i] - want[i]) < 1e-12);
    msyn_bvh_free(&b);
}

// Replace the first occurrence of from by to in tiny and expect an error naming line.
static void expect_error(const char *from, const char *to, int line, const char *words)
{
    char text[2048], err[256], *p = strstr(tiny, from) ? text : NULL;
    assert_non_null(p);
    const char *at = strstr(tiny, from);
    size_t pre = (size_t)(at - tiny);
    memcpy(text, tiny, pre);
    strcpy(text + pre, to);
    strcat(text, at + strlen(from));
    msyn_bvh b;
    err[0] = 0;
    assert_int_equal(msyn_bvh_parse(text, "x.bvh", &b, err, sizeof err), MSYN_EPARSE);
    char want[32];
    snprintf(want, sizeof want, "x.bvh:%d:", line);
    if (!strstr(err, want) || !strstr(err, words))
        fail_msg("got '%s', want '%s' and '%s'", err, want, words);
    assert_null(b.joint);
    assert_null(b.motion);
}

static void malformed(void **s)
{
    (void)s;
    // Lines: 21 MOTION, 22 Frames, 23 Frame Time, 24 frame 0, 25 frame 1.
    expect_error("0 0 0 30 40 50 0\n", "", 25, "truncated motion: 1 of 2 frames");
    expect_error("0 0 0 30 40 50 0\n", "0 0 0 30 40 50\n", 25, "has 6 values, the hierarchy has 7");
    expect_error("0 0 0 30 40 50 0\n", "0 0 0 30 40 50 0 7\n", 25, "has 8 values");
    expect_error("Zrotation Yrotation", "Wrotation Yrotation", 5, "unknown channel 'Wrotation'");
    expect_error("1 2 3 0 0 0 90", "1 2 3 0 zero 0 90", 24, "'zero' is not a finite number");
    expect_error("1 2 3 0 0 0 90", "1 2 3 0 nan 0 90", 24, "not a finite number");
    expect_error("Frame Time: 0.01", "Frame Time: 0", 23, "Frame Time must be positive");
    expect_error("CHANNELS 1 Yrotation", "CHANNELS 2 Yrotation", 10, "unknown channel 'JOINT'");
    expect_error("CHANNELS 1 Yrotation", "CHANNELS 7 Yrotation", 9, "integer 0..6");
    expect_error("OFFSET 0 1 0", "OFFSET 0 one 0", 8, "OFFSET: 'one'");
    expect_error("Frames: 2", "Frames: 1", 25, "extra data after the last frame");
    expect_error("MOTION", "MOTIO", 21, "expected 'MOTION', found 'MOTIO'");
    char err[256];
    msyn_bvh b;
    assert_int_equal(msyn_bvh_read("no/such.bvh", &b, err, sizeof err), MSYN_EIO);
    assert_non_null(strstr(err, "no/such.bvh"));
}

static void rotations(void **s)
{
    (void)s;
    static const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int o = 0; o < 6; o++)
        for (int trial = 0; trial < 50; trial++) {
            double q[3] = {-3 + 6 * (trial % 7) / 7.0, -1.4 + 2.8 * (trial % 5) / 5.0,
                           -3 + 6 * (trial % 11) / 11.0};
            double a[9], b[9], c[9], t[9], r[9], back[3];
            msyn_rot_coord(orders[o][0], q[0], a), msyn_rot_coord(orders[o][1], q[1], b);
            msyn_rot_coord(orders[o][2], q[2], c);
            msyn_rot_mul(a, b, t), msyn_rot_mul(t, c, r);
            msyn_rot_tait_bryan(r, orders[o], back);
            for (int k = 0; k < 3; k++)
                assert_true(fabs(remainder(back[k] - q[k], 2 * M_PI)) < 1e-9);
            double qu[4];
            msyn_rot_to_quat(r, qu);
            // Rotating x by the quaternion equals r x.
            double w = qu[0], x = qu[1], y = qu[2], z = qu[3];
            double rx0 = 1 - 2 * (y * y + z * z), rx1 = 2 * (x * y + w * z), rx2 = 2 * (x * z - w * y);
            assert_true(fabs(rx0 - r[0]) < 1e-12 && fabs(rx1 - r[3]) < 1e-12 && fabs(rx2 - r[6]) < 1e-12);
        }
    assert_true(fabs(msyn_unwrap_near(-3.0, 3.2) - (-3.0 + 2 * M_PI)) < 1e-12);
}

// A definition's frame placement: zeros are the identity, a reflection or a
// sheared matrix is refused, and only an exact identity counts as unmoved.
static void frames(void **s)
{
    (void)s;
    const double zero[9] = {0}, o0[3] = {0, 0, 0}, o1[3] = {1, 0, 0};
    double R[9];
    int moved = -1;
    assert_int_equal(msyn_rot_frame(zero, o0, R, &moved), 0);
    assert_int_equal(moved, 0);
    for (int i = 0; i < 9; i++)
        assert_true(R[i] == (i % 4 == 0));
    assert_int_equal(msyn_rot_frame(zero, o1, R, &moved), 0);
    assert_int_equal(moved, 1);
    double yup[9] = {1, 0, 0, 0, 0, 1, 0, -1, 0}; // z onto y: a rotation about x
    assert_int_equal(msyn_rot_frame(yup, o0, R, &moved), 0);
    assert_int_equal(moved, 1);
    const double mirror[9] = {1, 0, 0, 0, 1, 0, 0, 0, -1}, shear[9] = {1, 0.1, 0, 0, 1, 0, 0, 0, 1};
    assert_int_equal(msyn_rot_frame(mirror, o0, R, NULL), -1);
    assert_int_equal(msyn_rot_frame(shear, o0, R, NULL), -1);
    const double bad_origin[3] = {NAN, 0, 0};
    assert_int_equal(msyn_rot_frame(zero, bad_origin, R, NULL), -1);
}

static void spline(void **s)
{
    (void)s;
    enum { N = 121, M = 1001 };
    double t[N], y[N], to[M], yo[M], dy[M];
    for (int i = 0; i < N; i++)
        t[i] = i / 120.0, y[i] = sin(2 * M_PI * 1.5 * t[i]);
    for (int i = 0; i < M; i++)
        to[i] = i / 1000.0;
    assert_int_equal(msyn_resample_cubic(t, y, N, to, M, yo, dy), 0);
    double ev = 0, ed = 0;
    for (int i = 50; i < M - 50; i++) { // natural ends bend the first/last samples
        ev = fmax(ev, fabs(yo[i] - sin(2 * M_PI * 1.5 * to[i])));
        ed = fmax(ed, fabs(dy[i] - 2 * M_PI * 1.5 * cos(2 * M_PI * 1.5 * to[i])));
    }
    assert_true(ev < 1e-5);
    assert_true(ed < 2e-3 * 2 * M_PI * 1.5);
    // Knots are reproduced exactly; a straight line exactly everywhere.
    for (int i = 0; i < N; i++)
        y[i] = 2 * t[i] - 1;
    assert_int_equal(msyn_resample_cubic(t, y, N, to, M, yo, dy), 0);
    for (int i = 0; i < M - 1; i++)
        assert_true(fabs(yo[i] - (2 * to[i] - 1)) < 1e-12 && fabs(dy[i] - 2) < 1e-9);
    double bad[3] = {0, 0, 1};
    assert_int_equal(msyn_resample_cubic(bad, y, 3, to, 1, yo, dy), MSYN_EINVAL);
}

// The start rate: exact on quadratics, the interpolating parabola's end slope
// on 3 samples, and its noise over 11 samples as its header says.
static void start_rate(void **s)
{
    (void)s;
    const double three[6] = {1, 9, 5, 9, 2, 9}; // strided: 1, 5, 2
    // (-3 y0 + 4 y1 - y2) / 2h: the parabola through them, at x = 0
    assert_true(fabs(msyn_start_rate(three, 2, 3, 0.5, 11) - 7.5 / 0.5) < 1e-12);
    const double two[2] = {1, 4};
    assert_true(fabs(msyn_start_rate(two, 1, 2, 0.1, 11) - 30.0) < 1e-12);
    double y[20], noise = 0.0;
    for (int i = 0; i < 20; i++) // only the first 11 count
        y[i] = i < 11 ? 1 + 2 * (0.01 * i) - 30 * (0.01 * i) * (0.01 * i) : 1e3;
    assert_true(fabs(msyn_start_rate(y, 1, 20, 0.01, 11) - 2.0) < 1e-9);
    for (int i = 0; i < 11; i++) { // the estimate is linear in y: SD^2 = sigma^2 sum w_i^2
        double e[11] = {0};
        e[i] = 1.0;
        double w = msyn_start_rate(e, 1, 11, 1.0, 11);
        noise += w * w;
    }
    noise = 0.5 * sqrt(noise) / 0.01; // 0.5 deg at 100 Hz, in deg/s
    assert_true(noise > 17.0 && noise < 18.5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(cmu_file),   cmocka_unit_test(any_order_and_count),
        cmocka_unit_test(malformed),  cmocka_unit_test(rotations),
        cmocka_unit_test(spline),     cmocka_unit_test(start_rate),
        cmocka_unit_test(frames),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
