#include "bench_arm.h"
#include "errors.h"
#include "ode_world.h"

#include <math.h>

const double msyn_bench_mass[MSYN_BENCH_LINKS] = {2.0, 1.2, 0.45};
const double msyn_bench_length[MSYN_BENCH_LINKS] = {0.33, 0.27, 0.10};
const double msyn_bench_radius[MSYN_BENCH_LINKS] = {0.04, 0.035, 0.03};
const double msyn_bench_shoulder_height = 1.5;
static const double gravity = 9.81;
// Hinge stops from typical ranges of motion (deg): shoulder flexion -60..170,
// elbow 0..150, wrist -70..80 (ODE stops must lie within (-180, 180)).
const double msyn_bench_limit_deg[MSYN_BENCH_LINKS][2] = {{-60, 170}, {0, 150}, {-70, 80}};

int msyn_bench_arm_create(msyn_bench_arm *arm)
{
    arm->world = msyn_world_create(&arm->threading);
    if (!arm->world)
        return MSYN_ENOMEM;
    dWorldSetGravity(arm->world, 0, 0, -gravity);
    dBodyID parent = 0;
    double z = msyn_bench_shoulder_height;
    for (int i = 0; i < MSYN_BENCH_LINKS; i++) {
        dMass m;
        // Capsule along the link's z axis, cylinder length = joint-to-joint length.
        dMassSetCapsuleTotal(&m, msyn_bench_mass[i], 3, msyn_bench_radius[i], msyn_bench_length[i]);
        dBodyID b = dBodyCreate(arm->world);
        dBodySetMass(b, &m);
        dBodySetPosition(b, 0, 0, z - 0.5 * msyn_bench_length[i]);
        dJointID j = dJointCreateHinge(arm->world, 0);
        dJointAttach(j, b, parent);
        dJointSetHingeAnchor(j, 0, 0, z);
        dJointSetHingeAxis(j, 0, -1, 0);
        dJointSetHingeParam(j, dParamLoStop, msyn_bench_limit_deg[i][0] * M_PI / 180.0);
        dJointSetHingeParam(j, dParamHiStop, msyn_bench_limit_deg[i][1] * M_PI / 180.0);
        arm->body[i] = b;
        arm->joint[i] = j;
        parent = b;
        z -= msyn_bench_length[i];
    }
    return 0;
}

void msyn_bench_arm_destroy(msyn_bench_arm *arm)
{
    msyn_world_destroy(arm->world, arm->threading);
    arm->world = 0;
    arm->threading = 0;
}

void msyn_bench_arm_set_pose(msyn_bench_arm *arm, const double q[MSYN_BENCH_LINKS],
                             const double qd[MSYN_BENCH_LINKS])
{
    double p[3] = {0, 0, msyn_bench_shoulder_height}; // proximal joint of link i
    double v[3] = {0, 0, 0};                          // its velocity
    double th = 0, w = 0;
    for (int i = 0; i < MSYN_BENCH_LINKS; i++) {
        th += q[i];
        w += qd ? qd[i] : 0.0;
        // Rotation by th about (0,-1,0) takes (0,0,-1) to (sin th, 0, -cos th).
        double d[3] = {sin(th), 0, -cos(th)};
        double L = msyn_bench_length[i];
        // omega = w (0,-1,0); omega x (l d) = w l (cos th, 0, sin th) ... for d above
        double dv[3] = {w * cos(th), 0, w * sin(th)};
        dQuaternion quat = {cos(0.5 * th), 0, -sin(0.5 * th), 0};
        dBodySetQuaternion(arm->body[i], quat);
        dBodySetPosition(arm->body[i], p[0] + 0.5 * L * d[0], p[1], p[2] + 0.5 * L * d[2]);
        dBodySetLinearVel(arm->body[i], v[0] + 0.5 * L * dv[0], 0, v[2] + 0.5 * L * dv[2]);
        dBodySetAngularVel(arm->body[i], 0, -w, 0);
        for (int k = 0; k < 3; k++) {
            p[k] += L * d[k];
            v[k] += L * dv[k];
        }
    }
}

double msyn_bench_arm_energy(const msyn_bench_arm *arm)
{
    double e = 0;
    for (int i = 0; i < MSYN_BENCH_LINKS; i++) {
        dBodyID b = arm->body[i];
        dMass m;
        dBodyGetMass(b, &m);
        const dReal *v = dBodyGetLinearVel(b), *w = dBodyGetAngularVel(b), *R = dBodyGetRotation(b);
        const dReal *pos = dBodyGetPosition(b);
        // Body-frame angular velocity wb = R^T w; rotational energy 0.5 wb^T I wb.
        double wb[3];
        for (int r = 0; r < 3; r++)
            wb[r] = R[0 * 4 + r] * w[0] + R[1 * 4 + r] * w[1] + R[2 * 4 + r] * w[2];
        double rot = 0;
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++)
                rot += wb[r] * m.I[r * 4 + c] * wb[c];
        e += 0.5 * m.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + 0.5 * rot +
             m.mass * gravity * pos[2];
    }
    return e;
}
