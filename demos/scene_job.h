// The scene demo: the muscle-driven bench arm swings into a stack of boxes and
// a hanging pendulum, again and again; contacts, friction and the muscles'
// forces and lengths are logged through every impact, with the energy account
// (bodies' energy against the work the muscles did) that shows the muscle
// layer stays stable when the arm hits things. Used by `msyn scene` and its test.
#ifndef MSYN_SCENE_JOB_H
#define MSYN_SCENE_JOB_H

#include <stddef.h>

#include "arm_muscles.h"
#include "run_bodies.h"
#include "scene.h"

/// Log columns: time_s, 3 angles (deg), per muscle activation/force_N/length_m,
/// contacts (joints this step), arm_box, arm_pendulum (running counts),
/// energy_J, muscle_work_J.
enum { MSYN_SCENE_LOG_COLS = 1 + 3 + 3 * MSYN_ARM_MUSCLES + 3 + 2 };

/// What to run.
typedef struct msyn_scene_job_def {
    double dt, duration, rate;  ///< step (s), length (s), log rate (Hz)
    double period, push;        ///< a swing every period (s), muscles on for push (s) of it
    double activation[MSYN_ARM_MUSCLES]; ///< m1..m6 while pushing
    double rest[MSYN_ARM_MUSCLES];       ///< between pushes
    double friction;
    msyn_scene_def scene;
    /// If not NULL: every body (arm links, boxes, bob) at each log row, with the
    /// angles and each DOF's largest activation as curves (an empty run_bodies
    /// is set up by the run; free it with run_bodies_free).
    run_bodies *record;
} msyn_scene_job_def;

/// The run's log and summary.
typedef struct msyn_scene_job_result {
    int n_rows;
    double *log;                ///< n_rows x MSYN_SCENE_LOG_COLS (owned)
    long arm_box_contacts, arm_pendulum_contacts, box_box_contacts;
    int steps_with_arm_contact;
    double energy0, max_excess_J; ///< E(0); max over t of E(t) - E(0) - W(t)
    double max_force_N, max_activation, min_activation;
    int all_finite;
} msyn_scene_job_result;

extern const char *const msyn_scene_log_names[MSYN_SCENE_LOG_COLS];

/// dt 1 ms, 6 s logged at 100 Hz, a swing every 1.5 s with m1 0.8 and m4 0.4 for 0.5 s, default scene.
msyn_scene_job_def msyn_default_scene_job_def(void);
/// Run it; 0 or a negative code with a message (MSYN_EDIVERGED on a non-finite state).
int msyn_scene_job_run(const msyn_scene_job_def *def, msyn_scene_job_result *res, char *err,
                       size_t err_len);
/// Free the log.
void msyn_scene_job_free(msyn_scene_job_result *res);

#endif
