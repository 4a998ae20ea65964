#include "driven_dofs.h"
#include "errors.h"

#include <stdio.h>
#include <string.h>

const char *const msyn_arm_hinge_dofs[MSYN_ARM_HINGE_DOFS] = {
    "shoulder_abduction", "shoulder_flexion", "shoulder_internal_rotation", "elbow_flexion",
    "elbow_pronation",    "wrist_flexion",    "wrist_radial_deviation"};

int msyn_muscle_crosses(const msyn_param_set *ps, int i, const char *dof)
{
    int n_arms = ps->muscles[i].n_arms;
    if (n_arms <= 0)
        return !strcmp(ps->joints[i], dof);
    for (int a = 0; a < n_arms; a++)
        if (!strcmp(ps->arm_dofs[i][a], dof))
            return 1;
    return 0;
}

int msyn_driven_dofs_index(const msyn_driven_dofs *d, const char *name)
{
    for (int j = 0; j < d->n; j++)
        if (!strcmp(d->name[j], name))
            return j;
    return -1;
}

// "shoulder" for shoulder_flexion, else the name; "sh" / "sh ab" for tables.
static void names_for(const char *name, char *key, size_t key_len, char *label, size_t label_len)
{
    const char *u = strchr(name, '_');
    int flexion = u && !strcmp(u, "_flexion");
    snprintf(key, key_len, "%.*s", flexion ? (int)(u - name) : (int)strlen(name), name);
    if (flexion || !u)
        snprintf(label, label_len, "%.2s", name);
    else
        snprintf(label, label_len, "%.2s %.2s", name, u + 1);
}

int msyn_driven_dofs_find(const msyn_param_set *ps, const msyn_skeleton *sk, const char *what,
                          msyn_driven_dofs *d, char *err, size_t n)
{
    memset(d, 0, sizeof *d);
    dJointID hinge[MSYN_ARM_HINGE_DOFS];
    for (int k = 0; k < MSYN_ARM_HINGE_DOFS; k++) {
        char sk_name[48];
        snprintf(sk_name, sizeof sk_name, "r_%s", msyn_arm_hinge_dofs[k]);
        int dof = msyn_skeleton_find_dof(sk, sk_name);
        if (dof < 0)
            return msyn_fail(err, n, MSYN_EINVAL, "the skeleton has no DOF %s", sk_name);
        hinge[k] = sk->dof_joint[dof];
        int used = 0;
        for (int i = 0; i < ps->n_muscles && !used; i++)
            used = msyn_muscle_crosses(ps, i, msyn_arm_hinge_dofs[k]);
        if (!used)
            continue;
        if (d->n == MSYN_THROW_MAX_DOFS)
            return msyn_fail(err, n, MSYN_EINVAL, "%s: more than %d driven DOF", what,
                             MSYN_THROW_MAX_DOFS);
        d->name[d->n] = msyn_arm_hinge_dofs[k];
        d->dof[d->n] = dof;
        d->segment[d->n] = k < 3 ? 0 : k < 5 ? 1 : 2;
        names_for(msyn_arm_hinge_dofs[k], d->key[d->n], sizeof d->key[0], d->label[d->n],
                  sizeof d->label[0]);
        d->n++;
    }
    char why[400];
    if (msyn_param_set_check(ps, msyn_arm_hinge_dofs, hinge, MSYN_ARM_HINGE_DOFS, why, sizeof why))
        return msyn_fail(err, n, MSYN_EINVAL, "%s: %s", what, why);
    if (d->n == 0)
        return msyn_fail(err, n, MSYN_EINVAL, "%s: no muscle crosses a DOF of the right arm", what);
    return 0;
}
