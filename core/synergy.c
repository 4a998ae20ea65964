#include "synergy.h"

// A 6 x 5 product per step: a plain loop beats a BLAS call's overhead here.
void msyn_synergy_map(const double *W, int m, int n, const double *c, double *a)
{
    for (int i = 0; i < m; i++) {
        double s = 0.0;
        for (int j = 0; j < n; j++)
            s += W[i * n + j] * c[j];
        a[i] = s < 0.0 ? 0.0 : s > 1.0 ? 1.0 : s;
    }
}
