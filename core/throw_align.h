// Cutting repeated movements out of a concatenated record and averaging them
// on a normalised time base: how the pipeline turns synergy coefficients
// extracted from many throws into one C_init(t) for the throw it replays.
// Activity s(t) = sum of the channels, smoothed; a throw is a stretch where s
// stays above a fraction of its maximum (shorter dips are bridged); the cut
// between two throws is the middle of the quiet gap between them.
#ifndef MSYN_THROW_ALIGN_H
#define MSYN_THROW_ALIGN_H

#include "export.h"

MSYN_BEGIN_DECLS

/// How throws are found.
typedef struct msyn_segment_def {
    double threshold;  ///< activity above threshold * max is "active" (0.1)
    int smooth;        ///< moving-average width in samples (1: none)
    int min_gap;       ///< quiet stretches shorter than this (samples) are bridged
    int min_length;    ///< active stretches shorter than this are dropped
} msyn_segment_def;

/// Find throws in C (n_ch x n, row-major: C[j * n + t]); start/end (exclusive)
/// sample indices into arrays of max entries. Returns the count (0 if none), or
/// a negative MSYN_E* code.
int msyn_segment_throws(const double *C, int n_ch, int n, const msyn_segment_def *d, int *start,
                        int *end, int max);

/// Mean of segments [start[i], end[i]) of C, each resampled linearly onto m
/// points spanning it: out is m x n_ch (row k = normalised time k/(m-1)).
int msyn_average_segments(const double *C, int n_ch, int n, const int *start, const int *end,
                          int n_seg, int m, double *out);

MSYN_END_DECLS

#endif
