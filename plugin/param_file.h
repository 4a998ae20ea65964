// Muscle parameter files (JSON), read and written by the library:
//   {"activation": {"tau_ne": s, "tau_act": s, "tau_deact": s},
//    "muscles": [{"name": "m1", "joint": "shoulder_flexion", "f0": N, "l_opt": m,
//      "l_tendon": m, "l_rest": m, "moment_arm": m, "q_rest_deg": deg,
//      "v_max": l_opt/s, "curves": "degroote2016" | "thelen2003"}, ...]}
// plus an optional "moment_arm_slope" (1/rad, default 0: constant moment arm).
// A muscle crossing several DOF (or with a moment arm polynomial in the angle)
// gives, instead of "joint", "moment_arm" and "moment_arm_slope",
//   "moment_arms": {"shoulder_flexion": 0.02, "elbow_flexion": [0.03, 0.01, -0.004]}
// each DOF's r in m, a number (constant) or the coefficients c0, c1, ... of
// r(q) = c0 + c1 q + ... (q in rad, up to MSYN_MOMENT_ARM_TERMS), and
// "q_rest_deg" either one number (every DOF) or an object with the same keys.
// An optional "source" string (top level and per muscle) says where the values
// come from; it is checked to be text and not kept (a written file has none).
// Every other field is required; unknown keys, wrong types and out-of-bound values
// are errors naming the file and the key.
#ifndef MSYN_PARAM_FILE_H
#define MSYN_PARAM_FILE_H

#include <stddef.h>

#include "export.h"
#include "muscle_layer.h"

MSYN_BEGIN_DECLS

enum { MSYN_PARAMS_MAX_MUSCLES = 64, MSYN_PARAMS_MAX_ARMS = 4 };

/// A parameter set: muscle definitions whose joints are named, not yet bound.
/// muscles[i].name points into names[i]: copy sets with msyn_param_set_copy.
typedef struct msyn_param_set {
    msyn_activation_params activation;
    int n_muscles;
    msyn_muscle_def muscles[MSYN_PARAMS_MAX_MUSCLES]; ///< .name points into names; .joint NULL until bound
    char names[MSYN_PARAMS_MAX_MUSCLES][MSYN_NAME_MAX];
    char joints[MSYN_PARAMS_MAX_MUSCLES][MSYN_NAME_MAX]; ///< the DOF each muscle acts on (its first)
    /// "moment_arms" muscles: muscles[i].arms points into arms[i] (n_arms > 0),
    /// each arm's dof_name into arm_dofs[i]; .joint NULL until bound
    msyn_moment_arm_def arms[MSYN_PARAMS_MAX_MUSCLES][MSYN_PARAMS_MAX_ARMS];
    char arm_dofs[MSYN_PARAMS_MAX_MUSCLES][MSYN_PARAMS_MAX_ARMS][MSYN_NAME_MAX];
} msyn_param_set;

/// Add one muscle (copies the name and joint name, and def->arms with their
/// DOF names when n_arms > 0: joint_name is then ignored); MSYN_EINVAL when
/// full, names too long or more than MSYN_PARAMS_MAX_ARMS arms.
int msyn_param_set_add(msyn_param_set *ps, const msyn_muscle_def *def, const char *joint_name);
/// Copy src into dst, pointing dst's names at dst's own storage.
void msyn_param_set_copy(msyn_param_set *dst, const msyn_param_set *src);
/// Read a parameter file; 0 or MSYN_EIO/MSYN_EPARSE/MSYN_EINVAL with "FILE: ..." in err.
int msyn_param_set_read(const char *path, msyn_param_set *ps, char *err, size_t err_len);
/// The file's JSON text (malloc'd, free it), e.g. to embed in a report; NULL if out of memory.
char *msyn_param_set_to_json(const msyn_param_set *ps);
/// Write a parameter file (temporary file, then rename).
int msyn_param_set_write(const char *path, const msyn_param_set *ps, char *err, size_t err_len);
/// Bind each muscle's joint name (each of its arms' DOF names) to one of n hinges named names[k].
int msyn_param_set_bind(msyn_param_set *ps, const char *const *names, const dJointID *joints,
                        int n, char *err, size_t err_len);
/// Whether the set makes a model on these n hinges: bound (a copy) and created,
/// so unknown DOF names and moment arms that change sign within a joint's stops
/// are caught before any work. 0 or MSYN_EINVAL with the muscle and field in err.
int msyn_param_set_check(const msyn_param_set *ps, const char *const *names,
                         const dJointID *joints, int n, char *err, size_t err_len);
/// A model definition over the set's (bound) muscles.
msyn_model_def msyn_param_set_model_def(const msyn_param_set *ps);

MSYN_END_DECLS

#endif
