// The discrete activation filter (paper eqs. 14-17): zero-order-hold
// discretisation of 1/((1 + tau_act p)(1 + tau_ne p)) at sampling period Te,
//   c(k) = -a1 c(k-1) - a0 c(k-2) + b1 e(k-1) + b0 e(k-2),  then c / K.
#ifndef MSYN_ACTIVATION_FILTER_H
#define MSYN_ACTIVATION_FILTER_H

#include "export.h"

MSYN_BEGIN_DECLS

/// Coefficients of eq. 15 and the static gain K of eq. 17.
typedef struct msyn_activation_filter {
    double b1, b0, a1, a0, gain;
} msyn_activation_filter;

/// Coefficients for period te and time constants tau_ne != tau_act (seconds).
/// Returns 0, or a negative MSYN_E* code if an argument is not positive/finite.
int msyn_activation_filter_design(double te, double tau_ne, double tau_act,
                                  msyn_activation_filter *f);

/// Filter n samples of x (stride 1) into y (may alias x), normalised by K.
/// The signal is taken as constant at x[0] before the record (zero initial
/// state if x[0] == 0 is wanted: pass initial_rest = 1).
void msyn_activation_filter_apply(const msyn_activation_filter *f, const double *x,
                                  double *y, int n, int initial_rest);

MSYN_END_DECLS

#endif
