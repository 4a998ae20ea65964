// The design's trajectory CSV of the three flexion DOF (time_s,
// shoulder_flexion_deg, elbow_flexion_deg, wrist_flexion_deg), uniformly
// sampled: read, checked and cut to a time window, as `msyn pipeline` takes its
// target and `msyn throw` the recorded throw.
#ifndef MSYN_FLEXION_CSV_H
#define MSYN_FLEXION_CSV_H

#include <stddef.h>

enum { MSYN_FLEXION_MAX_DOFS = 8 };

/// A window of flexion samples (owned: msyn_flexion_free).
typedef struct msyn_flexion {
    int n;            ///< samples
    double *t;        ///< n times (s), from 0 at the window's first sample
    int n_dofs;       ///< columns of q (3 for msyn_flexion_read)
    double *q;        ///< n x n_dofs angles (rad)
    double t_offset;  ///< the file's time of the first sample (s)
    double period;    ///< sampling period (s): the control interval
    double dt;        ///< the simulation step for it: msyn_control_step(period, dt asked)
    int steps;        ///< simulation steps per sample (0 when no dt was asked)
} msyn_flexion;

/// Read path, keep the rows in [from, to] s (to < 0: to the end); at least 3
/// samples, at any uniform rate. dt (s) is the simulation step asked for: the
/// largest step <= it that divides the period goes to f->dt (dt itself when it
/// does; dt <= 0: none). 0, or MSYN_EPARSE/EINVAL/EIO/ENOMEM with
/// "FILE:LINE:COL (column): ..." in err.
int msyn_flexion_read(const char *path, double from, double to, double dt, msyn_flexion *f,
                      char *err, size_t err_len);
/// The same for any DOF set: columns <dofs[j]>_deg, the first n_required
/// required ("FILE:1: no column 'X_deg' (the driven DOF X)"), the others
/// optional (NaN where absent; present[j], if not NULL, says which are there).
int msyn_flexion_read_dofs(const char *path, const char *const *dofs, int n_dofs, int n_required,
                           double from, double to, double dt, msyn_flexion *f, int *present,
                           char *err, size_t err_len);
void msyn_flexion_free(msyn_flexion *f);

#endif
