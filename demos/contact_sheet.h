// Contact sheet of a motion: a row of side views and a row of front views of
// the character at a few key frames, segments drawn as shaded round-capped
// strokes (capsules) with cairo, written as PNG through a temporary file.
#ifndef MSYN_CONTACT_SHEET_H
#define MSYN_CONTACT_SHEET_H

#include <stddef.h>

/// One segment to draw: end points (world, m, z up), radius (m), colour group.
typedef struct msyn_sheet_segment {
    double a[3], b[3];
    double radius;
    int group; ///< 0 trunk/head, 1 right side, 2 left side
} msyn_sheet_segment;

/// One key frame: its time and segments.
typedef struct msyn_sheet_frame {
    double time;
    const msyn_sheet_segment *seg;
    int n_seg;
} msyn_sheet_frame;

/// Draw frames side by side: the top row seen along -side_axis (the
/// character's mean left, so forward points right), the bottom row along
/// forward_axis (facing the viewer); both unit, horizontal. 0 or MSYN_EIO.
int msyn_contact_sheet(const char *path, const char *title, const msyn_sheet_frame *frames,
                       int n_frames, const double forward_axis[3], char *err, size_t err_len);

#endif
