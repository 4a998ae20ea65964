#include "arm_muscles.h"

#include <math.h>

const char *const msyn_arm_dof_names[MSYN_ARM_DOFS] = {"shoulder_flexion", "elbow_flexion",
                                                       "wrist_flexion"};
const char *const msyn_arm_dof_short[MSYN_ARM_DOFS] = {"shoulder", "elbow", "wrist"};
const int msyn_arm_muscle_dof[MSYN_ARM_MUSCLES] = {0, 0, 1, 1, 2, 2};
const char *const msyn_arm_muscle_anatomy[MSYN_ARM_MUSCLES] = {
    "deltoid anterior", "deltoid posterior",       "biceps long",
    "triceps long",     "flexor carpi radialis",   "extensor carpi ulnaris"};

// name, F0 (N), l_o (m), l_t (m), r (m): the design's table.
static const struct {
    const char *name;
    double f0, l_opt, l_tendon, r;
} table[MSYN_ARM_MUSCLES] = {
    {"m1", 1218.9, 0.0976, 0.093, +0.025},  {"m2", 201.6, 0.1367, 0.038, -0.020},
    {"m3", 525.1, 0.1157, 0.2723, +0.030},  {"m4", 771.8, 0.134, 0.143, -0.022},
    {"m5", 407.9, 0.0628, 0.244, +0.015},   {"m6", 192.9, 0.0622, 0.2285, -0.010},
};

// Documented guesses (the paper: "arbitrarily chosen"), to be calibrated: fibres
// at optimal length at the middle of each DOF's working range in a throw.
static const double q_rest_deg[MSYN_ARM_DOFS] = {45.0, 60.0, 0.0};

void msyn_arm_muscle_defaults(msyn_muscle_def defs[MSYN_ARM_MUSCLES],
                              const dJointID joints[MSYN_ARM_DOFS])
{
    for (int i = 0; i < MSYN_ARM_MUSCLES; i++) {
        msyn_muscle_def d = msyn_default_muscle_def();
        int dof = msyn_arm_muscle_dof[i];
        d.name = table[i].name;
        d.joint = joints ? joints[dof] : NULL;
        d.axis_sign = 1;
        d.f0 = table[i].f0;
        d.l_opt = table[i].l_opt;
        d.l_tendon = table[i].l_tendon;
        d.l_rest = table[i].l_opt;
        d.moment_arm = table[i].r;
        d.q_rest = q_rest_deg[dof] * M_PI / 180.0;
        defs[i] = d;
    }
}

void msyn_arm_param_defaults(msyn_param_set *ps)
{
    msyn_muscle_def defs[MSYN_ARM_MUSCLES];
    msyn_arm_muscle_defaults(defs, NULL);
    ps->n_muscles = 0;
    ps->activation = msyn_default_activation_params();
    for (int i = 0; i < MSYN_ARM_MUSCLES; i++)
        msyn_param_set_add(ps, &defs[i], msyn_arm_dof_names[msyn_arm_muscle_dof[i]]);
}

msyn_model *msyn_arm_model_create(const dJointID joints[MSYN_ARM_DOFS], char *err, size_t err_len)
{
    msyn_muscle_def defs[MSYN_ARM_MUSCLES];
    msyn_arm_muscle_defaults(defs, joints);
    msyn_model_def md = msyn_default_model_def();
    md.muscles = defs;
    md.n_muscles = MSYN_ARM_MUSCLES;
    return msyn_model_create(&md, err, err_len);
}
