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

// The external definition of the header's inline step.
extern inline void msyn_activation_step_with(const msyn_activation_params *p,
                                             const msyn_activation_step_factors *f, double u,
                                             double *e, double *a);

void msyn_activation_step(const msyn_activation_params *p, double u, double dt,
                          double *e, double *a)
{
    msyn_activation_step_factors f = msyn_activation_factors(p, dt);
    msyn_activation_step_with(p, &f, u, e, a);
}
