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
                                .tau_ne = 0.001, .tau_act = 0.05,
                                .dof_weight = {1, 1, 1, 1, 1, 1, 1}};
}

typedef struct interval {
    msyn_throw_sim *sim;
    const msyn_model *model;
    msyn_state *state;
    const msyn_adapt_options *opt;
    const double *C_init, *c_init, *c_prev; // all of C_init, its row k, the previous choice
    int k;          // the interval being chosen
    double *r;      // residuals, and for Levenberg-Marquardt a trial and the Jacobian
    double period;
    int evals;
} interval;

// Residuals of the flexion error at the end of interval k (angles q, rates
// from the hinges) of the DOF whose horizon reaches that far; returns how many.
// The cost adds their squares (squared mode) or absolute values.
static int tracking_residuals(const interval *iv, int k, const double *q, double *r)
{
    const msyn_throw_def *d = &iv->sim->def;
    int nd = d->n_dofs;
    const double *goal = d->target + nd * (k + 1);
    int k0 = k, k2 = k + 2 < d->n_target ? k + 2 : k + 1, m = 0;
    for (int i = 0; i < nd; i++) {
        int h = iv->opt->dof_horizon[i];
        if (!iv->sim->muscle_driven[i] || (h > 0 && k - iv->k >= h))
            continue;
        double w = iv->opt->dof_weight[i];
        r[m++] = w * (q[i] - goal[i]);
        if (iv->opt->w_rate > 0.0) { // the target's rate at the interval's end (central)
            double qd_goal = (d->target[nd * k2 + i] - d->target[nd * k0 + i]) / ((k2 - k0) * iv->period);
            double qd = dJointGetHingeAngleRate(d->skeleton->dof_joint[d->flexion_dof[i]]);
            r[m++] = w * iv->opt->w_rate * iv->period * (qd - qd_goal);
        }
    }
    return m;
}

// Back to the start of interval iv->k. The first interval's c also sets the
// muscles' start state (its steady state), as a replay of the adapted C(t) does.
static void rewind_to_interval(interval *iv, const double *c)
{
    if (iv->k == 0)
        msyn_throw_sim_reset(iv->sim, iv->model, iv->state, c, iv->opt->input);
    else
        msyn_throw_sim_restore(iv->sim, iv->state);
}

// Every residual of choosing c for interval iv->k: the tracking errors over the
// horizon (from the saved snapshot; c held, or following C_init's course from
// it), then the penalties' square roots. Returns
// how many (r has room for residual_capacity), or -1 if the simulation diverged.
static int residuals(interval *iv, const double *c, double *r)
{
    const msyn_adapt_options *o = iv->opt;
    int N = iv->model->n_synergies, m = 0;
    rewind_to_interval(iv, c);
    iv->evals++;
    double q[MSYN_THROW_MAX_DOFS];
    int last = iv->sim->def.n_target - 2, h_end = iv->k + (o->horizon > 1 ? o->horizon : 1) - 1;
    double ck[32];
    for (int k = iv->k; k <= h_end && k <= last; k++) {
        const double *ci = iv->C_init + (size_t)k * (size_t)N; // C_init's course from c
        for (int i = 0; i < N; i++)
            ck[i] = o->follow_init && k > iv->k ? fmin(1.0, fmax(0.0, c[i] + ci[i] - iv->c_init[i]))
                                                : c[i];
        if (msyn_throw_sim_interval(iv->sim, iv->model, iv->state, ck, o->input, q))
            return -1;
        m += tracking_residuals(iv, k, q, r + m);
    }
    double si = sqrt(o->w_init), se = sqrt(o->w_effort), ss = sqrt(o->w_smooth);
    for (int i = 0; i < N; i++) {
        r[m++] = si * (c[i] - iv->c_init[i]);
        r[m++] = se * c[i];
        r[m++] = ss * (c[i] - iv->c_prev[i]);
    }
    for (int i = 0; i < m; i++)
        if (!isfinite(r[i]))
            return -1;
    return m;
}

static int residual_capacity(const msyn_adapt_options *o, int N)
{
    return 2 * MSYN_THROW_MAX_DOFS * (o->horizon > 1 ? o->horizon : 1) + 3 * N;
}

static double cost(unsigned n, const double *c, double *grad, void *data)
{
    (void)n;
    (void)grad;
    interval *iv = data;
    int m = residuals(iv, c, iv->r);
    if (m < 0)
        return 1e6; // diverged: far worse than any finite interval
    int n_track = m - 3 * iv->model->n_synergies;
    double j = 0.0;
    for (int i = 0; i < m; i++) // the penalties are always squares
        j += iv->opt->squared || i >= n_track ? iv->r[i] * iv->r[i] : fabs(iv->r[i]);
    return j;
}

// Minimise 0.5 x'Hx - b'x over the box lo <= x <= hi by exact coordinate
// descent (H n x n symmetric positive definite); x holds the start.
static void box_qp(const double *H, const double *b, const double *lo, const double *hi, int n,
                   double *x)
{
    for (int sweep = 0; sweep < 200; sweep++) {
        double moved = 0.0;
        for (int i = 0; i < n; i++) {
            double g = -b[i];
            for (int j = 0; j < n; j++)
                g += H[i * n + j] * x[j];
            double v = fmin(hi[i], fmax(lo[i], x[i] - g / H[i * n + i]));
            moved = fmax(moved, fabs(v - x[i]));
            x[i] = v;
        }
        if (moved < 1e-12)
            break;
    }
}

// One forward-difference column of the Jacobian: the residuals at c + h e_j
// (h = 1e-3, or -1e-3 at the box's top) on the worker's own rig, into col.
typedef struct jacobian_job {
    const interval *iv;
    const double *c;
    double *cols;   // N columns of residual_capacity
    int *m, *evals; // per column: residual count (or -1), rollouts
} jacobian_job;

static double difference_step(double c) { return c + 1e-3 <= 1.0 ? 1e-3 : -1e-3; }

static void jacobian_column(size_t j, int worker, void *ctx)
{
    const jacobian_job *job = ctx;
    interval w = *job->iv;
    if (w.opt->team) {
        const msyn_rollout_worker *rw = &w.opt->team->worker[worker];
        w.sim = rw->sim, w.model = rw->model, w.state = rw->state;
    }
    w.evals = 0;
    int N = w.model->n_synergies;
    double c_try[32];
    memcpy(c_try, job->c, sizeof(double) * (size_t)N);
    c_try[j] += difference_step(job->c[j]);
    job->m[j] = residuals(&w, c_try, job->cols + j * (size_t)residual_capacity(w.opt, N));
    job->evals[j] = w.evals;
}

// The Jacobian J (cap x N, column-major) of the m residuals r at c: with a
// team, its columns at once; the columns are the same bytes either way.
// -1 if a rollout beside c diverged (or left a different residual count);
// the rollouts are counted up to that one, as run in order.
static int jacobian(interval *iv, const double *c, int m, const double *r, double *J)
{
    int N = iv->model->n_synergies, cap = residual_capacity(iv->opt, N), ms[32], evals[32];
    jacobian_job job = {.iv = iv, .c = c, .cols = J, .m = ms, .evals = evals};
    msyn_pool_run(iv->opt->team ? iv->opt->team->pool : NULL, (size_t)N, jacobian_column, &job);
    int rc = 0; // rollouts counted up to the first that failed, as if run in order
    for (int j = 0; j < N && !rc; j++) {
        iv->evals += evals[j];
        if (ms[j] != m)
            rc = -1;
    }
    for (int j = 0; j < N && !rc; j++) {
        double h = difference_step(c[j]);
        for (int i = 0; i < m; i++)
            J[j * cap + i] = (J[j * cap + i] - r[i]) / h;
    }
    return rc;
}

// Levenberg-Marquardt on the squared residuals with c kept in [0, 1]^N: the
// Jacobian by forward differences (N rollouts of the horizon), each step a
// damped box-constrained least-squares problem. Converges in a few Jacobians
// where BOBYQA needs 2N + 1 points before its first model step. Returns the cost.
static double levenberg_marquardt(interval *iv, double *c, int max_evals, double xtol)
{
    int N = iv->model->n_synergies, cap = residual_capacity(iv->opt, N);
    double *r = iv->r, *r_try = r + cap, *J = r_try + cap; // J: cap x N, column-major
    double H[32 * 32], b[32], lo[32], hi[32], d[32], c_try[32];
    int evals0 = iv->evals, m = residuals(iv, c, r), fresh_jacobian = 0;
    if (m < 0)
        return 1e6;
    double f = 0.0, mu = -1.0;
    for (int i = 0; i < m; i++)
        f += r[i] * r[i];
    while (iv->evals - evals0 + N + 1 <= max_evals) {
        if (!fresh_jacobian) {
            if (jacobian(iv, c, m, r, J) < 0)
                return 1e6; // diverged beside c: no Jacobian, let the caller search
            fresh_jacobian = 1;
        }
        double dmax = 0.0;
        for (int a = 0; a < N; a++) {
            b[a] = 0.0;
            for (int i = 0; i < m; i++)
                b[a] -= J[a * cap + i] * r[i];
            for (int e = 0; e <= a; e++) {
                double s = 0.0;
                for (int i = 0; i < m; i++)
                    s += J[a * cap + i] * J[e * cap + i];
                H[a * N + e] = H[e * N + a] = s;
            }
            dmax = fmax(dmax, H[a * N + a]);
        }
        if (mu < 0.0)
            mu = 1e-3 * dmax + 1e-12;
        for (int a = 0; a < N; a++) {
            H[a * N + a] += mu;
            lo[a] = -c[a], hi[a] = 1.0 - c[a], d[a] = 0.0;
        }
        box_qp(H, b, lo, hi, N, d);
        double step = 0.0;
        for (int a = 0; a < N; a++) {
            c_try[a] = fmin(1.0, fmax(0.0, c[a] + d[a]));
            step = fmax(step, fabs(d[a]));
        }
        if (step < xtol)
            break;
        int m_try = residuals(iv, c_try, r_try);
        double f_try = 0.0;
        for (int i = 0; i < m_try; i++)
            f_try += r_try[i] * r_try[i];
        if (m_try == m && f_try < f) { // accept, trust the model more
            memcpy(c, c_try, sizeof(double) * (size_t)N);
            memcpy(r, r_try, sizeof(double) * (size_t)m);
            int small = f - f_try < 1e-6 * f;
            f = f_try;
            mu /= 3.0;
            fresh_jacobian = 0;
            if (small)
                break;
        } else { // reject, shorter step on the same Jacobian
            mu *= 4.0;
        }
    }
    return f;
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
    if (opt->solver == MSYN_SOLVER_LEVENBERG_MARQUARDT && !opt->squared)
        return msyn_fail(err, n, MSYN_EINVAL, "adapt: Levenberg-Marquardt needs squared errors");
    if (opt->solver == MSYN_SOLVER_LEVENBERG_MARQUARDT && opt->max_evals < N + 2)
        return msyn_fail(err, n, MSYN_EINVAL, "adapt: Levenberg-Marquardt needs max_evals >= %d "
                         "(a Jacobian and a step)", N + 2);
    if (!(opt->w_rate >= 0.0 && opt->w_init >= 0.0 && opt->w_effort >= 0.0 && opt->w_smooth >= 0.0))
        return msyn_fail(err, n, MSYN_EINVAL, "adapt: weights must be >= 0 (w_rate %g, w_init %g, "
                         "w_effort %g, w_smooth %g)", opt->w_rate, opt->w_init, opt->w_effort,
                         opt->w_smooth);
    for (int j = 0; j < d->n_dofs; j++)
        if (!(opt->dof_weight[j] >= 0.0 && isfinite(opt->dof_weight[j])))
            return msyn_fail(err, n, MSYN_EINVAL, "adapt: dof_weight[%d] = %g must be finite "
                             "and >= 0", j, opt->dof_weight[j]);
    double lo[32], hi[32], x[32];
    for (int i = 0; i < N; i++)
        lo[i] = 0.0, hi[i] = 1.0;
    int cap = residual_capacity(opt, N);
    interval iv = {.sim = sim, .model = model, .state = state, .opt = opt, .C_init = C_init,
                   .period = d->target_time[1] - d->target_time[0],
                   .r = malloc(sizeof(double) * (size_t)cap * (size_t)(N + 2))};
    nlopt_opt o = nlopt_create(NLOPT_LN_BOBYQA, (unsigned)N);
    if (!o || !iv.r) {
        nlopt_destroy(o);
        free(iv.r);
        return msyn_fail(err, n, MSYN_ENOMEM, "adapt: out of memory");
    }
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
        if (opt->team)
            msyn_rollout_team_sync(opt->team);
        double f = 1e6;
        nlopt_result r = NLOPT_SUCCESS;
        if (opt->solver == MSYN_SOLVER_LEVENBERG_MARQUARDT)
            f = levenberg_marquardt(&iv, x, opt->max_evals, opt->xtol_abs);
        // BOBYQA searches where LM cannot: its own choice, or where the
        // horizon diverges at or beside the start
        if (opt->solver != MSYN_SOLVER_LEVENBERG_MARQUARDT || !(f < 1e6))
            r = nlopt_optimize(o, x, &f);
        if (r < 0 && r != NLOPT_ROUNDOFF_LIMITED) {
            rc = msyn_fail(err, n, MSYN_EOPTIM, "adapt: NLopt failed (%d) at interval %d", (int)r, k);
            break;
        }
        memcpy(C_out + (size_t)k * (size_t)N, x, sizeof(double) * (size_t)N);
        res->cost += f;
        // advance for real with the chosen c
        rewind_to_interval(&iv, x);
        double q[MSYN_THROW_MAX_DOFS];
        if (msyn_throw_sim_interval(sim, model, state, x, opt->input, q))
            rc = msyn_fail(err, n, MSYN_EDIVERGED, "adapt: diverged at t = %.3f s",
                           d->target_time[k + 1]);
        if (opt->progress)
            opt->progress(opt->progress_ctx, k, T - 1, f);
    }
    nlopt_destroy(o);
    free(iv.r);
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
