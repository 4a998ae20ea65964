// C(t) adaptation (paper eq. 13) and activation filtering (eqs. 14-17): with W
// fixed, each control interval's coefficients c in (0, 1)^N are chosen from a
// restored snapshot to minimise the flexion error at the interval's end,
//   sum_k w_k (|q_k - q_dk| + w_rate T |qdot_k - qdot_dk|)      (w_k: dof_weight)
//   + w_init ||c - c_init||^2 + w_effort ||c||^2 + w_smooth ||c - c_prev||^2,
// then the world advances with the chosen c. With a horizon of H intervals the
// error terms are summed at the ends of the next H intervals and only the first
// is kept (receding horizon: with activation dynamics in the loop, an
// excitation shows in the motion only after tens of milliseconds); over them c
// is held, or follows the extracted C's course (follow_init: the forecast then
// knows that a burst is coming, where a held c makes the interval brace for it
// early). The paper's form is H = 1, w_rate = w_init = w_effort = 0,
// followed by the discrete activation filter; the rate
// term damps the interval-by-interval tracking, the penalties keep C close to
// the extracted synergies and cheap, and MSYN_INPUT_EXCITATION runs activation
// dynamics inside the loop (then no filter is needed).
#ifndef MSYN_ADAPT_H
#define MSYN_ADAPT_H

#include "export.h"
#include "rollout_team.h"
#include "throw_sim.h"

MSYN_BEGIN_DECLS

/// How each interval's c is searched.
typedef enum msyn_adapt_solver {
    MSYN_SOLVER_BOBYQA = 0,             ///< NLopt's BOBYQA (derivative-free, any cost)
    MSYN_SOLVER_LEVENBERG_MARQUARDT = 1 ///< box-constrained LM on the residuals (squared costs)
} msyn_adapt_solver;

/// Weights, budget and input mode.
typedef struct msyn_adapt_options {
    msyn_input_mode input; ///< activation (the paper) or excitation (dynamics in the loop)
    msyn_adapt_solver solver;
    double w_rate;         ///< weight of the rate error (in control periods)
    double w_init;         ///< weight of ||c - c_init||^2 (rad per unit^2)
    double w_effort;       ///< weight of ||c||^2
    double w_smooth;       ///< weight of ||c - c_previous||^2 (the previous interval's choice)
    int horizon;           ///< intervals looked ahead (1: the paper's one-step form)
    /// Over the horizon, c follows C_init's course: interval k + i runs
    /// c + C_init(k + i) - C_init(k), clamped to [0, 1] (0: c held throughout).
    int follow_init;
    int dof_horizon[MSYN_THROW_MAX_DOFS];   ///< per driven DOF, the intervals its error counts over (0: all of horizon)
    double dof_weight[MSYN_THROW_MAX_DOFS]; ///< per driven DOF, the factor on its angle and rate errors (all 1)
    int squared;           ///< sum squared errors (in rad^2 / rad) instead of absolute ones
    int max_evals;         ///< per interval
    double xtol_abs;       ///< stop when c moves by less
    int filter;            ///< apply eqs. 14-17 afterwards (the paper)
    double tau_ne, tau_act; ///< filter time constants (s)
    /// Called after each interval with its index, count and the interval's cost.
    void (*progress)(void *ctx, int interval, int n_intervals, double cost);
    void *progress_ctx;
    /// Levenberg-Marquardt's Jacobian columns run at once on the team's
    /// workers (borrowed; its worker 0 is the sim, model and state adapted),
    /// each column's residuals into a slot of its own, so the result is the
    /// same bytes as without one. NULL: one after another.
    msyn_rollout_team *team;
} msyn_adapt_options;

/// Outcome.
typedef struct msyn_adapt_result {
    int evals;
    double cost; ///< summed interval costs
} msyn_adapt_result;

/// The paper's setting: activations, horizon 1, no penalties, filter on (1 ms, 50 ms),
/// 200 evals, xtol 1e-4.
msyn_adapt_options msyn_default_adapt_options(void);

/// Adapt C_init (n_target x N) into C_out (same shape; the last row repeats the one
/// before). The model's W is used; the sim's driven DOF are tracked.
int msyn_adapt(msyn_throw_sim *sim, const msyn_model *model, msyn_state *state,
               const double *C_init, double *C_out, const msyn_adapt_options *opt,
               msyn_adapt_result *res, char *err, size_t err_len);

/// Filter each coefficient column of C (n x N, period te) with eqs. 14-17, in place.
int msyn_filter_coeffs(double *C, int n, int N, double te, double tau_ne, double tau_act);

MSYN_END_DECLS

#endif
