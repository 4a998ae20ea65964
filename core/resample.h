// Resampling with smooth derivatives: a natural cubic spline through the
// samples (C2, so q and qdot are continuous; qdot is the spline's exact
// derivative, not a finite difference). Used to bring 120 Hz mocap to the
// simulation rate. Outside [t0, tn] the end values are held and qdot = 0.
#ifndef MSYN_RESAMPLE_H
#define MSYN_RESAMPLE_H

#include "export.h"

MSYN_BEGIN_DECLS

/// Second derivatives m2[n] of the natural spline through (t[i], y[i]), t strictly
/// increasing, n >= 2; 0 or MSYN_EINVAL / MSYN_ENOMEM.
int msyn_spline_init(const double *t, const double *y, int n, double *m2);
/// Value and derivative (dy may be NULL) at x of the spline from msyn_spline_init.
double msyn_spline_eval(const double *t, const double *y, const double *m2, int n, double x,
                        double *dy);
/// Resample y(t) (n_in points) at t_out (n_out points): values y_out, derivatives dy_out (may be NULL).
int msyn_resample_cubic(const double *t, const double *y, int n_in, const double *t_out, int n_out,
                        double *y_out, double *dy_out);
/// Rate at the first of n uniform samples y[0], y[stride], ... (period h): the
/// slope at t = 0 of the least-squares quadratic through the first min(n, window)
/// samples (a Savitzky-Golay end-point derivative). Over 11 samples with 0.5 deg
/// of noise at 100 Hz its SD is 18 deg/s, where the first difference's is 71.
/// n >= 2; with 2 samples it is their difference.
double msyn_start_rate(const double *y, int stride, int n, double h, int window);

MSYN_END_DECLS

#endif
