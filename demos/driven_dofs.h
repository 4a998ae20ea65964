// A job's muscle-driven DOF, taken from its muscle set: the right arm's hinge
// DOF (in the skeleton's order) that at least one muscle crosses, with the
// names reports use for them.
#ifndef MSYN_DRIVEN_DOFS_H
#define MSYN_DRIVEN_DOFS_H

#include <stddef.h>

#include "param_file.h"
#include "skeleton.h"
#include "throw_sim.h"

/// The right arm's seven hinge DOF as parameter files name them (the
/// skeleton's name without "r_"), shoulder to wrist.
enum { MSYN_ARM_HINGE_DOFS = 7 };
extern const char *const msyn_arm_hinge_dofs[MSYN_ARM_HINGE_DOFS];

typedef struct msyn_driven_dofs {
    int n;                                  ///< driven DOF, 1..MSYN_THROW_MAX_DOFS
    const char *name[MSYN_THROW_MAX_DOFS];  ///< parameter-file names (msyn_arm_hinge_dofs')
    int dof[MSYN_THROW_MAX_DOFS];           ///< skeleton DOF indices
    /// report keys: "shoulder", "elbow", "wrist" for the flexions, else the name
    char key[MSYN_THROW_MAX_DOFS][32];
    /// table labels: "sh", "el", "wr" for the flexions, else "sh ab", "el pr", ...
    char label[MSYN_THROW_MAX_DOFS][8];
    int segment[MSYN_THROW_MAX_DOFS];       ///< 0 upper arm, 1 forearm, 2 hand
} msyn_driven_dofs;

/// Whether muscle i of ps crosses the DOF named dof.
int msyn_muscle_crosses(const msyn_param_set *ps, int i, const char *dof);
/// The DOF ps's muscles cross, checked on sk (every muscle bound and its
/// moment arms one-signed within the joint's stops, as
/// msyn_param_set_check); 0 or MSYN_EINVAL with "what: ..." in err.
int msyn_driven_dofs_find(const msyn_param_set *ps, const msyn_skeleton *sk, const char *what,
                          msyn_driven_dofs *d, char *err, size_t err_len);
/// Index of the DOF named name among d's, or -1.
int msyn_driven_dofs_index(const msyn_driven_dofs *d, const char *name);

#endif
