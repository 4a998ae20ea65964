// The bodies of a run in its output folder: bodies.json (each body's shape,
// look and group, the curve names) and bodies.csv (time_s, then per body
// NAME_x, NAME_y, NAME_z, NAME_qw, NAME_qx, NAME_qy, NAME_qz in the world, then
// the curves), one row per sample. What `msyn export` and `msyn view` read,
// and what the run commands write beside their other outputs.
#ifndef MSYN_RUN_BODIES_H
#define MSYN_RUN_BODIES_H

#include <stddef.h>

#include "gltf_export.h"

enum { RUN_BODIES_MAX_CURVES = 32 };

typedef struct run_bodies {
    int n_bodies, n_samples, cap, n_curves, n_flexion, ball, y_up;
    msyn_gltf_body *body;
    char curve_name[RUN_BODIES_MAX_CURVES][MSYN_GLTF_NAME];
    const char *curve_ptr[RUN_BODIES_MAX_CURVES];
    double *time, *pos, *quat, *curve;
} run_bodies;

/// Start an empty recording of these bodies and curves (the first n_flexion are
/// the flexion angles, deg); 0 or MSYN_EINVAL / MSYN_ENOMEM.
int run_bodies_init(run_bodies *rb, const msyn_gltf_body *bodies, int n_bodies,
                    const char *const *curves, int n_curves, int n_flexion);
/// Append one sample (pos n_bodies x 3, quat n_bodies x 4, curves n_curves or NULL for zeros).
int run_bodies_add(run_bodies *rb, double t, const double *pos, const double *quat,
                   const double *curves);
/// Write DIR/bodies.json and DIR/bodies.csv; 0 or MSYN_EIO (message names the file).
int run_bodies_write(const run_bodies *rb, const char *dir, char *err, size_t err_len);
/// Read them back; MSYN_EIO (a file missing) or MSYN_EPARSE (a field, or a body
/// count that does not match the columns), the message naming the file.
int run_bodies_read(run_bodies *rb, const char *dir, char *err, size_t err_len);
/// The recording as a glTF motion (pointing into rb).
msyn_gltf_motion run_bodies_motion(const run_bodies *rb);
void run_bodies_free(run_bodies *rb);

/// Colours by group, activation curve (light: the viewer reddens it) and side (names r_..., l_...).
void run_bodies_paint(msyn_gltf_body *b);

#endif
