#include "twin_throw.h"
#include "arm_muscles.h"
#include "character.h"
#include "skeleton_table.h"
#include "twin.h"

#include <stdlib.h>
#include <string.h>

msyn_skel_throw_def msyn_character_skel_throw_def(void)
{
    msyn_skel_throw_def d = msyn_default_skel_throw_def();
    d.flexion_dofs = msyn_skeleton_flexion_dofs;
    d.dof_names = msyn_arm_dof_names;
    d.hand = "r_hand";
    return d;
}

int msyn_skel_throw_init_twin(msyn_skel_throw *s, char *err, size_t n)
{
    memset(s, 0, sizeof *s);
    msyn_twin_def td = msyn_default_twin_def();
    msyn_twin tw;
    msyn_character_motion m = {0};
    int rc = msyn_twin_make(&td, &tw, err, n);
    if (!rc)
        rc = msyn_character_motion_twin(&m, &tw, err, n);
    if (!rc) {
        msyn_skel_throw_def def = msyn_character_skel_throw_def();
        def.skeleton = msyn_skeleton_create_default(1.86, 72.0, 0, err, n);
        def.params = &tw.truth;
        def.W = m.W;
        def.n_synergies = MSYN_TWIN_SYNERGIES;
        def.C = m.C;
        def.target_time = m.time;
        def.target = tw.target_clean;
        def.n_target = tw.n_target;
        def.kinematics = &m.kinematics;
        // the skeleton is the throw's, even on failure
        rc = def.skeleton ? msyn_skel_throw_init(s, &def, err, n) : MSYN_EINVAL;
    }
    msyn_character_motion_free(&m);
    msyn_twin_free(&tw); // the throw holds copies of what it needs
    return rc;
}
