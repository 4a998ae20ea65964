// A batch: a manifest (JSON) listing independent jobs, each run into a folder
// of its own under the output folder, and a summary of them all. This file
// reads and checks the manifest (before any work: unknown keys, missing
// files, duplicate names are errors naming the entry) and writes the summary
// (summary.csv, summary.json: one row per job, r^2 per DOF per stage,
// c_correlation, seconds, status). A job's folder holds its outputs and,
// written last, status.json ({"name", "status": "ok" | "failed", "message",
// "seconds"}): a folder with it is a finished job (`--resume` skips it).
//
// Manifest: {"defaults": {KEY: VALUE, ...}, "jobs": [{"name": "s1", KEY: VALUE, ...}, ...]}
// with a job's keys over the defaults'. Keys of a pipeline job (the only kind
// so far; "kind": "pipeline" is the default, and a new kind — the throw fits —
// adds its value to msyn_batch_kind and its keys here): target, emg,
// channels, synergies, coeffs, kinematics, bvh, params, truth (paths, relative
// to the manifest's folder), from, to, dt, synergy_count, passes, hold_arm,
// emg_aligned, mode (joint | per-dof), adapt (penalised | dynamics | paper),
// dof_weights (balanced | equal): the options of `msyn pipeline` of the same
// names; load: {"mass": KG, "window": [T0, T1], "bounds": [LO, HI], "body": B}
// (--load, --load-window, --load-bounds, --load-body; bounds and body optional).
#ifndef MSYN_BATCH_H
#define MSYN_BATCH_H

#include <stddef.h>

#include "export.h"

MSYN_BEGIN_DECLS

enum { MSYN_BATCH_NAME = 64 };

/// What a job runs.
typedef enum msyn_batch_kind {
    MSYN_BATCH_PIPELINE = 0 ///< msyn pipeline on the job's files
} msyn_batch_kind;

/// One job of a manifest (paths resolved against the manifest's folder, or NULL).
typedef struct msyn_batch_job {
    char name[MSYN_BATCH_NAME];
    msyn_batch_kind kind;
    char *target, *emg, *synergies, *coeffs, *kinematics, *bvh, *params, *truth;
    char *channels;
    double from, to;   ///< window (s); to < 0: to the end
    double dt;         ///< 0: the pipeline's default
    int synergy_count; ///< 0: by VAF
    int passes;        ///< 0: the adaptation's default
    int hold_arm;
    int emg_aligned;   ///< the EMG shares the target's clock (--emg-aligned)
    double load_mass;  ///< kg in the hand (0: none), over load_window (s, target file time)
    double load_window[2], load_bounds[2]; ///< bounds {0, 0}: the mass stays
    char load_body[48];                    ///< "" for r_hand
    char mode[16], adapt[16], dof_weights[16]; ///< "" for the defaults
} msyn_batch_job;

/// A read manifest.
typedef struct msyn_batch {
    int n_jobs;
    msyn_batch_job *jobs;
} msyn_batch;

/// Read and check a manifest; 0 or MSYN_EINVAL/MSYN_EIO with a message naming
/// the file and entry ("M.json: jobs[2] (s3): ...").
int msyn_batch_read(const char *path, msyn_batch *batch, char *err, size_t err_len);
/// Free what msyn_batch_read made.
void msyn_batch_free(msyn_batch *batch);

/// One job's line of the summary.
typedef struct msyn_batch_row {
    int finished;      ///< its status.json exists
    int ok;            ///< status "ok"
    char message[512]; ///< the failure's message
    double seconds;
    int n_stages;
    char stage[3][16];
    double r2[3][3];   ///< [stage][DOF]
    double c_correlation;
} msyn_batch_row;

/// The job's folder under dir into buf (dir/NAME).
const char *msyn_batch_job_dir(char *buf, size_t n, const char *dir, const msyn_batch_job *job);
/// Whether the job in dir is finished (its status.json exists).
int msyn_batch_job_finished(const char *dir, const msyn_batch_job *job);
/// A job's status.json contents (malloc'd string).
char *msyn_batch_status_json(const msyn_batch_job *job, int ok, const char *message,
                             double seconds);
/// Read a finished job's row from its folder (status.json, report.json).
int msyn_batch_read_row(const char *dir, const msyn_batch_job *job, msyn_batch_row *row,
                        char *err, size_t err_len);
/// Write dir/summary.csv and dir/summary.json (atomically), rows in manifest order.
int msyn_batch_write_summary(const char *dir, const msyn_batch *batch, const msyn_batch_row *rows,
                             char *err, size_t err_len);

MSYN_END_DECLS

#endif
