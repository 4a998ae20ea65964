#include "adapt.h"
#include "activation_filter.h"

#include <math.h>
#include <nlopt.h>
#include <stdlib.h>
#include <string.h>

msyn_adapt_options msyn_default_adapt_options(void)
{
    return (msyn_adapt_options){.input = MSYN_INPUT_ACTIVATION, .w_rate = 0.0, .w_init = 0.0,
                                .w_effort = 0.0, .horizon = 1, .max_evals = 200, .xtol_abs = 1e-4, .filter = 1,
                                .tau_ne = 0.001, .tau_act = 0.05};
}

typedef struct interval {
    msyn_throw_sim *sim;
    const msyn_model *model;
    msyn_state *state;
    const msyn_adapt_options *opt;
    const double *c_init, *c_prev;
    int k;          // the interval being chosen
    double period;
    int evals;
} interval;

// Flexion error at the end of interval k (angles q, rates from the hinges).
static double tracking_error(const interval *iv, int k, const double *q)
{
    const msyn_throw_def *d = &iv->sim->def;
    const double *goal = d->target + 3 * (k + 1);
    int k0 = k, k2 = k + 2 < d->n_target ? k + 2 : k + 1;
    double j = 0.0;
    for (int i = 0; i < 3; i++) {
        if (!iv->sim->muscle_driven[i])
            continue;
        double e = q[i] - goal[i], er = 0.0;
        if (iv->opt->w_rate > 0.0) { // the target's rate at the interval's end (central)
            double qd_goal = (d->target[3 * k2 + i] - d->target[3 * k0 + i]) / ((k2 - k0) * iv->period);
            double qd = dJointGetHingeAngleRate(d->skeleton->dof_joint[d->flexion_dof[i]]);
            er = iv->opt->w_rate * iv->period * (qd - qd_goal);
        }
        j += iv->opt->squared ? e * e + er * er : fabs(e) + fabs(er);
    }
    return j;
}

static double cost(unsigned n, const double *c, double *grad, void *data)
{
    (void)grad;
    interval *iv = data;
    const msyn_adapt_options *o = iv->opt;
    msyn_throw_sim_restore(iv->sim, iv->state);
    double q[3], j = 0.0;
    iv->evals++;
    int last = iv->sim->def.n_target - 2, h_end = iv->k + (o->horizon > 1 ? o->horizon : 1) - 1;
    for (int k = iv->k; k <= h_end && k <= last; k++) {
        if (msyn_throw_sim_interval(iv->sim, iv->model, iv->state, c, o->input, q))
            return 1e6;
        j += tracking_error(iv, k, q);
    }
    for (unsigned i = 0; i < n; i++) {
        double dc = c[i] - iv->c_init[i], ds = c[i] - iv->c_prev[i];
        j += o->w_init * dc * dc + o->w_effort * c[i] * c[i] + o->w_smooth * ds * ds;
    }
    return isfinite(j) ? j : 1e6;
}

int msyn_adapt(msyn_throw_sim *sim, const msyn_model *model, msyn_state *state,
               const double *C_init, double *C_out, const msyn_adapt_options *opt,
               msyn_adapt_result *res, char *err, size_t n)
{
    memset(res, 0, sizeof *res);
    const msyn_throw_def *d = &sim->def;
    int N = model->n_synergies, T = d->n_target;
    if (N < 1 || N > 32)
        return msyn_fail(err, n, MSYN_EINVAL, "adapt: %d synergies (1..32)", N);
    double lo[32], hi[32], x[32];
    for (int i = 0; i < N; i++)
        lo[i] = 0.0, hi[i] = 1.0;
    nlopt_opt o = nlopt_create(NLOPT_LN_BOBYQA, (unsigned)N);
    if (!o)
        return msyn_fail(err, n, MSYN_ENOMEM, "adapt: cannot create the optimizer");
    interval iv = {.sim = sim, .model = model, .state = state, .opt = opt,
                   .period = d->target_time[1] - d->target_time[0]};
    nlopt_set_lower_bounds(o, lo);
    nlopt_set_upper_bounds(o, hi);
    nlopt_set_min_objective(o, cost, &iv);
    nlopt_set_maxeval(o, opt->max_evals);
    nlopt_set_xtol_abs1(o, opt->xtol_abs);
    nlopt_set_initial_step1(o, 0.05);
    msyn_throw_sim_reset(sim, model, state, C_init, opt->input);
    int rc = 0;
    for (int k = 0; k + 1 < T && !rc; k++) {
        const double *ci = C_init + (size_t)k * (size_t)N;
        iv.c_init = ci;
        iv.c_prev = k ? C_out + (size_t)(k - 1) * (size_t)N : ci;
        iv.k = k;
        // start from the previous interval's answer (or C_init), kept inside the box
        for (int i = 0; i < N; i++)
            x[i] = fmin(1.0, fmax(0.0, k ? C_out[(size_t)(k - 1) * (size_t)N + (size_t)i] : ci[i]));
        msyn_throw_sim_save(sim, state);
        double f;
        nlopt_result r = nlopt_optimize(o, x, &f);
        if (r < 0 && r != NLOPT_ROUNDOFF_LIMITED) {
            rc = msyn_fail(err, n, MSYN_EOPTIM, "adapt: NLopt failed (%d) at interval %d", (int)r, k);
            break;
        }
        memcpy(C_out + (size_t)k * (size_t)N, x, sizeof(double) * (size_t)N);
        res->cost += f;
        // advance for real with the chosen c
        msyn_throw_sim_restore(sim, state);
        double q[3];
        if (msyn_throw_sim_interval(sim, model, state, x, opt->input, q))
            rc = msyn_fail(err, n, MSYN_EDIVERGED, "adapt: diverged at t = %.3f s",
                           d->target_time[k + 1]);
        if (opt->progress)
            opt->progress(opt->progress_ctx, k, T - 1, f);
    }
    nlopt_destroy(o);
    res->evals = iv.evals;
    if (rc)
        return rc;
    memcpy(C_out + (size_t)(T - 1) * (size_t)N, C_out + (size_t)(T - 2) * (size_t)N,
           sizeof(double) * (size_t)N);
    if (opt->filter &&
        msyn_filter_coeffs(C_out, T, N, iv.period, opt->tau_ne, opt->tau_act))
        return msyn_fail(err, n, MSYN_EINVAL, "adapt: bad filter time constants");
    return 0;
}

int msyn_filter_coeffs(double *C, int n, int N, double te, double tau_ne, double tau_act)
{
    msyn_activation_filter f;
    int rc = msyn_activation_filter_design(te, tau_ne, tau_act, &f);
    if (rc)
        return rc;
    double *col = malloc(sizeof(double) * (size_t)n);
    if (!col)
        return MSYN_ENOMEM;
    for (int j = 0; j < N; j++) {
        for (int k = 0; k < n; k++)
            col[k] = C[(size_t)k * (size_t)N + (size_t)j];
        msyn_activation_filter_apply(&f, col, col, n, 0);
        for (int k = 0; k < n; k++)
            C[(size_t)k * (size_t)N + (size_t)j] = col[k];
    }
    free(col);
    return 0;
}
