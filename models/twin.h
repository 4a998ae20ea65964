// The recorded twin: a generated "recorded human" with known truth, made like
// the paper's protocol, to exercise the pipeline where no public throw EMG
// exists. Ten recorded muscles (the paper's fig. 7), true synergies W* (10 x 5)
// and phase-shaped C*(t) (wind-up, cocking, acceleration, release,
// follow-through); 22 throws with +-10% amplitude and duration, concatenated,
// as raw-like EMG at 1 kHz (envelope x band-limited noise carrier + baseline
// noise, volts). Hidden muscle parameters P* (the defaults perturbed by the
// seed) on a mismatched muscle (Thelen 2003 curves, moment arms varying +-20%
// over the range of motion). The recorded motion: the skeleton simulated with
// P* and the nominal throw's excitations through activation dynamics, every
// non-muscle DOF following a real throw (CMU 124_01), sampled at 100 Hz with
// 0.5 deg noise. Deterministic for a seed.
#ifndef MSYN_TWIN_H
#define MSYN_TWIN_H

#include <stddef.h>
#include <stdint.h>

#include "export.h"
#include "param_file.h"
#include "skeleton_table.h"

MSYN_BEGIN_DECLS

enum { MSYN_TWIN_MUSCLES = 10, MSYN_TWIN_SYNERGIES = 5, MSYN_TWIN_MAX_THROWS = 64 };

/// The recorded muscles, in EMG column order (the paper's fig. 7).
extern const char *const msyn_twin_muscles[MSYN_TWIN_MUSCLES];
/// Recorded channel feeding each of the six model muscles m1..m6.
extern const char *const msyn_twin_model_channels[6];

/// How to make a twin.
typedef struct msyn_twin_def {
    uint64_t seed;
    int n_throws;          ///< concatenated throws in the EMG (22)
    double duration;       ///< nominal throw duration (s), 1.5
    double emg_rate;       ///< Hz (1000)
    double target_rate;    ///< Hz (100)
    double noise_deg;      ///< angle noise SD (0.5)
    const char *bvh_path;  ///< real throw for the non-muscle DOF; NULL: the bundled CMU 124_01 (data_path.h)
    double bvh_start;      ///< where the throw window starts in that file (s)
} msyn_twin_def;

/// A made twin: truth and recordings (owned; free with msyn_twin_free).
typedef struct msyn_twin {
    msyn_twin_def def;
    msyn_param_set truth;                         ///< P*: six model muscles, thelen2003, sloped r
    double W[MSYN_TWIN_MUSCLES * MSYN_TWIN_SYNERGIES]; ///< W*, row-major
    double phase_centre[MSYN_TWIN_SYNERGIES], phase_width[MSYN_TWIN_SYNERGIES],
        phase_amp[MSYN_TWIN_SYNERGIES];          ///< the shape of C*(tau), tau in [0, 1]
    int n_throws;
    double throw_start[MSYN_TWIN_MAX_THROWS], throw_duration[MSYN_TWIN_MAX_THROWS],
        throw_amplitude[MSYN_TWIN_MAX_THROWS];
    int n_emg;              ///< EMG samples
    double *emg;            ///< n_emg x 10, volts
    int n_target;           ///< target samples at target_rate
    double *target;         ///< n_target x 3 flexion angles (rad), noisy
    double *target_clean;   ///< without the noise
    double *kinematics;     ///< n_target x n_dof (rad/m); the flexion columns hold 0
    char (*dof_name)[MSYN_SK_NAME];
    int n_dof;
} msyn_twin;

/// Seed 1, 22 throws of 1.5 s, 1 kHz EMG, 100 Hz angles with 0.5 deg noise, CMU 124_01 from 2.3 s.
msyn_twin_def msyn_default_twin_def(void);
/// C*_j(tau) of the nominal throw, tau = t / duration.
double msyn_twin_coeff(const msyn_twin *tw, int j, double tau);
/// The recorded throw as a model replays it: the target's sample times
/// (n_target, from 0), C* at them (n_target x MSYN_TWIN_SYNERGIES) and W* of the
/// six model muscles m1..m6 (the rows of their recorded channels,
/// 6 x MSYN_TWIN_SYNERGIES).
void msyn_twin_throw_parts(const msyn_twin *tw, double *time, double *C, double *W);
/// Make the twin (simulates the recorded throw); 0 or a negative code with a message.
int msyn_twin_make(const msyn_twin_def *def, msyn_twin *tw, char *err, size_t err_len);
/// Write emg.csv, target.csv, kinematics.csv and truth.json into dir.
int msyn_twin_write(const msyn_twin *tw, const char *dir, char *err, size_t err_len);
/// Free what make allocated.
void msyn_twin_free(msyn_twin *tw);

MSYN_END_DECLS

#endif
