// Tracking metrics reported at every pipeline stage.
#ifndef MSYN_METRICS_H
#define MSYN_METRICS_H

#include "export.h"

MSYN_BEGIN_DECLS

/// Coefficient of determination r^2 = 1 - SS_res/SS_tot of y against the reference
/// ref (n samples, strides in doubles); NAN if ref is constant.
double msyn_r2(const double *ref, int ref_stride, const double *y, int y_stride, int n);
/// Root-mean-square difference.
double msyn_rmse(const double *ref, int ref_stride, const double *y, int y_stride, int n);
/// Population variance (mean squared deviation from the mean) of n samples.
double msyn_variance(const double *x, int stride, int n);
/// Pearson correlation of x and y; NAN if either is constant.
double msyn_correlation(const double *x, int x_stride, const double *y, int y_stride, int n);

MSYN_END_DECLS

#endif
