// When an object moves: the time window over which a rigid object's markers
// move, e.g. a box while the hand carries it (it is still before it is lifted
// and after it is put down). Each frame's speed is the median, over the
// markers seen in the frames either side, of the central difference
// |p(f+1) - p(f-1)| / (2 / rate) (the median: one marker lost or swapped does
// not move the box); frames faster than the threshold are moving; still
// spells of up to bridge_s within motion are bridged; the window is the
// longest moving spell, from its first frame's time to its last frame's plus
// one frame. Units: the threshold is in the markers' units per second.
#ifndef MSYN_MOTION_WINDOW_H
#define MSYN_MOTION_WINDOW_H

#include <stddef.h>

#include "export.h"

MSYN_BEGIN_DECLS

/// xyz[m] is marker m's trajectory, n_frames x 3 (NaN where missing), frame f
/// at time f / rate. 0 with *t_on, *t_off (s), or MSYN_EINVAL with a message:
/// fewer than 3 frames, a rate or threshold not > 0, no marker seen, no
/// moving frame.
int msyn_motion_window(const double *const *xyz, int n_markers, int n_frames, double rate,
                       double speed_threshold, double bridge_s, double *t_on, double *t_off,
                       char *err, size_t err_len);

MSYN_END_DECLS

#endif
