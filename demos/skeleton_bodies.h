// A skeleton's segments (and, for replays, a second translucent copy showing
// the recorded motion beside it, and props) as run bodies: shapes from the
// skeleton table, poses read from the ODE bodies.
#ifndef MSYN_SKELETON_BODIES_H
#define MSYN_SKELETON_BODIES_H

#include "run_bodies.h"
#include "simulation.h"
#include "skeleton.h"

/// How far (m, along +y) the recorded copy stands from the simulated skeleton.
#define SKELETON_GHOST_DY 0.8

/// Bodies: the n_bodies segments ("simulated"), with ghost a recorded copy
/// ("rec_<name>"), then the props; the first 3 curves are the flexion angles.
/// Segments r_upper_arm, r_forearm, r_hand take activation curves act_curve[0..2]
/// (curve indices, -1 none). 0 or an MSYN_E* code.
int skeleton_bodies_init(run_bodies *rb, const msyn_skeleton *sk, int ghost,
                         const msyn_gltf_body *props, int n_props, const char *const *curves,
                         int n_curves, const int act_curve[3]);
/// The segments' world poses now into pos (n_bodies x 3), quat (n_bodies x 4).
void skeleton_bodies_sample(const msyn_skeleton *sk, double *pos, double *quat);
/// One sample by posing sk (which it moves): every DOF from kin at time t_kin
/// (NULL: the reference pose), the n_flex driven DOF flex[] at q_sim (rad), and for the ghost
/// at q_rec; props_pos/quat the props' poses (or NULL: at the origin).
int skeleton_bodies_add_posed(run_bodies *rb, msyn_skeleton *sk, const msyn_signal *kin,
                              double t_kin, const int *flex, int n_flex, const double *q_sim,
                              const double *q_rec, double t_out, const double *props_pos,
                              const double *props_quat, const double *curves);

#endif
