// Kinematic driving of skeleton DOF: any DOF follows a prescribed q(t), qdot(t).
// A body whose every DOF up to the root is kinematic is an ODE kinematic body
// (dBodySetKinematic): each step its pose and velocity are set from the targets
// by forward kinematics, so it tracks exactly and costs nearly nothing in the
// solver. A kinematic DOF inside a dynamic chain (e.g. shoulder abduction and
// rotation around the muscle-driven flexion hinge) is a hinge motor with
// velocity qdot* + k (q* - q), k = 1/dt by default (dead-beat: the solver meets
// the target at the end of the step; with the default unbounded servo_fmax the
// motor is an equality row, which ODE solves faster than a bounded one).
// The root's six DOF are kinematic together. Kinematic bodies not jointed to a
// dynamic one are disabled in ODE (skipped by dWorldStep); with lazy_kinematic
// drive even skips posing them (msyn_skeleton_sync does it on demand).
//
// Each step: set targets for time t; msyn_skeleton_drive(sk, dt); add muscle
// torques (msyn_apply); msyn_skeleton_world_step -- or msyn_skeleton_step for the last two.
#ifndef MSYN_KINEMATIC_DRIVE_H
#define MSYN_KINEMATIC_DRIVE_H

#include "export.h"
#include "skeleton.h"

MSYN_BEGIN_DECLS

/// Mark DOF d kinematic (on != 0) or dynamic; a root DOF marks all six. 0 or MSYN_EINVAL.
int msyn_skeleton_set_kinematic(msyn_skeleton *sk, int d, int on);
/// Mark every DOF kinematic except the named ones (a NULL-terminated list, or NULL
/// for none); 0 or MSYN_EINVAL for an unknown name.
int msyn_skeleton_set_all_kinematic_except(msyn_skeleton *sk, const char *const *dynamic_dofs);
/// Target of DOF d: value (rad or m) and rate.
void msyn_skeleton_set_target(msyn_skeleton *sk, int d, double q, double qd);
/// Targets of all n_dof DOF (qd may be NULL for zero rates).
void msyn_skeleton_set_targets(msyn_skeleton *sk, const double *q, const double *qd);
/// Before dWorldStep: pose the kinematic bodies, set the servo motors for dt.
void msyn_skeleton_drive(msyn_skeleton *sk, double dt);
/// Pose every kinematic body at the current targets (needed before reading them
/// when the skeleton was built with lazy_kinematic).
void msyn_skeleton_sync(msyn_skeleton *sk);
/// drive + msyn_skeleton_world_step (the skeleton's stepper); MSYN_EDIVERGED with a
/// message naming the body if a state goes non-finite.
int msyn_skeleton_step(msyn_skeleton *sk, double dt, char *err, size_t err_len);

MSYN_END_DECLS

#endif
