#include "activation.h"

#include <math.h>

msyn_activation_params msyn_default_activation_params(void)
{
    return (msyn_activation_params){.tau_ne = 0.001, .tau_act = 0.05, .tau_deact = 0.05};
}

msyn_activation_step_factors msyn_activation_factors(const msyn_activation_params *p, double dt)
{
    return (msyn_activation_step_factors){.p_ne = exp(-dt / p->tau_ne),
                                          .p_act = exp(-dt / p->tau_act),
                                          .p_deact = exp(-dt / p->tau_deact),
                                          .dt = dt};
}

void msyn_activation_step_with(const msyn_activation_params *p,
                               const msyn_activation_step_factors *f, double u, double *e,
                               double *a)
{
    double e0 = *e, a0 = *a;
    double tn = p->tau_ne, d = e0 - u, pn = f->p_ne;
    // Branch of eq. 11 by where e ends the step relative to a: right at e == a
    // (e.g. after a long hold) it follows the direction e is moving in.
    int act = u + d * pn >= a0;
    double ta = act ? p->tau_act : p->tau_deact, pa = act ? f->p_act : f->p_deact;
    // a' + a/ta = e(t)/ta with e(t) = u + d exp(-t/tn)
    double a1;
    if (fabs(tn - ta) > 1e-12 * ta) {
        double k = d * tn / (tn - ta);
        a1 = u + k * pn + (a0 - u - k) * pa;
    } else {
        a1 = u + (a0 - u) * pa + d * (f->dt / ta) * pa;
    }
    *e = u + d * pn;
    *a = a1;
}

void msyn_activation_step(const msyn_activation_params *p, double u, double dt,
                          double *e, double *a)
{
    msyn_activation_step_factors f = msyn_activation_factors(p, dt);
    msyn_activation_step_with(p, &f, u, e, a);
}
