// The skeleton's recorded DOF for a command line job: from a kinematics CSV
// (time_s + <dof>_deg, root translations root_t?_m) or a CMU BVH, over a time
// window, resampled to the simulation rate by cubic splines with exact rates.
#ifndef MSYN_KINEMATICS_INPUT_H
#define MSYN_KINEMATICS_INPUT_H

#include "simulation.h"
#include "skeleton.h"

/// Every DOF's angle and rate at the simulation rate, time 0 = the window's start.
typedef struct msyn_kinematics {
    int n;                ///< samples (0: none loaded)
    double *t, *vq, *vqd; ///< n times, n x n_dof values and rates
    msyn_signal q, qd;    ///< the same as signals
} msyn_kinematics;

/// Load csv (or bvh if csv is NULL) covering [t0, t0 + span] s of its own time;
/// hold_arm holds the right arm's non-flexion DOF at their first value. Returns
/// an exit status (messages "msyn CMD: ..." on stderr).
int msyn_kinematics_load(const char *cmd, const char *csv, const char *bvh, const msyn_skeleton *sk,
                         double t0, double span, double dt, int hold_arm, msyn_kinematics *out);
/// Free what load allocated.
void msyn_kinematics_free(msyn_kinematics *k);

#endif
