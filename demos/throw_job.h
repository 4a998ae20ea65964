// A muscle-driven throw with a ball on the bench arm: the six default muscles
// held at given activations for a push phase (then relaxed), the ball in the
// hand released by the ball's rule, flight until it lands and settles. Used by
// `msyn throw` and the ball tests.
#ifndef MSYN_THROW_JOB_H
#define MSYN_THROW_JOB_H

#include <stddef.h>

#include "arm_muscles.h"
#include "ball.h"

/// What to do.
typedef struct msyn_arm_throw_def {
    double dt;                ///< step (s)
    double q0[3];             ///< start pose: shoulder, elbow, wrist flexion (rad)
    double activation[MSYN_ARM_MUSCLES]; ///< m1..m6 during the push
    double push_time;         ///< s; afterwards every activation is 0
    double settle;            ///< keep simulating this long after landing (s)
    double max_time;          ///< stop here in any case (s)
    msyn_ball_def ball;
} msyn_arm_throw_def;

/// What happened; path rows are (t, x, y, z) of the ball every path_dt.
typedef struct msyn_arm_throw_result {
    msyn_ball_report report;
    int n_path, cap_path;
    double *path;             ///< n_path x 4 (owned)
    double path_dt;
    double min_centre_z;      ///< lowest ball centre height over the run (m)
    int steps;
} msyn_arm_throw_result;

/// dt 1 ms, from (-40, 30, 0) deg, m1 0.9 and m4 0.3 for 0.35 s, settle 1 s, max 6 s, default ball.
msyn_arm_throw_def msyn_default_arm_throw_def(void);
/// Run it; 0, or a negative code with a message. Free the result with msyn_arm_throw_free.
int msyn_arm_throw_run(const msyn_arm_throw_def *def, msyn_arm_throw_result *res, char *err,
                       size_t err_len);
/// Free the path.
void msyn_arm_throw_free(msyn_arm_throw_result *res);

#endif
