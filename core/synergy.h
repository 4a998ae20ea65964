// Synergy mapping (paper eq. 1): activations A = W C, clipped to [0, 1].
#ifndef MSYN_SYNERGY_H
#define MSYN_SYNERGY_H

#include "export.h"

MSYN_BEGIN_DECLS

/// a[i] = clamp(sum_j W[i*n + j] c[j], 0, 1) for i < m; W is m x n, row-major.
void msyn_synergy_map(const double *W, int m, int n, const double *c, double *a);

MSYN_END_DECLS

#endif
