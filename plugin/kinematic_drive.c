#include "kinematic_drive.h"

#include <math.h>
#include <string.h>

static void refresh(msyn_skeleton *sk)
{
    for (int oi = 0; oi < sk->n_nodes; oi++) {
        int i = sk->node_order[oi], p = sk->node_parent[i], d = sk->node_dof[i];
        int kin;
        if (p < 0)
            kin = sk->kinematic[0];
        else
            kin = sk->node_kin[p] && (d < 0 || sk->kinematic[d]);
        sk->node_kin[i] = kin;
        if (kin)
            dBodySetKinematic(sk->node_body[i]);
        else
            dBodySetDynamic(sk->node_body[i]);
    }
    // A joint between two kinematic bodies constrains nothing; disabled, the
    // solver skips it (enabled, ODE still builds rows for it: ~6 us per step here).
    for (int i = 0; i < sk->n_nodes; i++) {
        int p = sk->node_parent[i];
        if (p < 0)
            continue;
        int both = sk->node_kin[i] && sk->node_kin[p];
        dJointID j = sk->node_dof[i] >= 0 ? sk->dof_joint[sk->node_dof[i]]
                                          : sk->weld[sk->node_segment[i]];
        if (both)
            dJointDisable(j);
        else
            dJointEnable(j);
    }
    // Kinematic bodies not jointed to a dynamic one are disabled: dWorldStep then
    // skips them entirely (drive places them each step). Those next to a dynamic
    // body stay enabled so the solver sees their velocity.
    for (int i = 0; i < sk->n_nodes; i++)
        if (!sk->node_kin[i])
            dBodyEnable(sk->node_body[i]);
    for (int i = 0; i < sk->n_nodes; i++) {
        sk->node_boundary[i] = 0;
        if (!sk->node_kin[i])
            continue;
        int near = 0, p = sk->node_parent[i];
        if (p >= 0 && !sk->node_kin[p])
            near = 1;
        for (int c = 0; c < sk->n_nodes && !near; c++)
            if (sk->node_parent[c] == i && !sk->node_kin[c])
                near = 1;
        sk->node_boundary[i] = near;
        if (near)
            dBodyEnable(sk->node_body[i]);
        else
            dBodyDisable(sk->node_body[i]);
    }
    // Mark the kinematic ancestors of boundary bodies (lazy drive computes their FK).
    for (int i = 0; i < sk->n_nodes; i++)
        if (sk->node_boundary[i] == 1)
            for (int p = sk->node_parent[i]; p >= 0; p = sk->node_parent[p])
                if (!sk->node_boundary[p])
                    sk->node_boundary[p] = 2;
    for (int d = MSYN_SK_ROOT_DOF; d < sk->n_dof; d++) {
        dJointID j = sk->dof_joint[d];
        int servo = sk->kinematic[d];
        // Find this DOF's limits in its segment row.
        int b = sk->dof_body[d], first = d;
        while (first > MSYN_SK_ROOT_DOF && sk->dof_body[first - 1] == b)
            first--;
        const msyn_body_spec *s = &sk->spec[b];
        // Servoed DOF follow the data; stops would fight the motor.
        dJointSetHingeParam(j, dParamLoStop, servo ? -dInfinity : s->lo[d - first]);
        dJointSetHingeParam(j, dParamHiStop, servo ? dInfinity : s->hi[d - first]);
        dJointSetHingeParam(j, dParamFMax, servo ? sk->servo_fmax : 0);
        dJointSetHingeParam(j, dParamVel, 0);
    }
}

int msyn_skeleton_set_kinematic(msyn_skeleton *sk, int d, int on)
{
    if (d < 0 || d >= sk->n_dof)
        return MSYN_EINVAL;
    if (d < MSYN_SK_ROOT_DOF)
        for (int k = 0; k < MSYN_SK_ROOT_DOF; k++)
            sk->kinematic[k] = on != 0;
    else
        sk->kinematic[d] = on != 0;
    refresh(sk);
    return 0;
}

int msyn_skeleton_set_all_kinematic_except(msyn_skeleton *sk, const char *const *dyn)
{
    for (int d = 0; d < sk->n_dof; d++)
        sk->kinematic[d] = 1;
    for (int i = 0; dyn && dyn[i]; i++) {
        int d = msyn_skeleton_find_dof(sk, dyn[i]);
        if (d < 0)
            return MSYN_EINVAL;
        if (d < MSYN_SK_ROOT_DOF)
            for (int k = 0; k < MSYN_SK_ROOT_DOF; k++)
                sk->kinematic[k] = 0;
        else
            sk->kinematic[d] = 0;
    }
    refresh(sk);
    return 0;
}

void msyn_skeleton_set_target(msyn_skeleton *sk, int d, double q, double qd)
{
    sk->q_target[d] = q;
    sk->qd_target[d] = qd;
}

void msyn_skeleton_set_targets(msyn_skeleton *sk, const double *q, const double *qd)
{
    memcpy(sk->q_target, q, sizeof(double) * (size_t)sk->n_dof);
    if (qd)
        memcpy(sk->qd_target, qd, sizeof(double) * (size_t)sk->n_dof);
    else
        memset(sk->qd_target, 0, sizeof(double) * (size_t)sk->n_dof);
}

// A dynamic hinge that would pass a stop within dt at its present rate gets a
// motor that brings it exactly to the stop at the step's end (an equality row
// for this step); otherwise its motor is off.
static void stop_ahead(dJointID h, double dt)
{
    double q = dJointGetHingeAngle(h), ahead = q + dJointGetHingeAngleRate(h) * dt;
    double lo = dJointGetHingeParam(h, dParamLoStop), hi = dJointGetHingeParam(h, dParamHiStop);
    double stop = ahead < lo ? lo : ahead > hi ? hi : NAN;
    if (isnan(stop) || q < lo || q > hi) { // past a stop already: ODE's stop row acts
        dJointSetHingeParam(h, dParamFMax, 0.0);
        return;
    }
    dJointSetHingeParam(h, dParamVel, (stop - q) / dt);
    dJointSetHingeParam(h, dParamFMax, dInfinity);
}

void msyn_skeleton_drive(msyn_skeleton *sk, double dt)
{
    msyn_skeleton_place_kinematic(sk, sk->q_target, sk->qd_target, sk->lazy_kinematic);
    double k = sk->servo_gain > 0 ? sk->servo_gain : 1.0 / dt;
    for (int oi = 0; oi < sk->n_nodes; oi++) {
        int i = sk->node_order[oi], d = sk->node_dof[i];
        if (d < 0 || sk->node_kin[i])
            continue;
        dJointID h = sk->dof_joint[d];
        if (!sk->kinematic[d]) {
            if (sk->predictive_stops)
                stop_ahead(h, dt);
            continue;
        }
        double e = remainder(sk->q_target[d] - dJointGetHingeAngle(h), 2 * M_PI);
        dJointSetHingeParam(h, dParamVel, sk->qd_target[d] + k * e);
    }
}

int msyn_skeleton_step(msyn_skeleton *sk, double dt, char *err, size_t n)
{
    msyn_skeleton_drive(sk, dt);
    msyn_skeleton_world_step(sk, dt);
    for (int i = 0; i < sk->n_nodes; i++) {
        if (sk->node_kin[i])
            continue;
        const dReal *p = dBodyGetPosition(sk->node_body[i]), *w = dBodyGetAngularVel(sk->node_body[i]);
        if (!isfinite(p[0] + p[1] + p[2] + w[0] + w[1] + w[2]))
            return msyn_fail(err, n, MSYN_EDIVERGED, "skeleton: body %s (node %d) diverged",
                             sk->spec[sk->node_segment[i]].name, i);
    }
    return 0;
}

void msyn_skeleton_sync(msyn_skeleton *sk)
{
    msyn_skeleton_place_kinematic(sk, sk->q_target, sk->qd_target, 0);
}
