#include "musculotendon.h"

double msyn_mt_length(const msyn_mt_params *p, double q)
{
    return p->l_rest + p->l_tendon - p->moment_arm * (q - p->q_rest);
}

double msyn_fiber_length(const msyn_mt_params *p, double q)
{
    return msyn_mt_length(p, q) - p->l_tendon;
}

double msyn_fiber_velocity(const msyn_mt_params *p, double qdot)
{
    return -p->moment_arm * qdot;
}

double msyn_muscle_force(const msyn_mt_params *p, double a, double l_m, double dl_m)
{
    double l = l_m / p->l_opt;
    double v = dl_m / (p->v_max * p->l_opt);
    if (p->tables && p->curves == MSYN_CURVES_DEGROOTE2016)
        return (msyn_lut_fp(p->tables, l) +
                a * msyn_lut_fl(p->tables, l) * msyn_lut_fv(p->tables, v)) * p->f0;
    return (msyn_curve_fp(p->curves, l) +
            a * msyn_curve_fl(p->curves, l) * msyn_curve_fv(p->curves, v)) * p->f0;
}

msyn_mt_output msyn_mt_evaluate(const msyn_mt_params *p, double a, double q, double qdot)
{
    msyn_mt_output o;
    o.fiber_length = msyn_fiber_length(p, q);
    o.fiber_velocity = msyn_fiber_velocity(p, qdot);
    o.force = msyn_muscle_force(p, a, o.fiber_length, o.fiber_velocity);
    o.torque = o.force * p->moment_arm;
    return o;
}
