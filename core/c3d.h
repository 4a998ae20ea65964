// C3D motion-capture files (c3d.org): the 512-byte header, the parameter
// section (groups and parameters of every type: char, byte, int16, float,
// scalars and arrays of up to 7 dimensions; LABELS2, SCALE2, ... continuation
// parameters joined), 3-D points in integer (times POINT:SCALE) or float
// storage with their residuals (a negative residual word = an invalid sample,
// read as NaN), analog channels scaled per channel ((raw - OFFSET) * SCALE *
// ANALOG:GEN_SCALE; ANALOG:FORMAT UNSIGNED honoured), several analog samples
// per 3-D frame, the three processor types (Intel; DEC, whose VAX floats are
// converted; MIPS, big-endian), TRIAL:ACTUAL_START/END_FIELD for files of more
// than 65 535 frames, and events (the EVENT group, else the header's).
// Pure C, no ODE; read from a file or from memory.
#ifndef MSYN_C3D_H
#define MSYN_C3D_H

#include <stddef.h>

#include "export.h"

MSYN_BEGIN_DECLS

enum { MSYN_C3D_NAME = 64, MSYN_C3D_LABEL = 64, MSYN_C3D_MAX_DIMS = 7 };

/// Processor type of the parameter section (byte 4 minus 83).
typedef enum msyn_c3d_processor {
    MSYN_C3D_INTEL = 1, ///< little-endian integers, IEEE floats
    MSYN_C3D_DEC = 2,   ///< little-endian integers, DEC (VAX F) floats
    MSYN_C3D_MIPS = 3   ///< big-endian integers and IEEE floats
} msyn_c3d_processor;

/// Parameter data types as the file codes them.
typedef enum msyn_c3d_type {
    MSYN_C3D_CHAR = -1,
    MSYN_C3D_BYTE = 1,
    MSYN_C3D_INT16 = 2,
    MSYN_C3D_FLOAT = 4
} msyn_c3d_type;

/// One parameter (names upper-case, as C3D compares them).
typedef struct msyn_c3d_param {
    char group[MSYN_C3D_NAME], name[MSYN_C3D_NAME];
    msyn_c3d_type type;
    int n_dims;                  ///< 0 for a scalar
    int dims[MSYN_C3D_MAX_DIMS]; ///< first dimension varies fastest
    long count;                  ///< number of elements (1 for a scalar, 0 if a dimension is 0)
    double *num;                 ///< count numbers (byte unsigned, int16 signed), NULL for char
    char *text;                  ///< char data: count bytes + NUL, NULL otherwise
    char *description;
    long offset; ///< byte offset of the parameter's record in the file
} msyn_c3d_param;

/// One event.
typedef struct msyn_c3d_event {
    char label[MSYN_C3D_LABEL];
    char context[MSYN_C3D_LABEL]; ///< "Left", "Right", "General" (EVENT:CONTEXTS), "" from the header
    double time;                  ///< seconds
} msyn_c3d_event;

/// A parsed file. points[(f * n_points + p) * 3 + k] (file units, NaN where
/// invalid), residual[f * n_points + p] (file units, -1 where invalid),
/// analog[s * n_analog + a] for sample s = f * analog_per_frame + i.
typedef struct msyn_c3d {
    msyn_c3d_processor processor;
    int n_params;
    msyn_c3d_param *param;
    int n_points, n_frames;
    int first_frame;    ///< number of the first frame in the file (1-based, 32-bit)
    double point_rate;  ///< frames per second
    double point_scale; ///< POINT:SCALE (negative: float storage)
    int float_storage;
    char point_units[MSYN_C3D_LABEL];
    char (*point_label)[MSYN_C3D_LABEL];
    double *points, *residual;
    int n_analog, analog_per_frame;
    double analog_rate; ///< point_rate * analog_per_frame
    char (*analog_label)[MSYN_C3D_LABEL];
    char (*analog_units)[MSYN_C3D_LABEL];
    double *analog;
    int n_events;
    msyn_c3d_event *event;
} msyn_c3d;

/// Read a C3D file: 0, or MSYN_EIO / MSYN_EPARSE / MSYN_ENOMEM with
/// "FILE: byte N: ..." or "FILE: parameter GROUP:NAME: ..." in err.
int msyn_c3d_read(const char *path, msyn_c3d *c3d, char *err, size_t err_len);
/// Parse a C3D image in memory (name is used in messages); as msyn_c3d_read.
int msyn_c3d_parse(const void *data, size_t size, const char *name, msyn_c3d *c3d, char *err,
                   size_t err_len);
/// Free everything the file owns and zero it.
void msyn_c3d_free(msyn_c3d *c3d);
/// The parameter GROUP:NAME (case-insensitive), or NULL.
const msyn_c3d_param *msyn_c3d_param_find(const msyn_c3d *c3d, const char *group, const char *name);
/// Index of the point labelled label, or -1. A label matches exactly or, failing
/// that, after its subject prefix ("Daphnee:STER" answers "STER"), if only one does.
int msyn_c3d_find_point(const msyn_c3d *c3d, const char *label);
/// Index of the analog channel labelled label (exactly), or -1.
int msyn_c3d_find_analog(const msyn_c3d *c3d, const char *label);
/// Copy the trajectory of point label into xyz (n_frames x 3, NaN where missing):
/// 0, or MSYN_EINVAL naming the label.
int msyn_c3d_marker(const msyn_c3d *c3d, const char *label, double *xyz, char *err, size_t err_len);
/// Copy analog channel label into out (n_frames * analog_per_frame samples):
/// 0, or MSYN_EINVAL naming the label.
int msyn_c3d_analog_channel(const msyn_c3d *c3d, const char *label, double *out, char *err,
                            size_t err_len);

MSYN_END_DECLS

#endif
