// Activation dynamics (paper eq. 11): excitation u -> neural state e -> activation a.
//   de/dt = (u - e)/tau_ne,  da/dt = (e - a)/tau_act if e >= a else (e - a)/tau_deact
#ifndef MSYN_ACTIVATION_H
#define MSYN_ACTIVATION_H

#include <math.h>

#include "export.h"

MSYN_BEGIN_DECLS

/// Time constants of eq. 11 (seconds).
typedef struct msyn_activation_params {
    double tau_ne;    ///< neural excitation time constant (default 1 ms)
    double tau_act;   ///< activation time constant (default 50 ms)
    double tau_deact; ///< deactivation time constant (default 50 ms)
} msyn_activation_params;

/// The design's defaults: tau_ne = 1 ms, tau_act = tau_deact = 50 ms.
msyn_activation_params msyn_default_activation_params(void);

/// Decay factors of one step of length dt, shared by every muscle of a model.
typedef struct msyn_activation_step_factors {
    double p_ne, p_act, p_deact; ///< exp(-dt/tau) for each time constant
    double dt;
} msyn_activation_step_factors;

/// The factors for step dt (three exp calls, once per step rather than per muscle).
msyn_activation_step_factors msyn_activation_factors(const msyn_activation_params *p, double dt);

/// msyn_activation_step with precomputed factors (an inline definition: the
/// muscle layer calls it per muscle per step; the external one is in activation.c).
inline void msyn_activation_step_with(const msyn_activation_params *p,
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

/// Advance (e, a) by dt with u held constant over the step.
/// Exact solution of the linear system for the time constant chosen by the
/// sign of e(t + dt) - a(t) (an exponential integrator): unconditionally stable,
/// exact whenever tau_act == tau_deact or e - a keeps its sign over the step.
void msyn_activation_step(const msyn_activation_params *p, double u, double dt,
                          double *e, double *a);

MSYN_END_DECLS

#endif
