// BVH -> skeleton DOF: which BVH joints give which of our joint centres (a
// mapping table; the CMU cgspeed names are built in), segment dimensions fitted
// from the file, and per-frame DOF values by position-based inverse kinematics:
// every segment frame is built from BVH joint positions (long axis along the
// bone, the hinge plane through the next bone), then split into our hinge
// angles about the table's axes; series are unwrapped to stay continuous.
// BVH axes: Y up, Z forward (ours: z up, x forward, y left).
#ifndef MSYN_CMU_MAPPING_H
#define MSYN_CMU_MAPPING_H

#include <stddef.h>

#include "export.h"
#include "bvh.h"
#include "skeleton_table.h"

MSYN_BEGIN_DECLS

/// Our landmarks, each taken from one BVH joint origin (or its End Site).
enum {
    MSYN_MAP_HIPS, MSYN_MAP_SPINE, MSYN_MAP_SPINE_TOP, MSYN_MAP_NECK, MSYN_MAP_HEAD,
    MSYN_MAP_HEAD_END,
    MSYN_MAP_R_SHOULDER, MSYN_MAP_R_ELBOW, MSYN_MAP_R_WRIST, MSYN_MAP_R_HAND_TIP, MSYN_MAP_R_THUMB_END,
    MSYN_MAP_L_SHOULDER, MSYN_MAP_L_ELBOW, MSYN_MAP_L_WRIST, MSYN_MAP_L_HAND_TIP,
    MSYN_MAP_R_HIP, MSYN_MAP_R_KNEE, MSYN_MAP_R_ANKLE, MSYN_MAP_R_TOE, MSYN_MAP_R_TOE_END,
    MSYN_MAP_L_HIP, MSYN_MAP_L_KNEE, MSYN_MAP_L_ANKLE, MSYN_MAP_L_TOE, MSYN_MAP_L_TOE_END,
    MSYN_MAP_POINTS
};

/// A mapping table: BVH joint name per landmark; end[i] = 1 takes that joint's End Site.
typedef struct msyn_bvh_map {
    const char *joint[MSYN_MAP_POINTS];
    int end[MSYN_MAP_POINTS];
    double unit;     ///< metres per file length unit
    int first_frame; ///< first motion frame (CMU: 1, frame 0 is a T-pose); time 0 there
} msyn_bvh_map;

/// The CMU mapping (cgspeed BVH, unit 0.0254/0.45 m by the ASF "length 0.45").
extern const msyn_bvh_map msyn_cmu_map;
/// Landmark names ("hips", "r_elbow", ...), for messages and tests.
extern const char *const msyn_map_point_names[MSYN_MAP_POINTS];

/// A BVH resolved against a mapping.
typedef struct msyn_mocap {
    const msyn_bvh *bvh;
    msyn_bvh_map map;
    int index[MSYN_MAP_POINTS]; ///< BVH joint of each landmark
    msyn_skeleton_dims dims;    ///< segment dimensions fitted to the file
    double foot_pitch[2];       ///< rest foot vector angle from straight down, right/left (rad)
} msyn_mocap;

/// Resolve map's names in bvh (at most 64 joints) and fit dims; MSYN_EINVAL naming a missing joint.
int msyn_mocap_init(msyn_mocap *m, const msyn_bvh *bvh, const msyn_bvh_map *map, char *err,
                    size_t err_len);
/// Landmarks of frame f in our axes and metres: pts[3 * MSYN_MAP_POINTS].
void msyn_mocap_points(const msyn_mocap *m, int f, double *pts);
/// Segment dimensions fitted to the file (bone lengths, pelvis and shoulder offsets).
void msyn_mocap_fit_dims(const msyn_mocap *m, msyn_skeleton_dims *dims);
/// The 32 DOF of frame f (rad, m) in skeleton DOF order; prev (or NULL) for unwrapping.
void msyn_mocap_frame_dofs(const msyn_mocap *m, int f, const double *prev, double q[MSYN_SKEL_DOF]);
/// DOF series of frames [f0, f1): q[(f - f0) * 32 + d], continuous in time.
void msyn_mocap_dofs(const msyn_mocap *m, int f0, int f1, double *q);
/// DOF trajectories sampled at a fixed rate: q and qdot per sample, row-major.
typedef struct msyn_trajectory {
    int n, n_dof;    ///< samples, DOF (32)
    double dt;       ///< sample interval (s)
    double t0;       ///< time of sample 0 (s, mocap time: first_frame = 0)
    double *q, *qd;  ///< n x n_dof (rad, m; rad/s, m/s)
} msyn_trajectory;

/// Resample the DOF of the mocap between from_s and to_s (mocap time; to_s < 0 = end)
/// at rate_hz with natural cubic splines (q and its exact derivative).
/// 0, or MSYN_EINVAL / MSYN_ENOMEM with a message.
int msyn_mocap_trajectory(const msyn_mocap *m, double from_s, double to_s, double rate_hz,
                          msyn_trajectory *out, char *err, size_t err_len);
/// Free a trajectory's arrays and zero it.
void msyn_trajectory_free(msyn_trajectory *t);
/// Reference-CSV definitions (data/README): thorax sagittal shoulder angle, elbow
/// included-angle flexion, hand-frame wrist flexion, for frame f (rad).
void msyn_mocap_reference_flexion(const msyn_mocap *m, int f, double out[3]);

MSYN_END_DECLS

#endif
