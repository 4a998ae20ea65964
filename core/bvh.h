// BVH motion files (Biovision hierarchy): the joint tree with offsets and
// channels, then one line of channel values per frame. Any channel order and
// count per joint (position and rotation channels, up to 6), any rotation
// order. Pure: no ODE. Angles are degrees in the file, radians in the API.
#ifndef MSYN_BVH_H
#define MSYN_BVH_H

#include <stddef.h>

#include "export.h"

MSYN_BEGIN_DECLS

enum { MSYN_BVH_NAME = 64, MSYN_BVH_MAX_CHANNELS = 6 };

/// Channel kinds: translation or rotation about the BVH frame's X, Y, Z.
typedef enum msyn_bvh_channel {
    MSYN_BVH_XPOS, MSYN_BVH_YPOS, MSYN_BVH_ZPOS, MSYN_BVH_XROT, MSYN_BVH_YROT, MSYN_BVH_ZROT
} msyn_bvh_channel;

/// One ROOT or JOINT (End Sites are folded into their joint).
typedef struct msyn_bvh_joint {
    char name[MSYN_BVH_NAME];
    int parent;                 ///< index of the parent joint, -1 for the root
    double offset[3];           ///< from the parent joint, file length units
    int n_channels;             ///< 0..6
    msyn_bvh_channel channel[MSYN_BVH_MAX_CHANNELS];
    int first_channel;          ///< column of channel[0] in a frame row
    int has_end;                ///< 1 if the joint has an End Site
    double end_offset[3];       ///< End Site offset from this joint
    int line;                   ///< line of the JOINT/ROOT keyword
} msyn_bvh_joint;

/// A parsed file.
typedef struct msyn_bvh {
    int n_joints, n_channels, n_frames;
    double frame_time;          ///< seconds per frame, > 0
    msyn_bvh_joint *joint;      ///< parents come before children
    double *motion;             ///< n_frames x n_channels values as in the file (degrees for rotations)
} msyn_bvh;

/// Read and validate a BVH file: 0, or MSYN_EIO/MSYN_EPARSE with "FILE:LINE: ..." in err.
int msyn_bvh_read(const char *path, msyn_bvh *bvh, char *err, size_t err_len);
/// Parse BVH text; name is used in messages.
int msyn_bvh_parse(const char *text, const char *name, msyn_bvh *bvh, char *err, size_t err_len);
/// Free everything the file owns and zero it.
void msyn_bvh_free(msyn_bvh *bvh);
/// Index of the joint with this name, or -1.
int msyn_bvh_find(const msyn_bvh *bvh, const char *name);
/// Local rotation (row-major 3x3, parent <- joint) of joint j at frame f: the
/// product of its rotation channels in file order.
void msyn_bvh_local_rotation(const msyn_bvh *bvh, int f, int j, double rot[9]);
/// Forward kinematics of frame f in file units and axes: pos[3*j] joint origins,
/// rot[9*j] global joint rotations, end[3*j] End Site positions (NULL to skip).
void msyn_bvh_fk(const msyn_bvh *bvh, int f, double *pos, double *rot, double *end);

MSYN_END_DECLS

#endif
