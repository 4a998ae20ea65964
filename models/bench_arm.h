// The bench arm: three capsule links (upper arm, forearm, hand) on hinges about
// one horizontal axis, the shoulder fixed in the world at 1.5 m. World z is up,
// the arm hangs straight down at zero angles, and a positive hinge angle is
// flexion (the distal link swings forward, +x). Hinge axes are (0, -1, 0).
#ifndef MSYN_BENCH_ARM_H
#define MSYN_BENCH_ARM_H

#include <ode/ode.h>

#include "export.h"

MSYN_BEGIN_DECLS

enum { MSYN_BENCH_LINKS = 3 };

/// Link masses (kg), lengths and capsule radii (m), shoulder height (m).
extern const double msyn_bench_mass[MSYN_BENCH_LINKS];
extern const double msyn_bench_length[MSYN_BENCH_LINKS];
extern const double msyn_bench_radius[MSYN_BENCH_LINKS];
extern const double msyn_bench_shoulder_height;
/// Hinge stops (deg), low and high, per joint.
extern const double msyn_bench_limit_deg[MSYN_BENCH_LINKS][2];

/// A bench arm in its own ODE world (owned by this struct, with its own step
/// threading implementation: arms can be stepped on different threads at once).
typedef struct msyn_bench_arm {
    dWorldID world;
    dThreadingImplementationID threading; ///< the world's (see ode_world.h)
    dBodyID body[MSYN_BENCH_LINKS];   ///< upper arm, forearm, hand
    dJointID joint[MSYN_BENCH_LINKS]; ///< shoulder, elbow, wrist hinges
} msyn_bench_arm;

/// Build the arm hanging at rest (its world from msyn_world_create); 0 or MSYN_ENOMEM.
int msyn_bench_arm_create(msyn_bench_arm *arm);
/// Destroy the world and its bodies (msyn_world_destroy).
void msyn_bench_arm_destroy(msyn_bench_arm *arm);
/// Place the links at hinge angles q (rad) and rates qd (rad/s, NULL for zero).
void msyn_bench_arm_set_pose(msyn_bench_arm *arm, const double q[MSYN_BENCH_LINKS],
                             const double qd[MSYN_BENCH_LINKS]);
/// Kinetic plus gravitational potential energy (J), potential zero at z = 0.
double msyn_bench_arm_energy(const msyn_bench_arm *arm);

MSYN_END_DECLS

#endif
