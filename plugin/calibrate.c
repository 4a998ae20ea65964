#include "calibrate.h"

#include <math.h>
#include <nlopt.h>
#include <stdlib.h>
#include <string.h>

msyn_calibrate_options msyn_default_calibrate_options(void)
{
    return (msyn_calibrate_options){.mode = MSYN_CALIBRATE_JOINT, .f0_range = {0.25, 4.0},
                                    .r_range = {0.5, 2.0}, .q_rest_span = M_PI / 2,
                                    .max_evals = 1500, .xtol_rel = 1e-4,
                                    .input = MSYN_INPUT_ACTIVATION};
}

double msyn_throw_cost(msyn_throw_sim *sim, const msyn_model *model, msyn_state *state,
                       const double *C, msyn_input_mode mode, const int driven[3], double *q_out)
{
    if (msyn_throw_sim_run(sim, model, state, C, mode, q_out))
        return 1e6; // diverged: far worse than any finite throw (errors are in rad)
    double cost = 0.0;
    const double *qd = sim->def.target;
    for (int k = 0; k < sim->def.n_target; k++)
        for (int j = 0; j < 3; j++)
            if (driven[j]) {
                double e = q_out[3 * k + j] - qd[3 * k + j];
                cost += e * e;
            }
    return isfinite(cost) ? cost : 1e6;
}

// One optimisation problem: a set of muscles and the DOF whose q_r moves.
typedef struct problem {
    msyn_throw_sim *sim;
    msyn_model *model;
    msyn_state *state;
    const double *C;
    const msyn_calibrate_options *opt;
    int driven[3];
    int n_muscles, muscle[16]; // model indices
    int n_dofs, dof[3];
    msyn_mt_params init[16];   // initial parameters of those muscles
    double q_init[3];          // initial q_r of those DOF
    const int *muscle_dof;
    double *q_out;
    int evals;
    double best;
} problem;

// x in [0, 1]^n: per muscle (log F0, l_mr/l_o, log |r|), then per DOF q_r.
static void apply(problem *p, const double *x)
{
    const msyn_calibrate_options *o = p->opt;
    for (int m = 0; m < p->n_muscles; m++) {
        msyn_mt_params q = p->init[m];
        const double *xm = x + 3 * m;
        q.f0 = p->init[m].f0 * o->f0_range[0] * pow(o->f0_range[1] / o->f0_range[0], xm[0]);
        q.l_rest = p->init[m].l_opt * (0.8005 + 0.399 * xm[1]);
        q.moment_arm = p->init[m].moment_arm * o->r_range[0] * pow(o->r_range[1] / o->r_range[0], xm[2]);
        int d = p->muscle_dof[p->muscle[m]];
        for (int k = 0; k < p->n_dofs; k++)
            if (p->dof[k] == d) {
                double lo = fmax(-M_PI, p->q_init[k] - o->q_rest_span);
                double hi = fmin(M_PI, p->q_init[k] + o->q_rest_span);
                q.q_rest = lo + (hi - lo) * x[3 * p->n_muscles + k];
            }
        msyn_model_set_params(p->model, p->muscle[m], &q, NULL, 0);
    }
}

// The initial parameters' position in x (clamped into the box).
static void initial_x(const problem *p, double *x)
{
    const msyn_calibrate_options *o = p->opt;
    for (int m = 0; m < p->n_muscles; m++) {
        x[3 * m] = log(1.0 / o->f0_range[0]) / log(o->f0_range[1] / o->f0_range[0]);
        x[3 * m + 1] = (p->init[m].l_rest / p->init[m].l_opt - 0.8005) / 0.399;
        x[3 * m + 2] = log(1.0 / o->r_range[0]) / log(o->r_range[1] / o->r_range[0]);
    }
    for (int k = 0; k < p->n_dofs; k++) {
        double lo = fmax(-M_PI, p->q_init[k] - o->q_rest_span);
        double hi = fmin(M_PI, p->q_init[k] + o->q_rest_span);
        x[3 * p->n_muscles + k] = (p->q_init[k] - lo) / (hi - lo);
    }
    for (int i = 0; i < 3 * p->n_muscles + p->n_dofs; i++)
        x[i] = fmin(1.0, fmax(0.0, x[i]));
}

static double objective(unsigned n, const double *x, double *grad, void *data)
{
    (void)n;
    (void)grad;
    problem *p = data;
    apply(p, x);
    double c = msyn_throw_cost(p->sim, p->model, p->state, p->C, p->opt->input, p->driven, p->q_out);
    p->evals++;
    if (c < p->best)
        p->best = c;
    if (p->opt->progress)
        p->opt->progress(p->opt->progress_ctx, p->n_dofs == 1 ? p->dof[0] : -1, p->evals, p->best);
    return c;
}

static int solve(problem *p, msyn_calibrate_result *res, char *err, size_t n)
{
    unsigned dim = (unsigned)(3 * p->n_muscles + p->n_dofs);
    double x[64], lo[64], hi[64];
    initial_x(p, x);
    for (unsigned i = 0; i < dim; i++)
        lo[i] = 0.0, hi[i] = 1.0;
    nlopt_opt o = nlopt_create(NLOPT_LN_BOBYQA, dim);
    if (!o)
        return msyn_fail(err, n, MSYN_ENOMEM, "calibrate: cannot create the optimizer");
    nlopt_set_lower_bounds(o, lo);
    nlopt_set_upper_bounds(o, hi);
    nlopt_set_min_objective(o, objective, p);
    nlopt_set_maxeval(o, p->opt->max_evals);
    nlopt_set_xtol_rel(o, p->opt->xtol_rel);
    nlopt_set_initial_step1(o, 0.1);
    double f;
    nlopt_result r = nlopt_optimize(o, x, &f);
    nlopt_destroy(o);
    res->nlopt_status = (int)r;
    res->evals += p->evals;
    if (r < 0 && r != NLOPT_ROUNDOFF_LIMITED)
        return msyn_fail(err, n, MSYN_EOPTIM, "calibrate: NLopt failed (%d)", (int)r);
    apply(p, x); // the model keeps the best point NLopt returned
    return 0;
}

int msyn_calibrate(msyn_throw_sim *sim, msyn_model *model, msyn_state *state, const double *C,
                   const int *muscle_dof, const msyn_calibrate_options *opt,
                   msyn_calibrate_result *res, char *err, size_t n)
{
    memset(res, 0, sizeof *res);
    if (model->n_muscles > 16)
        return msyn_fail(err, n, MSYN_EINVAL, "calibrate: at most 16 muscles");
    double *q_out = malloc(sizeof(double) * 3 * (size_t)sim->def.n_target);
    if (!q_out)
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    const int all[3] = {1, 1, 1};
    msyn_throw_sim_set_driven(sim, all);
    res->cost_initial = msyn_throw_cost(sim, model, state, C, opt->input, all, q_out);
    int rc = 0;
    int rounds = opt->mode == MSYN_CALIBRATE_JOINT ? 1 : 3;
    for (int round = 0; round < rounds && !rc; round++) {
        problem p = {.sim = sim, .model = model, .state = state, .C = C, .opt = opt,
                     .muscle_dof = muscle_dof, .q_out = q_out, .best = INFINITY};
        for (int j = 0; j < 3; j++)
            p.driven[j] = opt->mode == MSYN_CALIBRATE_JOINT || j == round;
        for (int i = 0; i < model->n_muscles; i++)
            if (p.driven[muscle_dof[i]]) {
                p.init[p.n_muscles] = model->params[i];
                p.muscle[p.n_muscles++] = i;
            }
        for (int j = 0; j < 3; j++)
            if (p.driven[j]) {
                p.dof[p.n_dofs] = j;
                p.q_init[p.n_dofs] = 0.0;
                for (int m = 0; m < p.n_muscles; m++) // the DOF's muscles share one q_r
                    if (muscle_dof[p.muscle[m]] == j)
                        p.q_init[p.n_dofs] = p.init[m].q_rest;
                p.n_dofs++;
            }
        msyn_throw_sim_set_driven(sim, p.driven);
        rc = solve(&p, res, err, n);
    }
    msyn_throw_sim_set_driven(sim, all);
    res->cost_final = msyn_throw_cost(sim, model, state, C, opt->input, all, q_out);
    free(q_out);
    return rc;
}
