// Kinematic driving: with the right arm muscle-driven and swinging and the
// trunk rotating, every kinematic DOF (ODE kinematic bodies and the servoed
// hinges inside the arm) tracks its target within 0.5 deg RMS; a dynamic root
// falls; snapshots replay bit for bit.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "arm_muscles.h"
#include "kinematic_drive.h"
#include "muscle_layer.h"
#include "skeleton_table.h"
#include "snapshot.h"

typedef struct rig {
    msyn_skeleton *sk;
    msyn_model *model;
    msyn_state *state;
} rig;

static void rig_make(rig *r)
{
    char err[256];
    r->sk = msyn_skeleton_create_default(1.86, 72, 0, err, sizeof err);
    assert_non_null(r->sk);
    assert_int_equal(msyn_skeleton_set_all_kinematic_except(r->sk, msyn_skeleton_flexion_dofs), 0);
    dJointID j[3];
    for (int k = 0; k < 3; k++)
        j[k] = msyn_skeleton_hinge(r->sk, msyn_skeleton_flexion_dofs[k]);
    msyn_muscle_def defs[MSYN_ARM_MUSCLES];
    msyn_arm_muscle_defaults(defs, j);
    msyn_model_def md = msyn_default_model_def();
    md.muscles = defs, md.n_muscles = MSYN_ARM_MUSCLES;
    r->model = msyn_model_create(&md, err, sizeof err);
    assert_non_null(r->model);
    r->state = msyn_state_create(r->model);
    assert_non_null(r->state);
}

static void rig_free(rig *r)
{
    msyn_state_destroy(r->state);
    msyn_model_destroy(r->model);
    msyn_skeleton_destroy(r->sk);
}

// Targets at time t: pelvis yawing and swaying, trunk rotating and bending,
// the arm's kinematic DOF (abduction, humeral rotation, pronation, deviation) moving.
static void targets(const msyn_skeleton *sk, double t, double *q, double *qd)
{
    memset(q, 0, sizeof(double) * 32), memset(qd, 0, sizeof(double) * 32);
    static const struct { const char *dof; double amp, hz, off; } w[] = {
        {"root_yaw", 0.5, 0.8, 0}, {"root_tx", 0.2, 0.5, 0},
        {"lumbar_flexion", 0.3, 0.6, 0.1}, {"thoracic_axial_rotation", 0.6, 1.0, 0},
        {"r_shoulder_abduction", 0.3, 1.0, 0.3}, {"r_shoulder_internal_rotation", 0.3, 1.5, 0},
        {"r_elbow_pronation", 0.8, 2.0, 0.5}, {"r_wrist_radial_deviation", 0.3, 1.0, 0},
        {"l_shoulder_flexion", 0.7, 1.2, 0.2}, {"r_knee_flexion", 0.4, 0.7, 0.4},
    };
    for (size_t i = 0; i < sizeof w / sizeof w[0]; i++) {
        int d = msyn_skeleton_find_dof(sk, w[i].dof);
        assert_true(d >= 0);
        double om = 2 * M_PI * w[i].hz;
        q[d] = w[i].off + w[i].amp * sin(om * t);
        qd[d] = w[i].amp * om * cos(om * t);
    }
    q[2] = sk->spec[0].joint_pos[2];
}

static void tracking(void **s)
{
    (void)s;
    rig r;
    rig_make(&r);
    msyn_skeleton *sk = r.sk;
    const double dt = 0.001;
    double se_kin = 0, se_servo = 0, worst = 0, lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
    long n_kin = 0, n_servo = 0;
    int flex[3];
    for (int k = 0; k < 3; k++)
        flex[k] = msyn_skeleton_find_dof(sk, msyn_skeleton_flexion_dofs[k]);
    char err[256];
    for (int i = 0; i < 3000; i++) {
        double t = i * dt, q[32], qd[32];
        targets(sk, t, q, qd);
        msyn_skeleton_set_targets(sk, q, qd);
        // Muscles: anterior deltoid, biceps, then the antagonists, in bursts.
        double u[MSYN_ARM_MUSCLES] = {0};
        int phase = (int)(t / 0.5) % 2;
        u[phase ? 1 : 0] = 0.05, u[phase ? 3 : 2] = 0.1, u[phase ? 5 : 4] = 0.05;
        msyn_set_excitations(r.state, u);
        msyn_skeleton_drive(sk, dt);
        // After drive the kinematic bodies sit at q(t) and the servoed DOF are
        // where the previous step took them: compare both with q(t).
        for (int d = 3; d < 32; d++) {
            if (!sk->kinematic[d])
                continue;
            double e = remainder(msyn_skeleton_dof(sk, d) - q[d], 2 * M_PI);
            int servo = d >= 6 && !sk->node_kin[0] ? 0 : 0;
            (void)servo;
            // Servoed: the DOF's own hinge child is a dynamic body.
            int is_servo = 0;
            for (int nd = 0; nd < sk->n_nodes; nd++)
                if (sk->node_dof[nd] == d && !sk->node_kin[nd])
                    is_servo = 1;
            if (i > 0) {
                if (is_servo)
                    se_servo += e * e, n_servo++;
                else
                    se_kin += e * e, n_kin++;
                worst = fmax(worst, fabs(e));
            }
        }
        assert_int_equal(msyn_apply(r.model, r.state, dt), 0);
        dWorldStep(sk->world, dt);
        for (int k = 0; k < 3; k++) {
            double v = msyn_skeleton_dof(sk, flex[k]);
            lo[k] = fmin(lo[k], v), hi[k] = fmax(hi[k], v);
        }
    }
    (void)err;
    double rms_kin = sqrt(se_kin / n_kin) * 180 / M_PI, rms_servo = sqrt(se_servo / n_servo) * 180 / M_PI;
    printf("kinematic tracking RMS: kinematic bodies %.3g deg (%ld samples), servoed arm DOF "
           "%.3g deg (%ld), worst %.3g deg\n",
           rms_kin, n_kin, rms_servo, n_servo, worst * 180 / M_PI);
    printf("muscle-driven flexion ranges (deg): shoulder %.1f..%.1f elbow %.1f..%.1f wrist %.1f..%.1f\n",
           lo[0] * 180 / M_PI, hi[0] * 180 / M_PI, lo[1] * 180 / M_PI, hi[1] * 180 / M_PI,
           lo[2] * 180 / M_PI, hi[2] * 180 / M_PI);
    assert_true(n_servo > 0 && n_kin > 0);
    assert_true(rms_kin <= 0.5 && rms_servo <= 0.5);
    // The arm really moved under its muscles.
    for (int k = 0; k < 2; k++)
        assert_true(hi[k] - lo[k] > 10 * M_PI / 180);
    rig_free(&r);
}

static void dynamic_root_falls(void **s)
{
    (void)s;
    char err[256];
    msyn_skeleton *sk = msyn_skeleton_create_default(1.86, 72, 0, err, sizeof err);
    assert_non_null(sk);
    assert_int_equal(msyn_skeleton_set_all_kinematic_except(sk, (const char *const[]){"root_tz", NULL}), 0);
    for (int d = 0; d < 6; d++)
        assert_int_equal(sk->kinematic[d], 0); // the root's six go together
    double q[32] = {0};
    q[2] = sk->spec[0].joint_pos[2];
    msyn_skeleton_set_targets(sk, q, NULL);
    double z0 = msyn_skeleton_dof(sk, 2);
    for (int i = 0; i < 300; i++)
        assert_int_equal(msyn_skeleton_step(sk, 0.001, err, sizeof err), 0);
    double z1 = msyn_skeleton_dof(sk, 2), fall = 0.5 * 9.81 * 0.3 * 0.3;
    assert_true(fabs((z0 - z1) - fall) < 0.02 * fall);
    // Whole body rigid in its (servoed) pose: a hinge still reads its target.
    assert_true(fabs(msyn_skeleton_dof(sk, msyn_skeleton_find_dof(sk, "r_knee_flexion"))) < 1e-3);
    assert_int_equal(msyn_skeleton_set_kinematic(sk, 0, 1), 0);
    assert_int_equal(msyn_skeleton_set_kinematic(sk, 99, 1), MSYN_EINVAL);
    msyn_skeleton_destroy(sk);
}

static void snapshot_replays(void **s)
{
    (void)s;
    rig r;
    rig_make(&r);
    msyn_snapshot *snap = msyn_snapshot_create(r.sk->node_body, r.sk->n_nodes, r.model);
    assert_non_null(snap);
    double qa[3], qb[3];
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 0)
            msyn_snapshot_save(snap, r.state);
        else
            msyn_snapshot_restore(snap, r.state);
        for (int i = 0; i < 400; i++) {
            double q[32], qd[32], u[MSYN_ARM_MUSCLES] = {0.3, 0, 0.9, 0, 0.2, 0};
            targets(r.sk, i * 0.001, q, qd);
            msyn_skeleton_set_targets(r.sk, q, qd);
            msyn_set_excitations(r.state, u);
            msyn_skeleton_drive(r.sk, 0.001);
            assert_int_equal(msyn_apply(r.model, r.state, 0.001), 0);
            dWorldStep(r.sk->world, 0.001);
        }
        for (int k = 0; k < 3; k++)
            (pass ? qb : qa)[k] =
                msyn_skeleton_dof(r.sk, msyn_skeleton_find_dof(r.sk, msyn_skeleton_flexion_dofs[k]));
    }
    for (int k = 0; k < 3; k++)
        assert_true(qa[k] == qb[k]);
    msyn_snapshot_destroy(snap);
    rig_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(tracking),
        cmocka_unit_test(dynamic_root_falls),
        cmocka_unit_test(snapshot_replays),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
