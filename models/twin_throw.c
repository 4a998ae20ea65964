#include "twin_throw.h"
#include "arm_muscles.h"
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

// The twin's W* rows of the six model muscles' recorded channels into W (6 x N).
static void model_rows(const msyn_twin *tw, double *W)
{
    int N = MSYN_TWIN_SYNERGIES;
    for (int i = 0; i < MSYN_ARM_MUSCLES; i++) {
        int row = 0;
        while (strcmp(msyn_twin_muscles[row], msyn_twin_model_channels[i]) != 0)
            row++;
        for (int j = 0; j < N; j++)
            W[i * N + j] = tw->W[row * N + j];
    }
}

int msyn_skel_throw_init_twin(msyn_skel_throw *s, char *err, size_t n)
{
    memset(s, 0, sizeof *s);
    msyn_twin_def td = msyn_default_twin_def();
    msyn_twin tw;
    int rc = msyn_twin_make(&td, &tw, err, n);
    if (rc) {
        msyn_twin_free(&tw);
        return rc;
    }
    int nt = tw.n_target, N = MSYN_TWIN_SYNERGIES;
    double *time = malloc(sizeof(double) * (size_t)nt), *C = malloc(sizeof(double) * (size_t)nt * N);
    double W[MSYN_ARM_MUSCLES * MSYN_TWIN_SYNERGIES];
    msyn_signal kin = {.n_samples = nt, .n_channels = tw.n_dof, .time = time, .value = tw.kinematics};
    msyn_skel_throw_def def = msyn_character_skel_throw_def();
    def.skeleton = msyn_skeleton_create_default(1.86, 72.0, 0, err, n);
    def.params = &tw.truth;
    def.W = W;
    def.n_synergies = N;
    def.C = C;
    def.target_time = time;
    def.target = tw.target_clean;
    def.n_target = nt;
    def.kinematics = &kin;
    if (!time || !C || !def.skeleton) {
        rc = def.skeleton ? msyn_fail(err, n, MSYN_ENOMEM, "out of memory") : MSYN_EINVAL;
        if (def.skeleton)
            msyn_skeleton_destroy(def.skeleton);
    } else {
        for (int k = 0; k < nt; k++) {
            time[k] = k / td.target_rate;
            for (int j = 0; j < N; j++)
                C[k * N + j] = msyn_twin_coeff(&tw, j, (double)k / (nt - 1));
        }
        model_rows(&tw, W);
        rc = msyn_skel_throw_init(s, &def, err, n); // the skeleton is the throw's, even on failure
    }
    msyn_twin_free(&tw); // the throw holds copies of what it needs
    free(time), free(C);
    return rc;
}
