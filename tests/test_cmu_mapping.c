// CMU 124_01 (baseball pitch) through the mapping: flexion vs the independent
// reference CSV (elbow >= 0.95 whole file, shoulder and wrist >= 0.9 over the
// first 3.2 s), continuity of the shoulder, joint centres of our ODE bodies vs
// the BVH's forward kinematics, resampling, and msyn bvh / msyn replay.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "cmu_mapping.h"
#include "csv_table.h"
#include "kinematic_drive.h"

#define BVH "models/data/cmu/124_01.bvh"
#define REF "models/data/cmu/124_01_flexion.csv"

static msyn_bvh bvh;
static msyn_mocap mocap;

static int setup(void **s)
{
    (void)s;
    char err[256];
    if (msyn_bvh_read(BVH, &bvh, err, sizeof err) ||
        msyn_mocap_init(&mocap, &bvh, &msyn_cmu_map, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    return 0;
}

static int teardown(void **s)
{
    (void)s;
    msyn_bvh_free(&bvh);
    return 0;
}

static double corr(const double *a, const double *b, int n)
{
    double ma = 0, mb = 0, sab = 0, saa = 0, sbb = 0;
    for (int i = 0; i < n; i++)
        ma += a[i] / n, mb += b[i] / n;
    for (int i = 0; i < n; i++)
        sab += (a[i] - ma) * (b[i] - mb), saa += (a[i] - ma) * (a[i] - ma),
            sbb += (b[i] - mb) * (b[i] - mb);
    return sab / sqrt(saa * sbb);
}

static void flexion_vs_reference(void **s)
{
    (void)s;
    msyn_table ref;
    char err[256];
    assert_int_equal(msyn_table_read(REF, 0, &ref, err, sizeof err), 0);
    int n = bvh.n_frames - 1;
    assert_int_equal(ref.n_rows, n);
    double *q = malloc(sizeof(double) * 32 * (size_t)n), *ours[3], *theirs[3];
    msyn_mocap_dofs(&mocap, 1, bvh.n_frames, q);
    msyn_skeleton *sk = msyn_skeleton_create_default(1.86, 72, 0, err, sizeof err);
    assert_non_null(sk);
    int dof[3], n32 = 0;
    for (int k = 0; k < 3; k++) {
        dof[k] = msyn_skeleton_find_dof(sk, msyn_skeleton_flexion_dofs[k]);
        ours[k] = malloc(sizeof(double) * (size_t)n), theirs[k] = malloc(sizeof(double) * (size_t)n);
    }
    double impl = 0, jump = 0;
    for (int i = 0; i < n; i++) {
        double r[3];
        msyn_mocap_reference_flexion(&mocap, i + 1, r);
        for (int k = 0; k < 3; k++) {
            ours[k][i] = q[32 * i + dof[k]] * 180 / M_PI;
            theirs[k][i] = ref.data[4 * i + 1 + k];
            double d = fabs(remainder(r[k] * 180 / M_PI - theirs[k][i], 360));
            impl = fmax(impl, d);
        }
        if (i > 0)
            jump = fmax(jump, fabs(ours[0][i] - ours[0][i - 1]));
        if (ref.data[4 * i] < 3.2)
            n32 = i + 1;
    }
    double c_all[3], c32[3];
    for (int k = 0; k < 3; k++)
        c_all[k] = corr(ours[k], theirs[k], n), c32[k] = corr(ours[k], theirs[k], n32);
    printf("correlation with 124_01_flexion.csv (whole file / first 3.2 s):\n"
           "  shoulder %.4f / %.4f, elbow %.4f / %.4f, wrist %.4f / %.4f\n"
           "max frame-to-frame shoulder flexion jump %.2f deg; the reference definitions\n"
           "re-implemented here match the CSV to %.4f deg\n",
           c_all[0], c32[0], c_all[1], c32[1], c_all[2], c32[2], jump, impl);
    assert_true(c_all[1] >= 0.95);
    assert_true(c32[0] >= 0.9 && c32[2] >= 0.9);
    assert_true(jump <= 20);
    assert_true(impl < 0.01);
    // Elbow flexion is the same included-angle definition: equal, not just correlated.
    for (int i = 0; i < n; i++)
        assert_true(fabs(ours[1][i] - theirs[1][i]) < 0.01);
    for (int k = 0; k < 3; k++)
        free(ours[k]), free(theirs[k]);
    free(q);
    msyn_skeleton_destroy(sk);
    msyn_table_free(&ref);
}

static void continuity(void **s)
{
    (void)s;
    int n = bvh.n_frames - 1;
    double *q = malloc(sizeof(double) * 32 * (size_t)n);
    msyn_mocap_dofs(&mocap, 1, bvh.n_frames, q);
    // Every DOF except the two shoulder angles that flip at the gimbal lock
    // (arm straight forward, t = 3.81 s, after release) moves < 30 deg a frame.
    char err[256];
    msyn_skeleton *sk = msyn_skeleton_create_default(1.86, 72, 0, err, sizeof err);
    int abd = msyn_skeleton_find_dof(sk, "r_shoulder_abduction"),
        rot = msyn_skeleton_find_dof(sk, "r_shoulder_internal_rotation");
    for (int d = 3; d < 32; d++) {
        double worst = 0;
        for (int i = 1; i < n; i++)
            worst = fmax(worst, fabs(q[32 * i + d] - q[32 * (i - 1) + d]));
        if (d != abd && d != rot && worst * 180 / M_PI > 30)
            fail_msg("%s jumps %.1f deg", sk->dof_name[d], worst * 180 / M_PI);
    }
    msyn_skeleton_destroy(sk);
    free(q);
}

// Our ODE bodies, posed by the mapped DOF, against the BVH joint positions.
static void joint_centres(void **s)
{
    (void)s;
    msyn_body_spec specs[MSYN_SKEL_BODIES];
    char err[256];
    assert_int_equal(msyn_skeleton_table(&mocap.dims, 72, specs, err, sizeof err), 0);
    msyn_skeleton_def def = msyn_default_skeleton_def();
    def.bodies = specs, def.n_bodies = MSYN_SKEL_BODIES;
    msyn_skeleton *sk = msyn_skeleton_create(&def, err, sizeof err);
    assert_non_null(sk);
    static const struct { const char *body; int distal, point; double abs_cm, rel_cm; int rel_to; } c[] = {
        // Exact chains: the pelvis and legs (absolute), the right arm relative to
        // its shoulder; limits for the parts the 32 DOF cannot follow exactly.
        {"pelvis", 0, MSYN_MAP_HIPS, 1, 1, -1},
        {"r_thigh", 0, MSYN_MAP_R_HIP, 1, 1, -1},
        {"r_shank", 0, MSYN_MAP_R_KNEE, 1, 1, -1},
        {"r_foot", 0, MSYN_MAP_R_ANKLE, 1, 1, -1},
        {"l_thigh", 0, MSYN_MAP_L_HIP, 1, 1, -1},
        {"l_shank", 0, MSYN_MAP_L_KNEE, 1, 1, -1},
        {"l_foot", 0, MSYN_MAP_L_ANKLE, 1, 1, -1},
        {"thorax", 0, MSYN_MAP_SPINE, 3, 3, -1},
        {"r_upper_arm", 0, MSYN_MAP_R_SHOULDER, 3.5, 3.5, -1},
        {"r_forearm", 0, MSYN_MAP_R_ELBOW, 3.5, 1, MSYN_MAP_R_SHOULDER},
        {"r_hand", 0, MSYN_MAP_R_WRIST, 3.5, 1, MSYN_MAP_R_SHOULDER},
        {"r_hand", 1, MSYN_MAP_R_HAND_TIP, 3.5, 1, MSYN_MAP_R_SHOULDER},
        {"l_upper_arm", 0, MSYN_MAP_L_SHOULDER, 3.5, 3.5, -1},
        {"l_forearm", 0, MSYN_MAP_L_ELBOW, 3.5, 1, MSYN_MAP_L_SHOULDER},
        {"l_hand", 0, MSYN_MAP_L_WRIST, 16, 16, -1},
        {"neck", 0, MSYN_MAP_NECK, 6, 6, -1},
        {"head", 0, MSYN_MAP_HEAD, 7, 7, -1},
        {"r_toes", 0, MSYN_MAP_R_TOE, 8, 8, -1},
        {"l_toes", 0, MSYN_MAP_L_TOE, 8, 8, -1},
    };
    enum { NC = sizeof c / sizeof c[0] };
    double worst[NC] = {0}, worst_rel[NC] = {0}, mean[NC] = {0};
    int nf = bvh.n_frames - 1;
    double *q = malloc(sizeof(double) * 32 * (size_t)nf);
    msyn_mocap_dofs(&mocap, 1, bvh.n_frames, q);
    for (int f = 0; f < nf; f++) {
        double pts[3 * MSYN_MAP_POINTS];
        msyn_mocap_points(&mocap, f + 1, pts);
        msyn_skeleton_set_pose(sk, q + 32 * f, NULL);
        double ours[NC][3];
        for (int i = 0; i < NC; i++) {
            int b = msyn_skeleton_find_body(sk, c[i].body);
            assert_true(b >= 0);
            if (c[i].distal)
                msyn_skeleton_distal_end(sk, b, ours[i]);
            else
                msyn_skeleton_joint_centre(sk, b, ours[i]);
        }
        for (int i = 0; i < NC; i++) {
            double e = 0, er = 0;
            // Relative: both displacements from the chain's base joint.
            int base = -1;
            for (int j = 0; j < NC; j++)
                if (c[i].rel_to >= 0 && c[j].point == c[i].rel_to)
                    base = j;
            for (int k = 0; k < 3; k++) {
                double d = ours[i][k] - pts[3 * c[i].point + k];
                e += d * d;
                double dr = base < 0 ? d : d - (ours[base][k] - pts[3 * c[base].point + k]);
                er += dr * dr;
            }
            worst[i] = fmax(worst[i], sqrt(e)), worst_rel[i] = fmax(worst_rel[i], sqrt(er));
            mean[i] += sqrt(e) / nf;
        }
    }
    printf("joint centres, ours vs BVH FK over %d frames (cm): mean / max absolute, max relative\n", nf);
    for (int i = 0; i < NC; i++) {
        printf("  %-12s %-12s %6.2f %6.2f %6.2f\n", msyn_map_point_names[c[i].point], c[i].body,
               100 * mean[i], 100 * worst[i], 100 * worst_rel[i]);
        assert_true(worst[i] * 100 <= c[i].abs_cm);
        assert_true(worst_rel[i] * 100 <= c[i].rel_cm);
    }
    free(q);
    msyn_skeleton_destroy(sk);
}

static void resampled(void **s)
{
    (void)s;
    msyn_trajectory tr;
    char err[256];
    assert_int_equal(msyn_mocap_trajectory(&mocap, 2.0, 4.0, 1000, &tr, err, sizeof err), 0);
    assert_int_equal(tr.n, 2001);
    assert_true(fabs(tr.dt - 0.001) < 1e-15 && fabs(tr.t0 - 2.0) < 1e-15);
    // At a frame time the sample equals the frame's DOF; qd matches a central difference.
    double qf[32];
    int f = 1 + 300; // t = 300 frames = 2.49999 s
    msyn_mocap_frame_dofs(&mocap, f, NULL, qf);
    double t = 300 * bvh.frame_time;
    int i = (int)lround((t - 2.0) / 0.001);
    for (int d = 0; d < 3; d++) // translations: no unwrapping ambiguity
        assert_true(fabs(tr.q[32 * i + d] - qf[d]) < 2e-3);
    for (int d = 3; d < 32; d++) {
        double num = (tr.q[32 * (i + 1) + d] - tr.q[32 * (i - 1) + d]) / 0.002;
        assert_true(fabs(num - tr.qd[32 * i + d]) < 0.05 + 0.01 * fabs(num));
    }
    msyn_trajectory_free(&tr);
    assert_int_equal(msyn_mocap_trajectory(&mocap, 4, 3, 1000, &tr, err, sizeof err), MSYN_EINVAL);
    assert_int_equal(msyn_mocap_trajectory(&mocap, 0, 99, 1000, &tr, err, sizeof err), MSYN_EINVAL);
}

static int exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

static void cli(void **s)
{
    (void)s;
    char dir[] = "/tmp/msyn_bvh_XXXXXX", out[512], bad[256], png[512];
    assert_non_null(mkdtemp(dir));
    snprintf(out, sizeof out, "%s/flex.csv", dir);
    char *a1[] = {"bvh", BVH, "--out", out, "--from", "1", "--to", "3", NULL};
    assert_int_equal(msyn_cmd_bvh(8, a1), MSYN_EXIT_OK);
    msyn_table t;
    char err[256];
    assert_int_equal(msyn_table_read(out, 0, &t, err, sizeof err), 0);
    assert_string_equal(t.names[0], "time_s");
    assert_string_equal(t.names[1], "shoulder_flexion_deg");
    assert_string_equal(t.names[2], "elbow_flexion_deg");
    assert_string_equal(t.names[3], "wrist_flexion_deg");
    assert_int_equal(t.n_rows, 241);
    msyn_table_free(&t);
    remove(out);
    // Malformed input: exit 2 and no output file.
    snprintf(bad, sizeof bad, "%s/bad.bvh", dir);
    FILE *fp = fopen(bad, "w");
    fprintf(fp, "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 3 Xrotation Yrotation Zrotation\n}\n"
                "MOTION\nFrames: 2\nFrame Time: 0.01\n1 2 3\n1 2\n");
    fclose(fp);
    char *a2[] = {"bvh", bad, "--out", out, NULL};
    assert_int_equal(msyn_cmd_bvh(4, a2), MSYN_EXIT_BAD_INPUT);
    assert_false(exists(out));
    // The five malformed cases of the issue, through the command: exit 2, no file.
    static const char *const cases[5] = {
        "MOTION\nFrames: 3\nFrame Time: 0.01\n1 2 3\n1 2 3\n",      // truncated motion
        "MOTION\nFrames: 1\nFrame Time: 0.01\n1 2 3 4\n",           // wrong channel count
        "MOTION\nFrames: 1\nFrame Time: 0.01\n1 2 x\n",             // non-numeric value
        "MOTION\nFrames: 1\nFrame Time: 0\n1 2 3\n",                // zero frame time
        NULL};                                                         // unknown rotation order
    for (int k = 0; k < 5; k++) {
        fp = fopen(bad, "w");
        fprintf(fp, "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 3 %s Yrotation Zrotation\n}\n%s",
                cases[k] ? "Xrotation" : "Qrotation",
                cases[k] ? cases[k] : "MOTION\nFrames: 1\nFrame Time: 0.01\n1 2 3\n");
        fclose(fp);
        char *ak[] = {"bvh", bad, "--out", out, NULL};
        assert_int_equal(msyn_cmd_bvh(4, ak), MSYN_EXIT_BAD_INPUT);
        assert_false(exists(out));
    }
    char *a3[] = {"bvh", BVH, NULL};
    assert_int_equal(msyn_cmd_bvh(2, a3), MSYN_EXIT_BAD_INPUT);
    char *a4[] = {"bvh", "--help", NULL};
    assert_int_equal(msyn_cmd_bvh(2, a4), MSYN_EXIT_OK);
    char *a5[] = {"bvh", BVH, "--out", out, "--from", "9", NULL};
    assert_int_equal(msyn_cmd_bvh(6, a5), MSYN_EXIT_BAD_INPUT);
    assert_false(exists(out));
    // Replay a short window.
    char rdir[256];
    snprintf(rdir, sizeof rdir, "%s/replay", dir);
    char *a6[] = {"replay", BVH, "--out", rdir, "--from", "3.0", "--to", "3.8", "--rate", "500",
                  "--frames", "4", NULL};
    assert_int_equal(msyn_cmd_replay(12, a6), MSYN_EXIT_OK);
    snprintf(png, sizeof png, "%s/contact_sheet.png", rdir);
    assert_true(exists(png));
    snprintf(out, sizeof out, "%s/joints.csv", rdir);
    assert_int_equal(msyn_table_read(out, 0, &t, err, sizeof err), 0);
    assert_int_equal(t.n_cols, 33);
    assert_int_equal(t.n_rows, 401);
    msyn_table_free(&t);
    char *a7[] = {"replay", bad, "--out", rdir, NULL};
    assert_int_equal(msyn_cmd_replay(4, a7), MSYN_EXIT_BAD_INPUT);
    remove(png), remove(out), rmdir(rdir), remove(bad), rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(flexion_vs_reference), cmocka_unit_test(continuity),
        cmocka_unit_test(joint_centres),        cmocka_unit_test(resampled),
        cmocka_unit_test(cli),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
