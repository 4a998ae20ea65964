// Throwing the ball with the skeleton: the recorded twin's throw (its hidden
// parameters P*, synergies W* and coefficients C*(t), the other DOF following
// the recorded kinematics) through msyn_throw_sim, the ball in the right hand,
// released at peak hand speed along the throw direction. msyn_skel_throw_fit
// adapts C(t) with W fixed (a gain and a time shift per synergy) and the release time (BOBYQA) so that the ball
// lands a given distance ahead; cost = landing error plus penalties on the
// change from the recorded C(t) and on effort. Used by `msyn throw` and its test.
#ifndef MSYN_SKEL_THROW_H
#define MSYN_SKEL_THROW_H

#include <stddef.h>

#include "ball.h"
#include "throw_sim.h"
#include "twin.h"

enum { MSYN_ST_N = MSYN_TWIN_SYNERGIES, MSYN_ST_MUSCLES = 6 };

/// A prepared skeleton throw (owned pieces; free with msyn_skel_throw_free).
typedef struct msyn_skel_throw {
    msyn_twin tw;
    msyn_skeleton *sk;
    msyn_param_set ps;
    msyn_model *model;
    msyn_state *st;
    msyn_throw_sim sim;
    msyn_signal kin;
    double *target_time;      ///< n_target
    int n_target, hand;
    double W[MSYN_ST_MUSCLES * MSYN_ST_N]; ///< model muscles x synergies
    double *C0;               ///< n_target x N recorded coefficients C*(t)
    double *C;                ///< scratch
    msyn_ball_def ball_def;   ///< direction and origin found by msyn_skel_throw_init
    msyn_ball ball;
    int ball_live;
    double after;             ///< s of flight simulated after the throw's last sample
    double release0;          ///< the recorded throw's release: its peak hand speed (s)
    double shift[MSYN_ST_N];  ///< per-synergy time shifts (s) of C*(t) used by eval (0)
    int evaluations;
    /// Optional: called at every sample of a throw (10 ms) and of the flight after it.
    void (*on_sample)(void *ctx, const struct msyn_skel_throw *s, double t);
    void *sample_ctx;
} msyn_skel_throw;

/// One throw's outcome; path rows (t, x, y, z) every 10 ms from release to landing.
typedef struct msyn_skel_throw_result {
    msyn_ball_report report;
    double gain[MSYN_ST_N];
    double shift[MSYN_ST_N];  ///< c_j(t) = gain_j c*_j(t - shift_j)
    double cost;
    int n_path;
    double path[400 * 4];
} msyn_skel_throw_result;

/// Make the twin (seed 1), the skeleton, the model and the throw; find the throw
/// direction (horizontal hand velocity at its peak speed) and the origin (the
/// pelvis at the start). 0 or a negative code with a message.
int msyn_skel_throw_init(msyn_skel_throw *s, char *err, size_t err_len);
/// Free everything.
void msyn_skel_throw_free(msyn_skel_throw *s);
/// Throw with c_j(t) = gain_j c*_j(t - shift_j) (gain NULL: 1; shifts from s->shift), released at release_time (s; < 0: at
/// peak hand speed along the throw direction); target_distance 0: no target.
int msyn_skel_throw_eval(msyn_skel_throw *s, const double *gain, double release_time,
                         double target_distance, msyn_skel_throw_result *r);
/// c_j at target sample k of a throw's C(t) (r NULL: the recorded C*).
double msyn_skel_throw_coeff(const msyn_skel_throw *s, const msyn_skel_throw_result *r, int k, int j);
/// Adapt the gains, shifts so the ball lands target_distance ahead; r gets the best throw.
int msyn_skel_throw_fit(msyn_skel_throw *s, double target_distance, msyn_skel_throw_result *r,
                        char *err, size_t err_len);

#endif
