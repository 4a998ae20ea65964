// Throwing the ball with the skeleton: a recorded throw — muscle parameters,
// synergies W, coefficients C(t) and the other DOF's kinematics, either a
// calibrated model (the pipeline's outputs) or the recorded twin's hidden
// truth (P*, W*, C*) — through msyn_throw_sim, the ball in the right hand,
// released at peak hand speed along the throw direction. msyn_skel_throw_fit
// adapts C(t) with W fixed and the release time so that the ball lands a given
// distance ahead: first a gain and a time shift per synergy (BOBYQA; cost =
// landing error plus penalties on the change from the recorded C(t) and
// release, and on effort); where that cannot reach the target, C(t) made anew
// of full-drive bursts, two per synergy (NLopt CRS2, global: the form the
// fastest throws take; cost as above with the change from the recorded C(t)
// as its mean square), each rollout's release time solved, not searched: the
// held ball's state after every step, each step's release predicted as free
// flight, the best taken. Used by `msyn throw`, its test and benchmark.
#ifndef MSYN_SKEL_THROW_H
#define MSYN_SKEL_THROW_H

#include <stddef.h>

#include "ball.h"
#include "throw_sim.h"
#include "twin.h"

enum { MSYN_ST_NMAX = 8, MSYN_ST_MUSCLES = 6, MSYN_ST_BURSTS = 2 };

/// The throws' simulation step (s): the pipeline's default, 500 Hz.
#define MSYN_ST_DT 0.002

/// What a throw is made of. Arrays are copied; the skeleton passes to the
/// throw (freed with it); the kinematics are borrowed and must outlive it.
typedef struct msyn_skel_throw_def {
    msyn_skeleton *skeleton;         ///< built (msyn_skeleton_create_default)
    const msyn_param_set *params;    ///< the six arm muscles, joints named msyn_arm_dof_names
    const double *W;                 ///< MSYN_ST_MUSCLES x n_synergies, rows m1..m6
    int n_synergies;                 ///< 1..MSYN_ST_NMAX
    const double *C;                 ///< n_target x n_synergies recorded coefficients (excitations)
    const double *target_time;       ///< n_target uniform times (s), from 0: the control intervals
    const double *target;            ///< n_target x 3 recorded flexion angles (rad); [0] is the start
    int n_target;
    const msyn_signal *kinematics, *kinematics_rate; ///< every DOF (rates may be NULL)
    double dt;                       ///< simulation step (s), dividing the control interval
} msyn_skel_throw_def;

/// How a throw's C(t) departs from the recorded c0_j(t): scaled and shifted,
///   c_j(t) = max(0, gain_j c0_j(t - shift_j)),
/// or, with bursts set, made anew of full-drive bursts,
///   c_j(t) = max over b of box(t; burst_on[j][b], burst_on[j][b] + burst_len[j][b]),
/// box(t; a, b) 1 between a and b with linear 10 ms ramps centred on each (so a
/// burst shorter than 10 ms peaks below 1); C(t) takes it at the samples.
typedef struct msyn_skel_throw_change {
    double gain[MSYN_ST_NMAX];
    double shift[MSYN_ST_NMAX]; ///< s
    int bursts;                 ///< 1: C(t) is the bursts (gain and shift unused)
    double burst_on[MSYN_ST_NMAX][MSYN_ST_BURSTS], burst_len[MSYN_ST_NMAX][MSYN_ST_BURSTS]; ///< s
} msyn_skel_throw_change;

/// The recorded C(t): gains 1, shifts 0, no bursts.
msyn_skel_throw_change msyn_skel_throw_recorded(void);

/// A prepared skeleton throw (owned pieces; free with msyn_skel_throw_free).
typedef struct msyn_skel_throw {
    msyn_twin tw;             ///< the twin, when the throw is its own (init_twin; else zero)
    msyn_skeleton *sk;
    msyn_param_set ps;
    msyn_model *model;
    msyn_state *st;
    msyn_throw_sim sim;
    msyn_signal kin;
    double *target_time;      ///< n_target
    int n_target, hand, n_syn;
    double W[MSYN_ST_MUSCLES * MSYN_ST_NMAX]; ///< model muscles x synergies
    double *target;           ///< n_target x 3 recorded flexion angles (rad)
    double *C0;               ///< n_target x n_syn recorded coefficients C(t)
    double *C;                ///< scratch
    msyn_ball_def ball_def;   ///< direction and origin found by msyn_skel_throw_init
    msyn_ball ball;
    int ball_live;
    double after;             ///< s of flight simulated after the throw's last sample
    double release0;          ///< the recorded throw's release: its peak hand speed (s)
    int evaluations;
    /// A fit's scratch: while held (and this is not NULL), the ball's state
    /// (t, x, y, z, vx, vy, vz) after each step, at most held_cap rows.
    double *held;
    int n_held, held_cap;
    /// Optional: called at every sample of a throw (10 ms) and of the flight after it.
    void (*on_sample)(void *ctx, const struct msyn_skel_throw *s, double t);
    void *sample_ctx;
} msyn_skel_throw;

/// One throw's outcome; path rows (t, x, y, z) every 10 ms from release to landing.
typedef struct msyn_skel_throw_result {
    msyn_ball_report report;
    msyn_skel_throw_change change; ///< the C(t) thrown
    double cost;                   ///< the fit's (NAN from msyn_skel_throw_eval)
    double c_change_rms;           ///< RMS of C(t) - recorded C(t) over samples and synergies
    int evaluations;               ///< throws simulated for it (1 by msyn_skel_throw_eval)
    int n_path;
    double path[400 * 4];
} msyn_skel_throw_result;

/// Make the model and the throw; find the throw direction (where the recorded
/// throw's ball lands) and the origin (the pelvis at the start). 0 or a
/// negative code with a message (MSYN_EINVAL: bad definition; MSYN_EDIVERGED:
/// the recorded throw diverges or lands nowhere ahead). The skeleton is the
/// throw's from here on, also on failure (then freed).
int msyn_skel_throw_init(msyn_skel_throw *s, const msyn_skel_throw_def *def, char *err,
                         size_t err_len);
/// The recorded twin's throw (seed 1) with its hidden truth: P* (Thelen curves,
/// varying moment arms), W*, C*, its kinematics.
int msyn_skel_throw_init_twin(msyn_skel_throw *s, char *err, size_t err_len);
/// Free everything.
void msyn_skel_throw_free(msyn_skel_throw *s);
/// Throw with C(t) changed by c (NULL: the recorded C), released at
/// release_time (s; < 0: at peak hand speed along the throw direction);
/// target_distance 0: no target.
int msyn_skel_throw_eval(msyn_skel_throw *s, const msyn_skel_throw_change *c, double release_time,
                         double target_distance, msyn_skel_throw_result *r);
/// c_j at target sample k of a throw's C(t) (r NULL: the recorded C).
double msyn_skel_throw_coeff(const msyn_skel_throw *s, const msyn_skel_throw_result *r, int k, int j);
/// Adapt C(t) (gains and shifts; bursts where those cannot reach) and the
/// release time so the ball lands target_distance ahead; r gets the best throw.
int msyn_skel_throw_fit(msyn_skel_throw *s, double target_distance, msyn_skel_throw_result *r,
                        char *err, size_t err_len);

#endif
