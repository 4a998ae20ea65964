#include "activation_filter.h"
#include "errors.h"

#include <math.h>
#include <stdlib.h>

int msyn_activation_filter_design(double te, double tau_ne, double tau_act,
                                  msyn_activation_filter *f)
{
    if (!(te > 0.0) || !(tau_ne > 0.0) || !(tau_act > 0.0) || !isfinite(te) ||
        !isfinite(tau_ne) || !isfinite(tau_act) || tau_ne == tau_act)
        return MSYN_EINVAL;
    double pn = exp(-te / tau_ne), pa = exp(-te / tau_act);
    double dt = tau_ne - tau_act;
    f->b1 = (tau_ne * (1.0 - pn) - tau_act * (1.0 - pa)) / dt;
    f->b0 = pn * pa + (tau_act * pn - tau_ne * pa) / dt;
    f->a1 = -(pn + pa);
    f->a0 = pn * pa;
    f->gain = (f->b1 + f->b0) / (1.0 + f->a1 + f->a0);
    return 0;
}

void msyn_activation_filter_apply(const msyn_activation_filter *f, const double *x,
                                  double *y, int n, int initial_rest)
{
    if (n <= 0)
        return;
    // State before the record: at rest (0) or in steady state at x[0].
    double x0 = initial_rest ? 0.0 : x[0];
    double c1 = x0 * f->gain, c2 = c1; // c(k-1), c(k-2), unnormalised
    double e1 = x0, e2 = x0;           // e(k-1), e(k-2)
    for (int k = 0; k < n; k++) {
        double xk = x[k];
        double c = -f->a1 * c1 - f->a0 * c2 + f->b1 * e1 + f->b0 * e2;
        c2 = c1;
        c1 = c;
        e2 = e1;
        e1 = xk;
        y[k] = c / f->gain;
    }
}
