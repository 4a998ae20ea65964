// Joint angles from markers: landmarks carried by the skeleton's bodies
// (forward kinematics of known angles through ODE) give the angles back within
// 0.1 deg, directly and through a marker map and a C3D recording (with gaps
// filled); the spline gap filler at hand-checked points; map and gap errors;
// the bundled pyomeca recording through `msyn angles`.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ode/ode.h>

#include "c3d.h"
#include "errors.h"
#include "isb_angles.h"
#include "marker_map.h"
#include "rotation.h"
#include "skeleton_table.h"
#include "test_cli.h"

#define DEG (M_PI / 180)

// Landmarks fixed in the skeleton's bodies, placed in the reference pose.
typedef struct rig {
    msyn_skeleton *sk;
    int body[MSYN_LM_COUNT];
    double local[MSYN_LM_COUNT][3];
    int arm_dof[MSYN_ISB_DOF];
} rig;

static void body_pose(const msyn_skeleton *sk, int b, double R[9], double p[3])
{
    const dReal *r = dBodyGetRotation(sk->body[b]), *x = dBodyGetPosition(sk->body[b]);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            R[3 * i + j] = r[4 * i + j];
        p[i] = x[i];
    }
}

static void rig_init(rig *g)
{
    char err[256];
    g->sk = msyn_skeleton_create_default(1.86, 72, 0, err, sizeof err);
    assert_non_null(g->sk);
    double *q0 = calloc((size_t)g->sk->n_dof, sizeof(double));
    msyn_skeleton_set_pose(g->sk, q0, NULL);
    free(q0);
    int th = msyn_skeleton_find_body(g->sk, "thorax"),
        ua = msyn_skeleton_find_body(g->sk, "r_upper_arm");
    int fa = msyn_skeleton_find_body(g->sk, "r_forearm"), ha = msyn_skeleton_find_body(g->sk, "r_hand");
    assert_true(th > 0 && ua > 0 && fa > 0 && ha > 0);
    double top[3], gh[3], el[3], wr[3];
    msyn_skeleton_distal_end(g->sk, th, top);
    msyn_skeleton_joint_centre(g->sk, ua, gh);
    msyn_skeleton_joint_centre(g->sk, fa, el);
    msyn_skeleton_joint_centre(g->sk, ha, wr);
    // Reference-pose positions (world: x forward, y left, z up; the right arm at y < 0).
    double ref[MSYN_LM_COUNT][3] = {
        [MSYN_LM_STER] = {0.08, 0, top[2] - 0.02},
        [MSYN_LM_C7] = {-0.06, 0, top[2]},
        [MSYN_LM_XIPH] = {0.10, 0, top[2] - 0.20},
        [MSYN_LM_T8] = {-0.08, 0, top[2] - 0.16},
        [MSYN_LM_AC] = {gh[0], gh[1], gh[2] + 0.05},
        [MSYN_LM_GH] = {gh[0], gh[1], gh[2]},
        [MSYN_LM_EL] = {el[0], el[1] - 0.03, el[2]},
        [MSYN_LM_EM] = {el[0], el[1] + 0.03, el[2]},
        [MSYN_LM_RS] = {wr[0], wr[1] - 0.025, wr[2]},
        [MSYN_LM_US] = {wr[0], wr[1] + 0.025, wr[2]},
        [MSYN_LM_MCP2] = {wr[0], wr[1] - 0.03, wr[2] - 0.08}, // their midpoint on the hand's axis
        [MSYN_LM_MCP5] = {wr[0], wr[1] + 0.03, wr[2] - 0.07},
    };
    int carrier[MSYN_LM_COUNT] = {th, th, th, th, th, ua, ua, fa, fa, ha, ha, ua};
    for (int k = 0; k < MSYN_LM_COUNT; k++) {
        double R[9], p[3], d[3];
        g->body[k] = carrier[k];
        body_pose(g->sk, carrier[k], R, p);
        for (int i = 0; i < 3; i++)
            d[i] = ref[k][i] - p[i];
        msyn_rot_tapply(R, d, g->local[k]);
    }
    for (int d = 0; d < MSYN_ISB_DOF; d++) {
        g->arm_dof[d] = msyn_skeleton_find_dof(g->sk, msyn_isb_dof_names[d]);
        assert_true(g->arm_dof[d] >= 6);
    }
}

// Landmarks at pose q (n_dof values).
static void rig_markers(rig *g, const double *q, double lm[3 * MSYN_LM_COUNT])
{
    msyn_skeleton_set_pose(g->sk, q, NULL);
    for (int k = 0; k < MSYN_LM_COUNT; k++) {
        double R[9], p[3], w[3];
        body_pose(g->sk, g->body[k], R, p);
        msyn_rot_apply(R, g->local[k], w);
        for (int i = 0; i < 3; i++)
            lm[3 * k + i] = w[i] + p[i];
    }
}

// A smooth motion over the arm's ranges (frame f of 100 Hz), root turned and tilted.
static void motion(const rig *g, int f, double *q)
{
    memset(q, 0, sizeof(double) * (size_t)g->sk->n_dof);
    double t = f * 0.01;
    static const double mid[MSYN_ISB_DOF] = {40, 30, 10, 70, 40, 0, -5};
    static const double amp[MSYN_ISB_DOF] = {35, 55, 60, 65, 70, 60, 20};
    for (int d = 0; d < MSYN_ISB_DOF; d++)
        q[g->arm_dof[d]] = (mid[d] + amp[d] * sin(2 * M_PI * (0.3 + 0.07 * d) * t + d)) * DEG;
    q[0] = 0.3, q[1] = -0.2, q[2] = 0.9;
    q[3] = (120 + 30 * sin(t)) * DEG, q[4] = 10 * DEG * sin(0.7 * t), q[5] = -8 * DEG;
}

static double max_error(const rig *g, const double *q, const double *got)
{
    double e = 0;
    for (int d = 0; d < MSYN_ISB_DOF; d++)
        e = fmax(e, fabs(remainder(got[d] - q[g->arm_dof[d]], 2 * M_PI)));
    return e / DEG;
}

static void round_trip(void **s)
{
    (void)s;
    rig g;
    rig_init(&g);
    double *q = malloc(sizeof(double) * (size_t)g.sk->n_dof), lm[3 * MSYN_LM_COUNT], a[MSYN_ISB_DOF];
    double worst[2] = {0, 0};
    // The reference pose is zero on every DOF.
    memset(q, 0, sizeof(double) * (size_t)g.sk->n_dof);
    rig_markers(&g, q, lm);
    assert_int_equal(msyn_isb_arm_angles(lm, 1, 0, NULL, a), 0);
    for (int d = 0; d < MSYN_ISB_DOF; d++) {
        if (fabs(a[d]) >= 1e-9)
            printf("reference pose: %s = %g deg\n", msyn_isb_dof_names[d], a[d] / DEG);
        assert_true(fabs(a[d]) < 1e-9);
    }
    // Each DOF alone moves only its own angle, with the skeleton's sign.
    for (int d = 0; d < MSYN_ISB_DOF; d++) {
        memset(q, 0, sizeof(double) * (size_t)g.sk->n_dof);
        q[g.arm_dof[d]] = 30 * DEG;
        rig_markers(&g, q, lm);
        assert_int_equal(msyn_isb_arm_angles(lm, 1, 0, NULL, a), 0);
        assert_true(max_error(&g, q, a) < 1e-6);
    }
    // 4 s of combined motion, GH given and GH from AC.
    for (int f = 0; f < 400; f++) {
        motion(&g, f, q);
        rig_markers(&g, q, lm);
        for (int with_gh = 0; with_gh < 2; with_gh++) {
            assert_int_equal(msyn_isb_arm_angles(lm, with_gh, 0.05, NULL, a), 0);
            worst[with_gh] = fmax(worst[with_gh], max_error(&g, q, a));
        }
    }
    printf("round trip: worst %.2e deg (GH from AC), %.2e deg (GH given)\n", worst[0], worst[1]);
    assert_true(worst[0] < 0.1 && worst[1] < 0.1);
    // Coincident landmarks: no frame.
    memset(lm, 0, sizeof lm);
    assert_int_equal(msyn_isb_arm_angles(lm, 1, 0, NULL, a), -1);
    free(q);
    msyn_skeleton_destroy(g.sk);
}

static void gap_filling(void **s)
{
    (void)s;
    // A cubic through valid samples: the natural spline of a straight line is the line.
    double y[12];
    for (int i = 0; i < 12; i++)
        y[i] = 2.0 + 0.5 * i;
    y[3] = y[4] = y[5] = NAN, y[9] = NAN;
    int g0, gl;
    assert_int_equal(msyn_fill_gaps(y, 12, 1, 3, &g0, &gl), 0);
    assert_true(fabs(y[4] - 4.0) < 1e-12 && fabs(y[9] - 6.5) < 1e-12);
    // Too long, at the start, at the end; the run is named.
    for (int i = 0; i < 12; i++)
        y[i] = i;
    y[2] = y[3] = y[4] = y[5] = NAN;
    assert_int_equal(msyn_fill_gaps(y, 12, 1, 3, &g0, &gl), -1);
    assert_true(g0 == 2 && gl == 4);
    y[2] = 2, y[3] = 3, y[4] = 4, y[5] = 5, y[0] = NAN;
    assert_int_equal(msyn_fill_gaps(y, 12, 1, 3, &g0, &gl), -1);
    assert_true(g0 == 0 && gl == 1);
    y[0] = 0, y[11] = NAN;
    assert_int_equal(msyn_fill_gaps(y, 12, 1, 3, &g0, &gl), -1);
    assert_true(g0 == 11 && gl == 1);
    // Strided: the natural spline through sin samples (0.2 rad apart) fills a 5-sample gap.
    double z[2 * 60];
    for (int i = 0; i < 60; i++)
        z[2 * i] = sin(0.2 * i), z[2 * i + 1] = 7;
    for (int i = 20; i < 25; i++)
        z[2 * i] = NAN;
    assert_int_equal(msyn_fill_gaps(z, 60, 2, 10, &g0, &gl), 0);
    // The natural spline's values there minus sin, from an independent solve (a dense
    // Gaussian elimination of the spline's tridiagonal system, in Python):
    static const double dev[5] = {0.002425918257131121, 0.00540322887404554, 0.0067165304124631175,
                                  0.0055356737020401114, 0.002542952865086434};
    for (int i = 20; i < 25; i++)
        assert_true(fabs(z[2 * i] - sin(0.2 * i) - dev[i - 20]) < 1e-9);
    assert_true(z[1] == 7 && z[2 * 22 + 1] == 7); // the other channel untouched
}

// A C3D recording of the rig (mm, lab +Z up = the skeleton's world) with its landmark labels.
static void rig_c3d(rig *g, int nf, msyn_c3d *c, double *truth, double *root_truth)
{
    static const char *const labels[MSYN_LM_COUNT] = {"S:IJ",   "S:PX",   "S:C7",   "S:T8",
                                                      "S:ACR",  "S:LEPI", "S:MEPI", "S:RSTY",
                                                      "S:USTY", "S:M2",   "S:M5",   "S:GHC"};
    memset(c, 0, sizeof *c);
    c->n_frames = nf, c->n_points = MSYN_LM_COUNT, c->point_rate = 100, c->first_frame = 1;
    snprintf(c->point_units, sizeof c->point_units, "mm");
    c->point_label = calloc(MSYN_LM_COUNT, sizeof *c->point_label);
    c->points = malloc(sizeof(double) * 3 * MSYN_LM_COUNT * (size_t)nf);
    for (int k = 0; k < MSYN_LM_COUNT; k++)
        snprintf(c->point_label[k], MSYN_C3D_LABEL, "%s", labels[k]);
    double *q = malloc(sizeof(double) * (size_t)g->sk->n_dof);
    for (int f = 0; f < nf; f++) {
        motion(g, f, q);
        rig_markers(g, q, c->points + (size_t)f * 3 * MSYN_LM_COUNT);
        for (int i = 0; i < 3 * MSYN_LM_COUNT; i++)
            c->points[(size_t)f * 3 * MSYN_LM_COUNT + i] *= 1000;
        for (int d = 0; d < MSYN_ISB_DOF; d++)
            truth[f * MSYN_ISB_DOF + d] = q[g->arm_dof[d]];
        for (int k = 0; k < 3; k++)
            root_truth[3 * f + k] = q[3 + k];
    }
    free(q);
}

static void write_text(const char *name, const char *text)
{
    char p[256];
    snprintf(p, sizeof p, "%s/%s", test_dir, name);
    FILE *fp = fopen(p, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
}

#define MAP_MARKERS                                                                                     \
    "\"STER\": \"IJ\", \"XIPH\": \"PX\", \"C7\": \"C7\", \"T8\": \"T8\", \"AC\": \"ACR\", \"EL\": "     \
    "\"LEPI\", "                                                                                        \
    "\"EM\": \"MEPI\", \"RS\": \"RSTY\", \"US\": \"USTY\", \"MCP2\": \"M2\""

static void through_map(void **s)
{
    (void)s;
    rig g;
    rig_init(&g);
    enum { NF = 300 };
    msyn_c3d c;
    double *truth = malloc(sizeof(double) * NF * MSYN_ISB_DOF), root[3 * NF];
    rig_c3d(&g, NF, &c, truth, root);
    // Gaps: US missing for 8 frames, MCP5 for 10 (the default limit).
    for (int f = 100; f < 108; f++)
        c.points[((size_t)f * MSYN_LM_COUNT + MSYN_LM_US) * 3 + 1] = NAN;
    for (int f = 200; f < 210; f++)
        for (int k = 0; k < 3; k++)
            c.points[((size_t)f * MSYN_LM_COUNT + MSYN_LM_MCP5) * 3 + k] = NAN;
    write_text("map.json", "{\"markers\": {" MAP_MARKERS ", \"MCP5\": \"M5\"}}");
    char mp[256], err[512];
    snprintf(mp, sizeof mp, "%s/map.json", test_dir);
    msyn_marker_map map;
    assert_int_equal(msyn_marker_map_read(mp, &map, err, sizeof err), 0);
    assert_int_equal(map.max_gap, 10);
    assert_true(map.gh_below_ac == 0.05 && map.lab_up == 2);
    msyn_arm_motion mo;
    int rc = msyn_arm_motion_from_c3d(&c, &map, "rig.c3d", mp, &mo, err, sizeof err);
    if (rc)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(rc, 0);
    assert_int_equal(mo.filled[MSYN_LM_US], 8);
    assert_int_equal(mo.filled[MSYN_LM_MCP5], 10);
    double worst = 0, worst_gap = 0, worst_root = 0;
    for (int f = 0; f < NF; f++) {
        for (int d = 0; d < MSYN_ISB_DOF; d++) {
            double e = fabs(mo.q[f * MSYN_ISB_DOF + d] - truth[f * MSYN_ISB_DOF + d]) / DEG;
            if ((f >= 100 && f < 108) || (f >= 200 && f < 210))
                worst_gap = fmax(worst_gap, e);
            else
                worst = fmax(worst, e);
        }
        for (int k = 0; k < 3; k++)
            worst_root = fmax(worst_root, fabs(mo.root[3 * f + k] - root[3 * f + k]) / DEG);
    }
    printf("through the map: worst %.2e deg, %.2e deg in filled gaps, root %.2e deg\n", worst, worst_gap,
           worst_root);
    assert_true(worst < 0.1 && worst_gap < 0.1 && worst_root < 0.1);
    msyn_arm_motion_free(&mo);
    // A gap of 11 frames: the marker and the frames (1-based) are named.
    c.points[((size_t)210 * MSYN_LM_COUNT + MSYN_LM_MCP5) * 3] = NAN;
    assert_int_equal(msyn_arm_motion_from_c3d(&c, &map, "rig.c3d", mp, &mo, err, sizeof err),
                     MSYN_EINVAL);
    assert_non_null(strstr(err, "rig.c3d: S:M5 (MCP5): missing in frames 201..211 (11 frames)"));
    // Unless the map allows it.
    write_text("map15.json",
               "{\"markers\": {" MAP_MARKERS ", \"MCP5\": \"M5\"}, \"max_gap_frames\": 15}");
    snprintf(mp, sizeof mp, "%s/map15.json", test_dir);
    assert_int_equal(msyn_marker_map_read(mp, &map, err, sizeof err), 0);
    assert_int_equal(msyn_arm_motion_from_c3d(&c, &map, "rig.c3d", mp, &mo, err, sizeof err), 0);
    msyn_arm_motion_free(&mo);
    // A missing label, a map without MCP5, an unknown landmark.
    write_text("bad1.json", "{\"markers\": {" MAP_MARKERS ", \"MCP5\": \"NOPE\"}}");
    snprintf(mp, sizeof mp, "%s/bad1.json", test_dir);
    assert_int_equal(msyn_marker_map_read(mp, &map, err, sizeof err), 0);
    assert_int_equal(msyn_arm_motion_from_c3d(&c, &map, "rig.c3d", mp, &mo, err, sizeof err),
                     MSYN_EINVAL);
    assert_non_null(strstr(err, "bad1.json: markers.MCP5: 'NOPE' is not a point label of rig.c3d"));
    write_text("bad2.json", "{\"markers\": {" MAP_MARKERS "}}");
    snprintf(mp, sizeof mp, "%s/bad2.json", test_dir);
    assert_int_equal(msyn_marker_map_read(mp, &map, err, sizeof err), MSYN_EINVAL);
    assert_non_null(strstr(err, "bad2.json: markers.MCP5: missing"));
    write_text("bad3.json", "{\"markers\": {" MAP_MARKERS ", \"MCP5\": \"M5\", \"ELBOW\": \"x\"}}");
    snprintf(mp, sizeof mp, "%s/bad3.json", test_dir);
    assert_int_equal(msyn_marker_map_read(mp, &map, err, sizeof err), MSYN_EINVAL);
    assert_non_null(strstr(err, "bad3.json: markers.ELBOW: not a landmark"));
    // T1 and T10 stand for C7 and T8; a landmark given twice is refused.
    write_text(
        "t1.json",
        "{\"markers\": {\"STER\": \"IJ\", \"XIPH\": \"PX\", \"T1\": \"C7\", \"T10\": \"T8\", "
        "\"AC\": \"ACR\", \"EL\": \"LEPI\", \"EM\": \"MEPI\", \"RS\": \"RSTY\", \"US\": \"USTY\", "
        "\"MCP2\": \"M2\", \"MCP5\": \"M5\"}}");
    snprintf(mp, sizeof mp, "%s/t1.json", test_dir);
    assert_int_equal(msyn_marker_map_read(mp, &map, err, sizeof err), 0);
    assert_string_equal(map.label[MSYN_LM_C7], "C7");
    assert_string_equal(map.label[MSYN_LM_T8], "T8");
    write_text("twice.json", "{\"markers\": {" MAP_MARKERS ", \"MCP5\": \"M5\", \"T10\": \"T8\"}}");
    snprintf(mp, sizeof mp, "%s/twice.json", test_dir);
    assert_int_equal(msyn_marker_map_read(mp, &map, err, sizeof err), MSYN_EINVAL);
    assert_non_null(strstr(err, "twice.json: markers.T10: T8 is given twice"));
    write_text("bad4.json", "{\"markers\": {" MAP_MARKERS ", \"MCP5\": \"M5\"}, \"lab_up\": \"-Z\"}");
    snprintf(mp, sizeof mp, "%s/bad4.json", test_dir);
    assert_int_equal(msyn_marker_map_read(mp, &map, err, sizeof err), MSYN_EINVAL);
    assert_non_null(strstr(err, "bad4.json: lab_up"));
    write_text("bad5.json", "{\"markers\": [");
    snprintf(mp, sizeof mp, "%s/bad5.json", test_dir);
    assert_int_equal(msyn_marker_map_read(mp, &map, err, sizeof err), MSYN_EPARSE);
    free(truth);
    msyn_c3d_free(&c);
    msyn_skeleton_destroy(g.sk);
}

// Count data rows of a CSV and read column col's min and max.
static int csv_range(const char *name, int col, double *lo, double *hi)
{
    char p[256], line[1024];
    snprintf(p, sizeof p, "%s/%s", test_dir, name);
    FILE *fp = fopen(p, "r");
    if (!fp)
        return -1;
    int rows = 0;
    *lo = INFINITY, *hi = -INFINITY;
    if (!fgets(line, sizeof line, fp))
        return fclose(fp), -1;
    while (fgets(line, sizeof line, fp)) {
        char *q = line;
        for (int c = 0; c < col; c++)
            q = strchr(q, ',') + 1;
        double v = strtod(q, NULL);
        *lo = fmin(*lo, v), *hi = fmax(*hi, v);
        rows++;
    }
    fclose(fp);
    return rows;
}

static void pyomeca_cli(void **s)
{
    (void)s;
    assert_int_equal(test_cli_run("angles models/data/pyomeca/markers_analogs.c3d --map "
                                  "models/data/pyomeca/markers_analogs_map.json --out $D/target.csv "
                                  "--kinematics $D/k.csv --plot $D/angles.png"),
                     0);
    char png[256];
    snprintf(png, sizeof png, "%s/angles.png", test_dir);
    FILE *fp = fopen(png, "rb");
    unsigned char magic[4] = {0};
    assert_non_null(fp);
    assert_int_equal(fread(magic, 1, 4, fp), 4);
    fclose(fp);
    assert_memory_equal(magic, "\x89PNG", 4);
    double lo, hi;
    assert_int_equal(csv_range("target.csv", 2, &lo, &hi), 580);
    // A seated box lift: the elbow flexes from near straight past a right angle.
    printf("pyomeca elbow flexion %.1f..%.1f deg\n", lo, hi);
    assert_true(lo > 0 && lo < 40 && hi > 90 && hi < 150);
    assert_int_equal(csv_range("k.csv", 4, &lo, &hi), 580);
    // The default gap limit refuses STYLu's 14-frame gap.
    write_text("py10.json",
               "{\"markers\": {\"STER\": \"STER\", \"XIPH\": \"XIPH\", \"C7\": \"T1\", \"T8\": \"T10\", "
               "\"AC\": \"CLAV_AC\", \"EL\": \"EPICl\", \"EM\": \"EPICm\", \"RS\": \"STYLr\", "
               "\"US\": \"STYLu\", \"MCP2\": \"INDEX\", \"MCP5\": \"LASTC\"}}");
    assert_int_equal(test_cli_run("angles models/data/pyomeca/markers_analogs.c3d --map $D/py10.json "
                                  "--out $D/t10.csv"),
                     2);
    assert_true(test_cli_stderr_has("Daphnee:STYLu (US): missing in frames 138..151 (14 frames)"));
    assert_true(csv_range("t10.csv", 1, &lo, &hi) < 0);
    assert_int_equal(test_cli_run("angles models/data/pyomeca/markers_analogs.c3d --out $D/x.csv"), 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(round_trip),
        cmocka_unit_test(gap_filling),
        cmocka_unit_test(through_map),
        cmocka_unit_test(pyomeca_cli),
    };
    return cmocka_run_group_tests(tests, test_cli_setup, test_dir_teardown);
}
