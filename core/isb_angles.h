// Right-arm joint angles from skin-marker landmarks, ISB style (Wu et al. 2005,
// J Biomech 38:981-992): thorax, humerus, forearm and hand frames built from
// named landmarks, then split into the skeleton's hinge angles (README "Joint
// angles from markers" gives every definition and where it departs from ISB).
// The glenohumeral centre is the GH landmark if one is given, else the AC
// landmark moved gh_below_ac metres down the thorax's long axis. Gap filling by
// natural cubic splines over short runs of missing samples. Pure math, no ODE.
#ifndef MSYN_ISB_ANGLES_H
#define MSYN_ISB_ANGLES_H

#include <stddef.h>

#include "export.h"

MSYN_BEGIN_DECLS

/// Landmarks (ISB names). GH is optional (estimated from AC when absent).
typedef enum msyn_landmark {
    MSYN_LM_STER, ///< incisura jugularis (IJ)
    MSYN_LM_XIPH, ///< processus xiphoideus (PX)
    MSYN_LM_C7,   ///< spinous process of C7 (or T1)
    MSYN_LM_T8,   ///< spinous process of T8 (or T10)
    MSYN_LM_AC,   ///< acromioclavicular joint (dorsal)
    MSYN_LM_EL,   ///< lateral epicondyle
    MSYN_LM_EM,   ///< medial epicondyle
    MSYN_LM_RS,   ///< radial styloid
    MSYN_LM_US,   ///< ulnar styloid
    MSYN_LM_MCP2, ///< head of the 2nd metacarpal
    MSYN_LM_MCP5, ///< head of the 5th metacarpal
    MSYN_LM_GH,   ///< glenohumeral rotation centre (optional)
    MSYN_LM_COUNT
} msyn_landmark;

/// Landmark names as a marker map spells them ("STER", ..., "GH").
extern const char *const msyn_landmark_names[MSYN_LM_COUNT];

/// The seven right-arm DOF the angles give, in this order, named as the skeleton's.
enum {
    MSYN_ISB_SH_ABD,
    MSYN_ISB_SH_FLEX,
    MSYN_ISB_SH_ROT,
    MSYN_ISB_EL_FLEX,
    MSYN_ISB_EL_PRON,
    MSYN_ISB_WR_FLEX,
    MSYN_ISB_WR_DEV,
    MSYN_ISB_DOF
};
extern const char *const msyn_isb_dof_names[MSYN_ISB_DOF];

/// Segment frames (columns x forward, y left, z up: the skeleton's axes, so all
/// are the identity in the reference pose) of thorax, humerus, forearm, hand,
/// in the landmarks' coordinates. lm: MSYN_LM_COUNT x 3; has_gh: lm[GH] is
/// given. 0, or -1 if landmarks coincide (a frame is undefined).
int msyn_isb_frames(const double *lm, int has_gh, double gh_below_ac, double thorax[9],
                    double humerus[9], double forearm[9], double hand[9]);
/// The seven arm angles (rad) of one frame; prev (or NULL): the previous
/// frame's, to unwrap the angles continuous. 0 or -1 as msyn_isb_frames.
int msyn_isb_arm_angles(const double *lm, int has_gh, double gh_below_ac, const double *prev,
                        double q[MSYN_ISB_DOF]);
/// Fill runs of NaN in y[0], y[stride], ... (n samples) by a natural cubic spline
/// through every valid sample (sample index as time). A run longer than
/// max_gap, or touching either end, is not filled: the call returns -1 with
/// the run's first sample and length in *gap_first, *gap_len (0 if none).
/// Fewer than 2 valid samples: -1 with the whole series as the run.
int msyn_fill_gaps(double *y, int n, int stride, int max_gap, int *gap_first, int *gap_len);

MSYN_END_DECLS

#endif
