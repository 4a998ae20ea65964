// The right arm's motion from markers (models/marker_map.h) written as
// `msyn pipeline` reads it: TARGET.csv (time_s, shoulder/elbow/wrist
// flexion, degrees) and optionally K.csv (the thorax's yaw, pitch, roll in
// the lab and the arm's other DOF, degrees), one row per C3D frame, time 0 at
// the first. Shared by `msyn angles` and `msyn demo --real`.
#ifndef MSYN_ANGLES_CSV_H
#define MSYN_ANGLES_CSV_H

#include "marker_map.h"

/// Write target (and kin if non-NULL); an exit status, messages as "msyn CMD: ...".
int msyn_angles_write(const msyn_arm_motion *mo, const char *target, const char *kin,
                      const char *cmd);

#endif
