// Pictures of a throw (cairo, side view): one PNG per captured sample with the
// skeleton, the ball, its path so far and the target mat, and a strip that
// overlays a few poses with the whole ball path; the same frames as a looping
// animated GIF (giflib).
#ifndef MSYN_THROW_FRAMES_H
#define MSYN_THROW_FRAMES_H

#include <stddef.h>

#include "skel_throw.h"

enum { MSYN_FRAMES_MAX = 400, MSYN_FRAME_SEGS = 32 };

/// Captured samples of one throw (fill by setting on_sample = msyn_frames_capture).
typedef struct msyn_frames {
    int n, n_seg;
    double time[MSYN_FRAMES_MAX];
    double seg[MSYN_FRAMES_MAX][MSYN_FRAME_SEGS][4]; ///< side-view (u0, z0, u1, z1) per segment
    double radius[MSYN_FRAME_SEGS];
    int right[MSYN_FRAME_SEGS];
    double ball[MSYN_FRAMES_MAX][2];  ///< side-view ball centre
    double ball_radius, target_u, target_radius, t_from;
} msyn_frames;

/// on_sample hook for msyn_skel_throw: records the pose and ball from t_from on.
void msyn_frames_capture(void *ctx, const msyn_skel_throw *s, double t);
/// Write DIR/frame_NNN.png (every `every`th sample), strip_path and gif_path (the
/// same frames, at their real pace, looping); a NULL path is skipped. 0 or MSYN_EIO.
int msyn_frames_write(const msyn_frames *f, const char *dir, int every, const char *strip_path,
                      const char *gif_path, const char *title, char *err, size_t err_len);

#endif
