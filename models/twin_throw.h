// Skeleton throws of the default character (models/skeleton_table.h) with the
// six default arm muscles' joint names (models/arm_muscles.h), and the
// recorded twin's own throw (models/twin.h) ready to be thrown and fitted
// (plugin/skel_throw.h).
#ifndef MSYN_TWIN_THROW_H
#define MSYN_TWIN_THROW_H

#include <stddef.h>

#include "export.h"
#include "skel_throw.h"

MSYN_BEGIN_DECLS

/// msyn_default_skel_throw_def with the default character's names: its right
/// shoulder, elbow and wrist flexion DOF, the arm muscles' joint names
/// (msyn_arm_dof_names), the ball in the right hand (r_hand). The skeleton and
/// the arrays are the caller's to set.
msyn_skel_throw_def msyn_character_skel_throw_def(void);

/// The recorded twin's throw (seed 1) with its hidden truth: P* (Thelen
/// curves, varying moment arms), W* (the rows of the six model muscles'
/// channels), C*, its kinematics, on the default character (1.86 m, 72 kg).
/// 0 or a negative code with a message.
int msyn_skel_throw_init_twin(msyn_skel_throw *s, char *err, size_t err_len);

MSYN_END_DECLS

#endif
