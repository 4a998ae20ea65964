// The six default arm muscles of the design (MoBL-ARMS 4.1, Saul et al. 2015,
// from Holzbaur et al. 2005; moment arms typical published values; + flexes).
#ifndef MSYN_ARM_MUSCLES_H
#define MSYN_ARM_MUSCLES_H

#include "export.h"
#include "muscle_layer.h"
#include "param_file.h"

MSYN_BEGIN_DECLS

enum { MSYN_ARM_MUSCLES = 6, MSYN_ARM_DOFS = 3 };

/// Names of the three muscle-driven DOF: shoulder, elbow, wrist flexion.
extern const char *const msyn_arm_dof_names[MSYN_ARM_DOFS];
/// Short DOF names used in reports: "shoulder", "elbow", "wrist".
extern const char *const msyn_arm_dof_short[MSYN_ARM_DOFS];
/// Which DOF each default muscle acts on (0 shoulder, 1 elbow, 2 wrist).
extern const int msyn_arm_muscle_dof[MSYN_ARM_MUSCLES];
/// The anatomical muscle each default muscle models ("deltoid anterior", ...).
extern const char *const msyn_arm_muscle_anatomy[MSYN_ARM_MUSCLES];

/// Fill defs with m1..m6 bound to the three flexion hinges (joints[dof]), each
/// hinge's positive angle being flexion (axis_sign +1).
void msyn_arm_muscle_defaults(msyn_muscle_def defs[MSYN_ARM_MUSCLES],
                              const dJointID joints[MSYN_ARM_DOFS]);

/// A model of the six default muscles on these three flexion hinges (activation
/// defaults, no synergies); NULL with a message in err.
msyn_model *msyn_arm_model_create(const dJointID joints[MSYN_ARM_DOFS], char *err, size_t err_len);

/// The default parameter set: m1..m6 on the joints named msyn_arm_dof_names,
/// default activation time constants (what `--params` falls back to).
void msyn_arm_param_defaults(msyn_param_set *ps);

MSYN_END_DECLS

#endif
