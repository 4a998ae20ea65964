// The 21-body skeleton: counts (21 bodies, 17 joints, 32 DOF), total mass,
// linear scaling with stature, zero angles = reference pose, flexion signs,
// forward kinematics vs ODE hinge angles, muscle binding, validation.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "arm_muscles.h"
#include "kinematic_drive.h"
#include "muscle_layer.h"
#include "skeleton_table.h"

static void counts_and_mass(void **s)
{
    (void)s;
    const double cases[3][2] = {{1.86, 72}, {1.60, 55}, {2.0, 110}};
    for (int c = 0; c < 3; c++) {
        char err[256];
        msyn_skeleton *sk = msyn_skeleton_create_default(cases[c][0], cases[c][1], 0, err, sizeof err);
        assert_non_null(sk);
        assert_int_equal(sk->n_bodies, 21);
        assert_int_equal(sk->n_joints, 17);
        assert_int_equal(sk->n_dof, 32);
        assert_int_equal(sk->n_dof - 3, 29); // non-muscle DOF
        // 17 joints with DOF (the free root counted) + 4 welds = 20 parent links.
        int welds = 0, hinges = 0;
        for (int b = 0; b < 21; b++) {
            welds += sk->spec[b].joint == MSYN_JOINT_FIXED;
            hinges += sk->spec[b].joint == MSYN_JOINT_HINGES ? sk->spec[b].n_hinges : 0;
        }
        assert_int_equal(welds, 4);
        assert_int_equal(hinges, 26);
        double m = msyn_skeleton_total_mass(sk);
        assert_true(fabs(m - cases[c][1]) / cases[c][1] < 1e-3);
        assert_true(fabs(m - cases[c][1]) < 1e-9); // exact by construction
        // Stature: vertex height in the reference pose.
        double top[3];
        msyn_skeleton_distal_end(sk, msyn_skeleton_find_body(sk, "head"), top);
        assert_true(fabs(top[2] - cases[c][0]) < 1e-9);
        msyn_skeleton_destroy(sk);
    }
    double f = 0;
    for (int b = 0; b < MSYN_SKEL_BODIES; b++)
        f += msyn_skeleton_mass_fraction[b];
    assert_true(fabs(f - 1) < 1e-12);
}

static void linear_in_stature(void **s)
{
    (void)s;
    msyn_skeleton_dims a = msyn_skeleton_dims_dumas(1.86), b = msyn_skeleton_dims_dumas(0.93);
    const double *pa = &a.ankle_height, *pb = &b.ankle_height;
    for (size_t i = 0; i < sizeof a / sizeof(double); i++)
        assert_true(fabs(pa[i] - 2 * pb[i]) < 1e-12);
    msyn_body_spec ta[MSYN_SKEL_BODIES], tb[MSYN_SKEL_BODIES];
    char err[256];
    assert_int_equal(msyn_skeleton_table(&a, 72, ta, err, sizeof err), 0);
    assert_int_equal(msyn_skeleton_table(&b, 72, tb, err, sizeof err), 0);
    for (int i = 0; i < MSYN_SKEL_BODIES; i++) {
        for (int k = 0; k < 3; k++) {
            assert_true(fabs(ta[i].seg[k] - 2 * tb[i].seg[k]) < 1e-12);
            assert_true(fabs(ta[i].joint_pos[k] - 2 * tb[i].joint_pos[k]) < 1e-12);
            // Same mass, doubled lengths: inertia x4.
            assert_true(fabs(ta[i].inertia[k] - 4 * tb[i].inertia[k]) < 1e-12 * (1 + ta[i].inertia[k]));
        }
        assert_true(fabs(ta[i].mass - tb[i].mass) < 1e-12);
    }
    // Dumas 2007 male lengths at their sample's 1.789 m sole-to-vertex.
    msyn_skeleton_dims d = msyn_skeleton_dims_dumas(1.789);
    assert_true(fabs(d.thigh[0] - 0.432) < 1e-9 && fabs(d.upper_arm[1] - 0.271) < 1e-9);
}

static msyn_skeleton *make(void)
{
    char err[256];
    msyn_skeleton *sk = msyn_skeleton_create_default(1.86, 72, 0, err, sizeof err);
    assert_non_null(sk);
    return sk;
}

static void reference_pose_and_signs(void **s)
{
    (void)s;
    msyn_skeleton *sk = make();
    for (int d = 0; d < sk->n_dof; d++) {
        double v = msyn_skeleton_dof(sk, d);
        if (d == 2)
            v -= sk->spec[0].joint_pos[2];
        assert_true(fabs(v) < 1e-12);
    }
    for (int k = 0; k < 3; k++) {
        dJointID j = msyn_skeleton_hinge(sk, msyn_skeleton_flexion_dofs[k]);
        assert_non_null(j);
        assert_int_equal(dJointGetType(j), dJointTypeHinge);
    }
    // +30 deg of each flexion moves the distal joint forward (+x) and up.
    const char *dist[3] = {"r_forearm", "r_hand", "r_hand"};
    for (int k = 0; k < 3; k++) {
        double q[32] = {0}, before[3], after[3];
        q[2] = sk->spec[0].joint_pos[2];
        int b = msyn_skeleton_find_body(sk, dist[k]);
        msyn_skeleton_set_pose(sk, q, NULL);
        if (k < 2)
            msyn_skeleton_joint_centre(sk, b, before);
        else
            msyn_skeleton_distal_end(sk, b, before);
        q[msyn_skeleton_find_dof(sk, msyn_skeleton_flexion_dofs[k])] = 30 * M_PI / 180;
        msyn_skeleton_set_pose(sk, q, NULL);
        if (k < 2)
            msyn_skeleton_joint_centre(sk, b, after);
        else
            msyn_skeleton_distal_end(sk, b, after);
        assert_true(after[0] > before[0] + 0.01);
        assert_true(after[2] > before[2]);
        assert_true(fabs(msyn_skeleton_dof(sk, msyn_skeleton_find_dof(sk, msyn_skeleton_flexion_dofs[k])) -
                         30 * M_PI / 180) < 1e-9);
    }
    // Knee flexion moves the ankle backward, hip flexion the knee forward.
    double q[32] = {0}, p[3];
    q[2] = sk->spec[0].joint_pos[2];
    q[msyn_skeleton_find_dof(sk, "r_knee_flexion")] = 0.5;
    q[msyn_skeleton_find_dof(sk, "l_hip_flexion")] = 0.5;
    msyn_skeleton_set_pose(sk, q, NULL);
    msyn_skeleton_joint_centre(sk, msyn_skeleton_find_body(sk, "r_foot"), p);
    assert_true(p[0] < -0.1);
    msyn_skeleton_joint_centre(sk, msyn_skeleton_find_body(sk, "l_shank"), p);
    assert_true(p[0] > 0.1);
    msyn_skeleton_destroy(sk);
}

// FK of set_pose agrees with ODE's own hinge angles for arbitrary poses.
static void fk_matches_hinges(void **s)
{
    (void)s;
    msyn_skeleton *sk = make();
    unsigned seed = 7;
    for (int trial = 0; trial < 20; trial++) {
        double q[32], qb[32];
        for (int d = 0; d < 32; d++) {
            seed = seed * 1103515245u + 12345u;
            q[d] = ((seed >> 8) % 2001 / 1000.0 - 1.0) * (d < 3 ? 0.5 : 1.2);
        }
        q[4] *= 0.8; // root pitch away from gimbal lock
        msyn_skeleton_set_pose(sk, q, NULL);
        for (int d = 0; d < 32; d++) {
            sk->q_target[d] = q[d]; // unwrap reference for the root angles
            qb[d] = msyn_skeleton_dof(sk, d);
            assert_true(fabs(remainder(qb[d] - q[d], 2 * M_PI)) < 1e-9);
        }
        // Welds hold: the clavicle moves rigidly with the thorax.
        double a[3], b[3];
        msyn_skeleton_joint_centre(sk, msyn_skeleton_find_body(sk, "r_upper_arm"), a);
        msyn_skeleton_distal_end(sk, msyn_skeleton_find_body(sk, "r_clavicle"), b);
        for (int k = 0; k < 3; k++)
            assert_true(fabs(a[k] - b[k]) < 1e-9);
    }
    msyn_skeleton_destroy(sk);
}

static void muscles_bind(void **s)
{
    (void)s;
    msyn_skeleton *sk = make();
    dJointID j[3];
    for (int k = 0; k < 3; k++)
        j[k] = msyn_skeleton_hinge(sk, msyn_skeleton_flexion_dofs[k]);
    msyn_muscle_def defs[MSYN_ARM_MUSCLES];
    msyn_arm_muscle_defaults(defs, j);
    msyn_model_def md = msyn_default_model_def();
    md.muscles = defs, md.n_muscles = MSYN_ARM_MUSCLES;
    char err[256];
    msyn_model *m = msyn_model_create(&md, err, sizeof err);
    assert_non_null(m);
    msyn_model_destroy(m);
    // Joint limits on the flexion hinges.
    assert_true(dJointGetHingeParam(j[1], dParamHiStop) > 2.5);
    msyn_skeleton_destroy(sk);
}

static void validation(void **s)
{
    (void)s;
    char err[256];
    assert_null(msyn_skeleton_create_default(1.86, -1, 0, err, sizeof err));
    assert_non_null(strstr(err, "mass"));
    assert_null(msyn_skeleton_create_default(9, 72, 0, err, sizeof err));
    assert_non_null(strstr(err, "stature"));
    msyn_body_spec t[MSYN_SKEL_BODIES];
    msyn_skeleton_dims d = msyn_skeleton_dims_dumas(1.86);
    assert_int_equal(msyn_skeleton_table(&d, 72, t, err, sizeof err), 0);
    msyn_skeleton_def def = msyn_default_skeleton_def();
    def.bodies = t, def.n_bodies = MSYN_SKEL_BODIES;
    t[7].parent = 9;
    assert_null(msyn_skeleton_create(&def, err, sizeof err));
    assert_non_null(strstr(err, "r_forearm"));
    t[7].parent = 6;
    t[7].lo[0] = 0.1;
    assert_null(msyn_skeleton_create(&def, err, sizeof err));
    assert_non_null(strstr(err, "lo < 0 < hi"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(counts_and_mass),        cmocka_unit_test(linear_in_stature),
        cmocka_unit_test(reference_pose_and_signs), cmocka_unit_test(fk_matches_hinges),
        cmocka_unit_test(muscles_bind),           cmocka_unit_test(validation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
