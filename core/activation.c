#include "activation.h"

#include <math.h>

msyn_activation_params msyn_default_activation_params(void)
{
    return (msyn_activation_params){.tau_ne = 0.001, .tau_act = 0.05, .tau_deact = 0.05};
}

void msyn_activation_step(const msyn_activation_params *p, double u, double dt,
                          double *e, double *a)
{
    double e0 = *e, a0 = *a;
    double tn = p->tau_ne;
    double d = e0 - u;
    double pn = exp(-dt / tn);
    // Branch of eq. 11 by where e ends the step relative to a: right at e == a
    // (e.g. after a long hold) it follows the direction e is moving in.
    double ta = u + d * pn >= a0 ? p->tau_act : p->tau_deact;
    double pa = exp(-dt / ta);
    // a' + a/ta = e(t)/ta with e(t) = u + d exp(-t/tn)
    double a1;
    if (fabs(tn - ta) > 1e-12 * ta) {
        double k = d * tn / (tn - ta);
        a1 = u + k * pn + (a0 - u - k) * pa;
    } else {
        a1 = u + (a0 - u) * pa + d * (dt / ta) * pa;
    }
    *e = u + d * pn;
    *a = a1;
}
