// Marker maps and the right arm's joint angles from a C3D recording: a JSON
// map names which of the file's point labels is each landmark (STER, XIPH, C7
// or T1, T8 or T10, AC, EL, EM, RS, US, MCP2, MCP5, optionally GH), so any lab's marker names
// work; the landmarks' gaps are filled by cubic splines up to max_gap frames
// (core/isb_angles.h), and every frame's arm angles and the thorax's
// orientation in the lab follow.
//
// {"markers": {"STER": "Daphnee:STER", ...}, "max_gap_frames": 10,
//  "gh_below_ac_m": 0.05, "lab_up": "+Z"}
#ifndef MSYN_MARKER_MAP_H
#define MSYN_MARKER_MAP_H

#include <stddef.h>

#include "c3d.h"
#include "export.h"
#include "isb_angles.h"

MSYN_BEGIN_DECLS

enum { MSYN_MARKER_MAP_MAX_GAP = 10 };

/// A marker map.
typedef struct msyn_marker_map {
    char label[MSYN_LM_COUNT]
              [MSYN_C3D_LABEL]; ///< point label of each landmark; "" = not given (GH only)
    int max_gap;                ///< longest run of missing frames filled (default 10)
    double gh_below_ac;         ///< GH centre below AC along the thorax's long axis, m (default 0.05)
    int lab_up;                 ///< the lab's vertical axis: 1 = +Y, 2 = +Z (default)
} msyn_marker_map;

/// Read a JSON marker map: 0, or MSYN_EIO / MSYN_EPARSE / MSYN_EINVAL with
/// "FILE: FIELD: ..." in err.
int msyn_marker_map_read(const char *path, msyn_marker_map *map, char *err, size_t err_len);

/// The arm's motion from markers, one row per C3D frame.
typedef struct msyn_arm_motion {
    int n;        ///< frames
    double rate;  ///< frames per second
    double *q;    ///< n x MSYN_ISB_DOF angles (rad), msyn_isb_dof_names order
    double *root; ///< n x 3: the thorax's yaw z, pitch y, roll x in the lab (rad, R = Rz Ry Rx)
    int filled[MSYN_LM_COUNT]; ///< samples filled by the spline, per landmark
} msyn_arm_motion;

/// Angles from c3d through map (names map_path and c3d_path in messages): 0, or
/// MSYN_EINVAL naming the landmark, its label and, for a gap too long to fill,
/// the frames (1-based, as the file counts them); MSYN_ENOMEM.
int msyn_arm_motion_from_c3d(const msyn_c3d *c3d, const msyn_marker_map *map, const char *c3d_path,
                             const char *map_path, msyn_arm_motion *out, char *err, size_t err_len);
/// Free the motion's arrays and zero it.
void msyn_arm_motion_free(msyn_arm_motion *m);

MSYN_END_DECLS

#endif
