// glTF 2.0 binary (.glb) export of a run: every rigid body as an animated node
// (translation + rotation keyframes, one per sample, LINEAR) carrying a mesh
// made from its collision shape (capsule, box, sphere, cylinder). The JSON
// chunk is built with json-c. Poses are the world's (msyn: z up); the writer
// puts every body under one root node "world" that turns z up into glTF's y up
// (skip it with y_up = 1 for a y-up world such as the game example's).
//
// Extras (glTF's place for application data; viewers that do not know them
// ignore them): scene.extras.msyn = {"time_accessor": k, "curves": [{"name",
// "accessor"}...], "flexion": [curve names], "ball": node}, every curve a
// SCALAR float accessor with one value per sample (e.g. flexion angles in
// degrees, muscle activations in [0, 1]); node.extras = {"msyn_group":
// "simulated" | "recorded" | "prop", "msyn_activation": curve name} — the
// curve that colours the node's segment (glTF 2.0 has no animated material
// colour without extensions).
#ifndef MSYN_GLTF_EXPORT_H
#define MSYN_GLTF_EXPORT_H

#include <ode/ode.h>
#include <stddef.h>

#include "export.h"
#include "skeleton.h"

MSYN_BEGIN_DECLS

enum { MSYN_GLTF_NAME = 64 };

/// Shape of a body's mesh; sizes in metres.
typedef enum msyn_gltf_shape {
    MSYN_GLTF_CAPSULE = 0,  ///< size = radius, length of the cylinder part (along local z)
    MSYN_GLTF_BOX = 1,      ///< size = side lengths along local x, y, z
    MSYN_GLTF_SPHERE = 2,   ///< size[0] = radius
    MSYN_GLTF_CYLINDER = 3  ///< size = radius, length (along local z)
} msyn_gltf_shape;

/// What a body belongs to (node extras "msyn_group"; viewers may toggle groups).
typedef enum msyn_gltf_group {
    MSYN_GLTF_SIMULATED = 0, ///< the simulated character
    MSYN_GLTF_RECORDED = 1,  ///< the recorded motion (drawn translucent)
    MSYN_GLTF_PROP = 2       ///< ball, target mat, scene boxes
} msyn_gltf_group;

/// One body: its shape, where the shape sits in the body's frame, its look.
typedef struct msyn_gltf_body {
    char name[MSYN_GLTF_NAME];
    msyn_gltf_shape shape;
    double size[3];
    double offset[3];       ///< shape centre in the body frame
    double offset_quat[4];  ///< shape rotation in the body frame (w, x, y, z; all zero = identity)
    double color[4];        ///< linear RGBA in [0, 1]; alpha < 1 is blended
    msyn_gltf_group group;
    int activation_curve;   ///< curve colouring it, or -1
} msyn_gltf_body;

/// A run to export. Sample k is at time[k] (strictly increasing).
typedef struct msyn_gltf_motion {
    int n_bodies, n_samples;
    const msyn_gltf_body *body;  ///< n_bodies
    const double *time;          ///< n_samples (s)
    const double *pos;           ///< n_samples x n_bodies x 3, body origin in the world (m)
    const double *quat;          ///< n_samples x n_bodies x 4, body rotation (w, x, y, z, ODE's order)
    int n_curves;
    const char *const *curve_name; ///< n_curves
    const double *curve;         ///< n_samples x n_curves
    int n_flexion;               ///< the first n_flexion curves are the flexion angles (deg)
    int ball;                    ///< body index of the ball, or -1
    int y_up;                    ///< 1: the world is y up already (no root rotation)
} msyn_gltf_motion;

/// A body with defaults: no offset, identity rotation, grey, simulated, no curve.
msyn_gltf_body msyn_gltf_default_body(const char *name, msyn_gltf_shape shape, double s0, double s1,
                                      double s2);
/// A segment of a skeleton table as a body whose frame is the ODE body's (origin at
/// the COM, axes the world's in the reference pose): the capsule from the joint
/// centre along seg (radius, length - 2 radius) or the box, as plugin/skeleton.c builds its geoms.
msyn_gltf_body msyn_gltf_body_from_spec(const msyn_body_spec *s);
/// A body from an ODE geom (capsule, box, sphere, cylinder) with its offset on
/// its body; 0, or MSYN_EINVAL for another class.
int msyn_gltf_body_from_geom(dGeomID g, const char *name, msyn_gltf_body *out, char *err,
                             size_t err_len);
/// The world pose of n bodies now (pos n x 3, quat n x 4 w,x,y,z): one sample.
void msyn_gltf_sample_bodies(const dBodyID *bodies, int n, double *pos, double *quat);

/// 0 if m can be exported, else MSYN_EINVAL with the field named.
int msyn_gltf_check(const msyn_gltf_motion *m, char *err, size_t err_len);
/// The .glb bytes into *out (malloc'd, caller frees) and *len; 0, MSYN_EINVAL
/// (a bad motion, message names the field) or MSYN_ENOMEM.
int msyn_gltf_encode(const msyn_gltf_motion *m, unsigned char **out, size_t *len, char *err,
                     size_t err_len);
/// Encode and write to path (through a temporary file); 0 or an MSYN_E* code.
int msyn_gltf_write(const msyn_gltf_motion *m, const char *path, char *err, size_t err_len);

/// The motion as a run folder's DIR/bodies.json (format "msyn bodies 1": per body
/// name, shape, size, offset, offset_quat, color, group, activation; the curve
/// names, n_flexion, ball, y_up) and DIR/bodies.csv (time_s, per body NAME_x, _y,
/// _z, _qw, _qx, _qy, _qz, then the curves; 7 significant digits), which
/// `msyn export DIR --glb` and `msyn view DIR` read. 0 or an MSYN_E* code.
int msyn_gltf_write_run(const msyn_gltf_motion *m, const char *dir, char *err, size_t err_len);

MSYN_END_DECLS

#endif
