// Whole-motion forward simulation: input signals (activations, excitations or
// synergy coefficients over time) drive a muscle model on a rig of ODE hinges,
// step by step, with outputs recorded at a fixed rate. The pipeline's replay,
// `msyn simulate` and the optimizers' rollouts all run through msyn_simulate.
#ifndef MSYN_SIMULATION_H
#define MSYN_SIMULATION_H

#include <ode/ode.h>
#include <stddef.h>

#include "export.h"
#include "muscle_layer.h"

MSYN_BEGIN_DECLS

/// Samples of n_channels signals at increasing times, read between samples
/// linearly (default) or held (zero-order), and held beyond both ends.
typedef struct msyn_signal {
    int n_samples, n_channels;
    const double *time;  ///< n_samples, strictly increasing
    const double *value; ///< n_samples x n_channels, row-major
    int hold;            ///< 1: hold the previous sample; 0: interpolate linearly
} msyn_signal;

/// Value of every channel at time t into out; *cursor (start at 0) speeds up
/// increasing t.
void msyn_signal_at(const msyn_signal *s, double t, double *out, int *cursor);

/// What the input signal's channels are.
typedef enum msyn_drive {
    MSYN_DRIVE_ACTIVATIONS = 0, ///< one channel per muscle, used as activations
    MSYN_DRIVE_EXCITATIONS = 1, ///< one channel per muscle, through eq. 11
    MSYN_DRIVE_SYNERGIES = 2    ///< one channel per synergy, A = W c as activations
} msyn_drive;

/// The world being simulated and the DOF whose motion is reported.
typedef struct msyn_rig {
    dWorldID world;
    int n_dofs;
    dJointID dof[8];        ///< hinges reported (and checked for divergence)
    const char *dof_name[8];
    /// Called before each step at time t (kinematic driving); NULL for none.
    int (*before_step)(void *ctx, double t, double dt);
    void *ctx;
} msyn_rig;

/// Step, duration and output rate (seconds, seconds, Hz), divergence bound.
typedef struct msyn_sim_options {
    double dt, duration, rate;
    double max_rate; ///< a DOF faster than this (rad/s) has diverged (default 100)
    msyn_drive drive;
    int synergy_as_excitation; ///< with MSYN_DRIVE_SYNERGIES: W c through eq. 11
} msyn_sim_options;

/// dt 1 ms, rate 100 Hz, max_rate 100 rad/s, activations; duration must be set.
msyn_sim_options msyn_default_sim_options(void);

/// Called at every output sample (t = 0, 1/rate, ...); non-zero stops the run.
typedef int (*msyn_sim_record)(void *ctx, double t, const msyn_model *model,
                               const msyn_state *state, const msyn_rig *rig);

/// Run from the rig's current pose and the state given. 0, or MSYN_EINVAL (bad
/// options or signal width), MSYN_EDIVERGED ("t = ... s: joint ... "), or the
/// recorder's non-zero value.
int msyn_simulate(const msyn_model *model, msyn_state *state, msyn_rig *rig,
                  const msyn_signal *input, const msyn_sim_options *opt, msyn_sim_record record,
                  void *record_ctx, char *err, size_t err_len);

MSYN_END_DECLS

#endif
