// The paper's full-body character (Cruz Ruiz et al. 2015, §2.3.1): 21 rigid
// bodies, 17 joints with DOF (the free pelvis root counted), 4 welds, 32 DOF.
// Masses, centres of mass and radii of gyration from Dumas, Cheze & Verriest
// 2007 (J Biomech 40:543-553, Table 2, males); segment lengths from the same
// table scaled linearly with stature (defaults 1.86 m, 72 kg: the paper's subject).
#ifndef MSYN_SKELETON_TABLE_H
#define MSYN_SKELETON_TABLE_H

#include <stddef.h>

#include "export.h"
#include "skeleton.h"

MSYN_BEGIN_DECLS

enum { MSYN_SKEL_BODIES = 21, MSYN_SKEL_JOINTS = 17, MSYN_SKEL_DOF = 32 };

/// Segment dimensions in metres (reference pose: standing, arms hanging, palms forward).
typedef struct msyn_skeleton_dims {
    double ankle_height;     ///< ankle joint centre above the sole
    double pelvis;           ///< hip joint centres up to L5/S1 (the root point)
    double hip_forward;      ///< hip joint centre ahead of L5/S1
    double abdomen, thorax;  ///< L5/S1 - T12/L1, T12/L1 - C7/T1
    double neck, head;       ///< C7/T1 - C1, C1 - vertex
    double shoulder_drop, shoulder_forward; ///< glenohumeral centre below / ahead of C7/T1
    // Limbs, [0] right and [1] left (equal by default; a mocap fit may differ).
    double hip_half_width[2];      ///< hip joint centre from the midline
    double shoulder_half_width[2]; ///< glenohumeral centre from the midline
    double shank[2], thigh[2];     ///< knee-ankle, hip-knee
    double upper_arm[2], forearm[2], hand[2];
    double foot[2], toes[2];       ///< ankle - metatarsal heads, metatarsal heads - toe tip
} msyn_skeleton_dims;

/// Dumas 2007 male dimensions scaled so the vertex is at stature (m).
msyn_skeleton_dims msyn_skeleton_dims_dumas(double stature);
/// Stature implied by dims (sole to vertex).
double msyn_skeleton_dims_stature(const msyn_skeleton_dims *d);
/// Angle of the rest foot vector (ankle to metatarsal heads) from straight down (rad), side 0 right.
double msyn_skeleton_foot_pitch(const msyn_skeleton_dims *d, int side);
/// Fill the 21 rows for dims and body mass (kg); 0 or MSYN_EINVAL with a message.
int msyn_skeleton_table(const msyn_skeleton_dims *dims, double mass,
                        msyn_body_spec out[MSYN_SKEL_BODIES], char *err, size_t err_len);
/// Build the default character (stature, mass) in world (0: own world); NULL with a message.
msyn_skeleton *msyn_skeleton_create_default(double stature, double mass, dWorldID world,
                                            char *err, size_t err_len);
/// Mass fraction of each row (sums to 1).
extern const double msyn_skeleton_mass_fraction[MSYN_SKEL_BODIES];
/// Names of the three muscle-driven DOF: right shoulder, elbow and wrist flexion,
/// then NULL (so it can be passed to msyn_skeleton_set_all_kinematic_except).
extern const char *const msyn_skeleton_flexion_dofs[4];

MSYN_END_DECLS

#endif
