#include "skel_throw.h"
#include "arm_muscles.h"
#include "kinematic_drive.h"
#include "skeleton_table.h"

#include <math.h>
#include <nlopt.h>
#include <stdlib.h>
#include <string.h>

static void ball_before(void *ctx, double t)
{
    msyn_skel_throw *s = ctx;
    msyn_ball_before_step(&s->ball, t);
}

static void ball_after(void *ctx)
{
    msyn_skel_throw *s = ctx;
    msyn_ball_after_step(&s->ball);
    if (s->held && s->n_held < s->held_cap && s->ball.grip) {
        const dReal *p = dBodyGetPosition(s->ball.body), *v = dBodyGetLinearVel(s->ball.body);
        double *row = s->held + 7 * s->n_held++;
        row[0] = s->ball.time + s->sim.def.dt;
        for (int i = 0; i < 3; i++)
            row[1 + i] = p[i], row[4 + i] = v[i];
    }
}

void msyn_skel_throw_free(msyn_skel_throw *s)
{
    if (s->ball_live)
        msyn_ball_destroy(&s->ball);
    msyn_throw_sim_free(&s->sim);
    msyn_state_destroy(s->st);
    msyn_model_destroy(s->model);
    if (s->sk)
        msyn_skeleton_destroy(s->sk);
    msyn_twin_free(&s->tw);
    free(s->target_time);
    free(s->target);
    free(s->C0);
    free(s->C);
    memset(s, 0, sizeof *s);
}

// The ball's position in flight (released, not landed) every call.
static void add_path(msyn_skel_throw_result *r, const msyn_ball *b, double t)
{
    if (!b->report.release_count || b->report.landed || r->n_path >= 400)
        return;
    const dReal *p = dBodyGetPosition(b->body);
    double *row = r->path + 4 * r->n_path++;
    row[0] = t, row[1] = p[0], row[2] = p[1], row[3] = p[2];
}

msyn_skel_throw_change msyn_skel_throw_recorded(void)
{
    msyn_skel_throw_change c = {.bursts = 0};
    for (int j = 0; j < MSYN_ST_NMAX; j++)
        c.gain[j] = 1.0;
    return c;
}

// Recorded coefficient j at time t (s): linear between samples, held past the ends.
static double recorded_at(const msyn_skel_throw *s, int j, double t)
{
    int nt = s->n_target, N = s->n_syn;
    double period = s->target_time[1] - s->target_time[0], x = (t - s->target_time[0]) / period;
    if (!(x > 0.0))
        return s->C0[j];
    if (x >= nt - 1)
        return s->C0[(nt - 1) * N + j];
    int k = (int)x;
    double w = x - k;
    return (1.0 - w) * s->C0[k * N + j] + w * s->C0[(k + 1) * N + j];
}

// A full-drive box from a to b (s) with 10 ms ramps: 0.5 at a and b.
static double box(double t, double a, double b)
{
    return fmin(fmax((t - a) / 0.01 + 0.5, 0.0), 1.0) * fmin(fmax((b - t) / 0.01 + 0.5, 0.0), 1.0);
}

// Coefficient j at time t of C(t) changed by c.
static double changed_at(const msyn_skel_throw *s, const msyn_skel_throw_change *c, int j, double t)
{
    if (!c->bursts)
        return fmax(0.0, c->gain[j] * recorded_at(s, j, t - c->shift[j]));
    double v = 0.0;
    for (int b = 0; b < MSYN_ST_BURSTS; b++)
        if (c->burst_len[j][b] > 0)
            v = fmax(v, box(t, c->burst_on[j][b], c->burst_on[j][b] + c->burst_len[j][b]));
    return v;
}

// One rollout: C changed by c (NULL: recorded), the ball created at the start
// pose, the throw, then flight with the arm's last targets held; path sampled
// if r is given.
static int rollout(msyn_skel_throw *s, const msyn_skel_throw_change *c, const msyn_ball_def *bd,
                   msyn_skel_throw_result *r, double *peak_dir, double *peak_t)
{
    int N = s->n_syn, nt = s->n_target;
    for (int k = 0; k < nt; k++)
        for (int j = 0; j < N; j++)
            s->C[k * N + j] = c ? changed_at(s, c, j, s->target_time[k]) : s->C0[k * N + j];
    // pose only the kinematic bodies the arm feels, unless the whole body is watched
    s->sk->lazy_kinematic = !s->on_sample && !s->sk->geom;
    msyn_throw_sim_reset(&s->sim, s->model, s->st, s->C, MSYN_INPUT_EXCITATION);
    char err[256];
    int rc = msyn_ball_create(&s->ball, s->sk->world, s->sk->body[s->hand], bd, err, sizeof err);
    if (rc)
        return rc;
    s->ball_live = 1;
    s->sim.before_step = ball_before;
    s->sim.after_step = ball_after;
    s->sim.step_ctx = s;
    s->evaluations++;
    double q[3], best = -1, dt = s->sim.def.dt;
    if (r)
        r->n_path = 0;
    for (int k = 0; !rc && k + 1 < nt; k++) {
        rc = msyn_throw_sim_interval(&s->sim, s->model, s->st, s->C + k * N, MSYN_INPUT_EXCITATION, q);
        if (r)
            add_path(r, &s->ball, s->target_time[k + 1]);
        if (s->on_sample)
            s->on_sample(s->sample_ctx, s, s->target_time[k + 1]);
        const dReal *v = dBodyGetLinearVel(s->ball.body);
        double h = hypot(v[0], v[1]);
        if (peak_dir && h > best) {
            best = h;
            peak_dir[0] = v[0] / h;
            peak_dir[1] = v[1] / h;
            *peak_t = s->target_time[k + 1];
        }
    }
    double t = s->target_time[nt - 1];
    // a ball held past the flight's end never flies: no flight to simulate
    long steps = bd->release_time > t + s->after ? 0 : lround(s->after / dt);
    long every = lround(0.01 / dt); // the flight sampled every 10 ms
    if (every < 1)
        every = 1;
    for (long i = 0; !rc && i < steps && !s->ball.report.landed; i++, t += dt) {
        msyn_skeleton_drive(s->sk, dt);
        if (msyn_apply(s->model, s->st, dt))
            rc = MSYN_EDIVERGED;
        msyn_ball_step(&s->ball, t, dt);
        if (r && (i + 1) % every == 0)
            add_path(r, &s->ball, t + dt);
        if (s->on_sample && (i + 1) % every == 0)
            s->on_sample(s->sample_ctx, s, t + dt);
    }
    if (r)
        r->report = s->ball.report;
    msyn_ball_destroy(&s->ball);
    s->ball_live = 0;
    s->sim.before_step = NULL;
    s->sim.after_step = NULL;
    return rc;
}

int msyn_skel_throw_init(msyn_skel_throw *s, const msyn_skel_throw_def *def, char *err, size_t n)
{
    memset(s, 0, sizeof *s);
    s->sk = def->skeleton;
    int nt = def->n_target, N = def->n_synergies;
    if (!s->sk || !def->params || !def->W || !def->C || !def->target_time || !def->target) {
        msyn_skel_throw_free(s);
        return msyn_fail(err, n, MSYN_EINVAL, "throw: incomplete definition");
    }
    if (N < 1 || N > MSYN_ST_NMAX || nt < 3 || def->params->n_muscles != MSYN_ST_MUSCLES) {
        msyn_skel_throw_free(s);
        return msyn_fail(err, n, MSYN_EINVAL, "throw: %d synergies (1..%d), %d samples (>= 3), "
                         "%d muscles (%d)", N, MSYN_ST_NMAX, nt, def->params->n_muscles,
                         MSYN_ST_MUSCLES);
    }
    s->hand = msyn_skeleton_find_body(s->sk, "r_hand");
    s->n_target = nt;
    s->n_syn = N;
    s->target_time = malloc(sizeof(double) * (size_t)nt);
    s->target = malloc(sizeof(double) * 3 * (size_t)nt);
    s->C0 = malloc(sizeof(double) * (size_t)nt * N);
    s->C = malloc(sizeof(double) * (size_t)nt * N);
    if (s->hand < 0) {
        msyn_skel_throw_free(s);
        return msyn_fail(err, n, MSYN_EINVAL, "throw: the skeleton has no body r_hand");
    }
    if (!s->target_time || !s->target || !s->C0 || !s->C) {
        msyn_skel_throw_free(s);
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    }
    memcpy(s->target_time, def->target_time, sizeof(double) * (size_t)nt);
    memcpy(s->target, def->target, sizeof(double) * 3 * (size_t)nt);
    memcpy(s->C0, def->C, sizeof(double) * (size_t)nt * N);
    memcpy(s->W, def->W, sizeof(double) * MSYN_ST_MUSCLES * N);
    dJointID flex[3];
    int fd[3];
    for (int j = 0; j < 3; j++) {
        flex[j] = msyn_skeleton_hinge(s->sk, msyn_skeleton_flexion_dofs[j]);
        fd[j] = msyn_skeleton_find_dof(s->sk, msyn_skeleton_flexion_dofs[j]);
    }
    msyn_param_set_copy(&s->ps, def->params);
    int rc = msyn_param_set_bind(&s->ps, msyn_arm_dof_names, flex, 3, err, n);
    if (!rc) {
        msyn_model_def md = msyn_param_set_model_def(&s->ps);
        md.synergies = s->W;
        md.n_synergies = N;
        s->model = msyn_model_create(&md, err, n);
        s->st = s->model ? msyn_state_create(s->model) : NULL;
        if (!s->st)
            rc = MSYN_EINVAL;
    }
    if (!rc) {
        msyn_throw_def td = {.skeleton = s->sk, .kinematics = def->kinematics,
                             .kinematics_rate = def->kinematics_rate, .target_time = s->target_time,
                             .target = s->target, .n_target = nt, .dt = def->dt};
        memcpy(td.flexion_dof, fd, sizeof fd);
        rc = msyn_throw_sim_init(&s->sim, &td, s->model, err, n);
    }
    if (rc) {
        msyn_skel_throw_free(s);
        return rc;
    }
    s->after = 3.0;
    // the throw direction: the ball's horizontal velocity at its fastest, never released
    msyn_ball_def bd = msyn_default_ball_def();
    bd.grip_offset[2] = -0.08;
    bd.release_time = 1e9;
    double dir[2] = {1, 0};
    double origin[3];
    msyn_throw_sim_reset(&s->sim, s->model, s->st, s->C0, MSYN_INPUT_EXCITATION);
    msyn_skeleton_joint_centre(s->sk, 0, origin);
    double t_peak = 0;
    rc = rollout(s, NULL, &bd, NULL, dir, &t_peak);
    if (rc) {
        msyn_skel_throw_free(s);
        return msyn_fail(err, n, rc, "throw: the recorded throw diverged");
    }
    bd.release_time = t_peak;
    bd.direction[0] = dir[0];
    bd.direction[1] = dir[1];
    bd.origin[0] = origin[0];
    bd.origin[1] = origin[1];
    // "ahead" is then the way the recorded throw's ball goes: origin to its landing point
    static msyn_skel_throw_result nom;
    rc = rollout(s, NULL, &bd, &nom, NULL, NULL);
    double dx = nom.report.landing_point[0] - origin[0], dy = nom.report.landing_point[1] - origin[1];
    if (rc || !nom.report.landed || !(hypot(dx, dy) > 0.1)) {
        msyn_skel_throw_free(s);
        return msyn_fail(err, n, MSYN_EDIVERGED, "throw: the recorded throw does not land ahead");
    }
    bd.direction[0] = dx / hypot(dx, dy);
    bd.direction[1] = dy / hypot(dx, dy);
    bd.release_time = -1;
    s->ball_def = bd;
    // the recorded throw's own release (peak hand speed along that direction):
    // where the fit's release time starts and what moving it is measured from
    rc = rollout(s, NULL, &bd, &nom, NULL, NULL);
    if (rc || !nom.report.release_count) {
        msyn_skel_throw_free(s);
        return msyn_fail(err, n, MSYN_EDIVERGED, "throw: the recorded throw releases nothing");
    }
    s->release0 = nom.report.release_time_s;
    return 0;
}

int msyn_skel_throw_init_twin(msyn_skel_throw *s, char *err, size_t n)
{
    memset(s, 0, sizeof *s);
    msyn_twin_def td = msyn_default_twin_def();
    msyn_twin tw;
    int rc = msyn_twin_make(&td, &tw, err, n);
    if (rc) {
        msyn_twin_free(&tw);
        return rc;
    }
    int nt = tw.n_target, N = MSYN_TWIN_SYNERGIES;
    double *time = malloc(sizeof(double) * (size_t)nt), *C = malloc(sizeof(double) * (size_t)nt * N);
    double W[MSYN_ST_MUSCLES * MSYN_TWIN_SYNERGIES];
    msyn_signal kin = {.n_samples = nt, .n_channels = tw.n_dof, .time = time, .value = tw.kinematics};
    msyn_skel_throw_def def = {.skeleton = msyn_skeleton_create_default(1.86, 72.0, 0, err, n),
                               .params = &tw.truth, .W = W, .n_synergies = N, .C = C,
                               .target_time = time, .target = tw.target_clean, .n_target = nt,
                               .kinematics = &kin, .dt = MSYN_ST_DT};
    if (!time || !C || !def.skeleton) {
        rc = def.skeleton ? msyn_fail(err, n, MSYN_ENOMEM, "out of memory") : MSYN_EINVAL;
        if (def.skeleton)
            msyn_skeleton_destroy(def.skeleton);
    } else {
        msyn_twin_throw_parts(&tw, time, C, W);
        rc = msyn_skel_throw_init(s, &def, err, n); // the skeleton is the throw's, even on failure
    }
    if (!rc) { // the twin and the kinematics (on the throw's own copy of the times) stay
        s->tw = tw;
        s->kin = kin;
        s->kin.time = s->target_time;
        s->sim.def.kinematics = &s->kin;
    } else {
        msyn_twin_free(&tw);
    }
    free(time), free(C);
    return rc;
}

// RMS of the last rollout's C(t) - recorded C(t).
static double change_rms(const msyn_skel_throw *s)
{
    double d2 = 0;
    for (int i = 0; i < s->n_target * s->n_syn; i++)
        d2 += (s->C[i] - s->C0[i]) * (s->C[i] - s->C0[i]);
    return sqrt(d2 / (s->n_target * s->n_syn));
}

int msyn_skel_throw_eval(msyn_skel_throw *s, const msyn_skel_throw_change *c, double release_time,
                         double target_distance, msyn_skel_throw_result *r)
{
    msyn_ball_def bd = s->ball_def;
    bd.target_distance = target_distance;
    bd.release_time = release_time;
    r->change = c ? *c : msyn_skel_throw_recorded();
    r->cost = NAN; // set by a fit
    r->evaluations = 1;
    int rc = rollout(s, c, &bd, r, NULL, NULL);
    r->c_change_rms = change_rms(s);
    return rc;
}

double msyn_skel_throw_coeff(const msyn_skel_throw *s, const msyn_skel_throw_result *r, int k, int j)
{
    if (!r)
        return s->C0[k * s->n_syn + j];
    return changed_at(s, &r->change, j, s->target_time[k]);
}

typedef struct fit_ctx {
    msyn_skel_throw *s;
    double D;
    msyn_skel_throw_result trial, best;
    // stage 2's best predicted throw: its C(t), release time and cost
    msyn_skel_throw_change pred_change;
    double pred_release, pred_cost, release_lo;
} fit_ctx;

// Horizontal distance of (x, y) from the target centre, origin + D direction (m).
static double from_target(const fit_ctx *f, double x, double y)
{
    const msyn_ball_def *bd = &f->s->ball_def;
    return hypot(x - bd->origin[0] - f->D * bd->direction[0],
                 y - bd->origin[1] - f->D * bd->direction[1]);
}

// A throw's landing point: distance from the target centre, and along the
// direction from the origin (m).
static double landing_error(const fit_ctx *f, const msyn_skel_throw_result *r)
{
    return from_target(f, r->report.landing_point[0], r->report.landing_point[1]);
}

static double landing_ahead(const fit_ctx *f, const msyn_skel_throw_result *r)
{
    const msyn_ball_def *bd = &f->s->ball_def;
    const double *p = r->report.landing_point;
    return (p[0] - bd->origin[0]) * bd->direction[0] + (p[1] - bd->origin[1]) * bd->direction[1];
}

// Mean squared excitation W C of the last rollout.
static double effort(const msyn_skel_throw *s)
{
    int N = s->n_syn;
    double e = 0;
    for (int k = 0; k < s->n_target; k++)
        for (int i = 0; i < MSYN_ST_MUSCLES; i++) {
            double u = 0;
            for (int j = 0; j < N; j++)
                u += s->W[i * N + j] * s->C[k * N + j];
            e += u * u;
        }
    return e / (s->n_target * MSYN_ST_MUSCLES);
}

// The bursts' weight on C(t)'s mean squared change from the recorded C(t).
static const double burst_w_change = 0.01;

// A fit's cost of the last rollout landing e from the target centre: e^2 / (10 cm)^2
// + penalty + w_change mean (C - recorded C)^2 + effort / 100.
static double fit_cost(const msyn_skel_throw *s, double e, double penalty, double w_change)
{
    double d = change_rms(s);
    return e * e / 0.01 + penalty + w_change * d * d + 0.01 * effort(s);
}

// Throw the change c released at t_release: 1 if it diverged or never landed,
// else 0 with its fit_cost in f->trial, which becomes f->best if cheaper.
static int trial(fit_ctx *f, const msyn_skel_throw_change *c, double t_release, double penalty,
                 double w_change)
{
    if (msyn_skel_throw_eval(f->s, c, t_release, f->D, &f->trial) || !f->trial.report.landed)
        return 1;
    f->trial.cost = fit_cost(f->s, landing_error(f, &f->trial), penalty, w_change);
    if (f->trial.cost < f->best.cost)
        f->best = f->trial;
    return 0;
}

// Stage 1, x = gains (N), release time, shifts (N): change as a gain of 2 or a
// shift of 50 ms cost alike, moving the release as 10 ms.
static double scaled_cost(unsigned nx, const double *x, double *grad, void *data)
{
    (void)grad, (void)nx;
    fit_ctx *f = data;
    int N = f->s->n_syn;
    msyn_skel_throw_change c = msyn_skel_throw_recorded();
    double change = pow((x[N] - f->s->release0) / 0.01, 2);
    for (int j = 0; j < N; j++) {
        c.gain[j] = x[j], c.shift[j] = x[N + 1 + j];
        change += (x[j] - 1) * (x[j] - 1) + pow(x[N + 1 + j] / 0.05, 2);
    }
    return trial(f, &c, x[N], 0.002 * change, 0.0) ? 1e6 : f->trial.cost;
}

// Distance from the target centre at which a ball let go at p with velocity v
// lands (gravity g > 0 down). ODE's step (v -= g dt, then x += v dt) traces
// the parabola of a ball rising at vz - g dt / 2: to the mat's top where that
// crossing is over the mat, else to the ground.
static double predicted_error(const fit_ctx *f, const double *p, const double *v, double g)
{
    const msyn_ball_def *bd = &f->s->ball_def;
    double vz = v[2] - 0.5 * g * f->s->sim.def.dt, e = INFINITY;
    for (int on_mat = 1; on_mat >= 0; on_mat--) {
        double z0 = p[2] - bd->radius - (on_mat ? bd->target_height : 0.0);
        double tau = msyn_ball_fall_time(z0, vz, g);
        e = from_target(f, p[0] + v[0] * tau, p[1] + v[1] * tau);
        if (!on_mat || e <= bd->target_radius)
            break;
    }
    return e;
}

// Stage 2, x = per synergy and burst (onset, length). One rollout that never
// lets the ball go, its state after every step kept; each step's release is
// predicted as free flight and the best one taken (the release time is solved
// for, not searched). Cost as a trial's: the predicted error^2 / (10 cm)^2 +
// C(t)'s mean squared change / 100 + effort / 100.
static double burst_cost(unsigned nx, const double *x, double *grad, void *data)
{
    (void)grad, (void)nx;
    fit_ctx *f = data;
    msyn_skel_throw *s = f->s;
    int N = s->n_syn;
    msyn_skel_throw_change c = msyn_skel_throw_recorded();
    c.bursts = 1;
    for (int j = 0; j < N; j++)
        for (int b = 0; b < MSYN_ST_BURSTS; b++) {
            c.burst_on[j][b] = x[2 * (j * MSYN_ST_BURSTS + b)];
            c.burst_len[j][b] = x[2 * (j * MSYN_ST_BURSTS + b) + 1];
        }
    msyn_ball_def bd = s->ball_def;
    bd.release_time = 1e9;
    s->n_held = 0;
    if (rollout(s, &c, &bd, NULL, NULL, NULL))
        return 1e6;
    dVector3 g;
    dWorldGetGravity(s->sk->world, g);
    double best = INFINITY, t_best = 0.0;
    for (int i = 0; i < s->n_held; i++) {
        const double *row = s->held + 7 * i;
        double e = row[0] >= f->release_lo ? predicted_error(f, row + 1, row + 4, -g[2]) : INFINITY;
        if (e < best)
            best = e, t_best = row[0];
    }
    if (!isfinite(best))
        return 1e6;
    double cost = fit_cost(s, best, 0.0, burst_w_change);
    if (cost < f->pred_cost)
        f->pred_cost = cost, f->pred_change = c, f->pred_release = t_best - 0.5 * s->sim.def.dt;
    return cost;
}

// Stage 1: BOBYQA over gains, shifts and the release time from the best of a
// coarse grid (one gain on every synergy x release time), restarted from the
// best so far while the error is above ~2 cm.
static int fit_scaled(fit_ctx *f)
{
    msyn_skel_throw *s = f->s;
    int N = s->n_syn, nx = 2 * N + 1;
    double x[2 * MSYN_ST_NMAX + 1], step[2 * MSYN_ST_NMAX + 1], lo[2 * MSYN_ST_NMAX + 1],
        hi[2 * MSYN_ST_NMAX + 1];
    for (int j = 0; j < N; j++) {
        x[j] = 1.0, lo[j] = 0.0, hi[j] = 3.0, step[j] = 0.2;
        x[N + 1 + j] = 0.0, lo[N + 1 + j] = -0.15, hi[N + 1 + j] = 0.15, step[N + 1 + j] = 0.03;
    }
    step[N] = 0.05;
    double best = INFINITY, g0 = 1, t0 = s->release0;
    for (int a = 0; a < 6; a++)
        for (int b = -5; b <= 5; b++) {
            double xg[2 * MSYN_ST_NMAX + 1] = {0};
            for (int j = 0; j < N; j++)
                xg[j] = 0.75 + 0.3 * a;
            xg[N] = s->release0 + 0.02 * b;
            double c = scaled_cost((unsigned)nx, xg, NULL, f);
            if (c < best)
                best = c, g0 = xg[0], t0 = xg[N];
        }
    for (int j = 0; j < N; j++)
        x[j] = g0;
    x[N] = t0;
    lo[N] = fmax(0.0, s->release0 - 0.3);
    hi[N] = fmin(s->target_time[s->n_target - 1], s->release0 + 0.3);
    if (x[N] < lo[N] || x[N] > hi[N])
        x[N] = 0.5 * (lo[N] + hi[N]);
    nlopt_opt o = nlopt_create(NLOPT_LN_BOBYQA, (unsigned)nx);
    if (!o)
        return MSYN_ENOMEM;
    nlopt_set_lower_bounds(o, lo);
    nlopt_set_upper_bounds(o, hi);
    nlopt_set_min_objective(o, scaled_cost, f);
    nlopt_set_xtol_rel(o, 1e-4);
    nlopt_set_initial_step(o, step);
    nlopt_set_stopval(o, 0.05); // within about 2 cm: enough
    nlopt_set_maxeval(o, 150);
    double fx;
    for (int round = 0; round < 3; round++) {
        nlopt_optimize(o, x, &fx);
        if (f->best.cost < 0.05)
            break;
        memcpy(x, f->best.change.gain, sizeof(double) * (size_t)N);
        memcpy(x + N + 1, f->best.change.shift, sizeof(double) * (size_t)N);
        x[N] = fmin(hi[N], fmax(lo[N], f->best.report.release_time_s));
    }
    nlopt_destroy(o);
    return 0;
}

// Stage 2: C(t) made anew of bursts, CRS2 (global, seeded: the same search
// every run) over their onsets in the throw and lengths up to 0.8 s, each
// rollout's release time solved (burst_cost), until the predicted landing is
// within ~5 cm or the budget is spent; then the best predicted throw is
// simulated (if it does not land, stage 1's throw stands).
static int fit_bursts(fit_ctx *f)
{
    msyn_skel_throw *s = f->s;
    int N = s->n_syn, nx = 2 * N * MSYN_ST_BURSTS;
    double T = s->target_time[s->n_target - 1];
    double x[2 * MSYN_ST_NMAX * MSYN_ST_BURSTS], lo[2 * MSYN_ST_NMAX * MSYN_ST_BURSTS],
        hi[2 * MSYN_ST_NMAX * MSYN_ST_BURSTS];
    for (int i = 0; i < nx; i += 2) {
        x[i] = fmin(T, 0.4 + 0.05 * i), lo[i] = 0.0, hi[i] = T; // onsets spread over the throw
        x[i + 1] = 0.1, lo[i + 1] = 0.0, hi[i + 1] = 0.8;
    }
    s->held_cap = (s->n_target - 1) * s->sim.steps_per_sample;
    s->held = malloc(sizeof(double) * 7 * (size_t)s->held_cap);
    nlopt_opt o = nlopt_create(NLOPT_GN_CRS2_LM, (unsigned)nx);
    if (!o || !s->held) {
        nlopt_destroy(o);
        free(s->held);
        s->held = NULL;
        return MSYN_ENOMEM;
    }
    f->pred_cost = INFINITY;
    f->release_lo = fmax(0.0, s->release0 - 0.3);
    nlopt_srand(1);
    nlopt_set_lower_bounds(o, lo);
    nlopt_set_upper_bounds(o, hi);
    nlopt_set_min_objective(o, burst_cost, f);
    nlopt_set_population(o, 400);
    nlopt_set_stopval(o, 0.25); // predicted landing error^2 / (10 cm)^2 + penalties: ~5 cm
    nlopt_set_maxeval(o, 8000);
    double fx;
    nlopt_optimize(o, x, &fx);
    nlopt_destroy(o);
    free(s->held);
    s->held = NULL;
    // the best predicted throw, simulated with its release
    if (isfinite(f->pred_cost))
        trial(f, &f->pred_change, f->pred_release, 0.0, burst_w_change);
    return 0;
}

int msyn_skel_throw_fit(msyn_skel_throw *s, double D, msyn_skel_throw_result *r, char *err,
                        size_t n)
{
    if (!(D > 0) || !isfinite(D))
        return msyn_fail(err, n, MSYN_EINVAL, "target distance %g m must be > 0", D);
    static fit_ctx f; // large; one fit at a time per process
    memset(&f, 0, sizeof f);
    f.s = s;
    f.D = D;
    f.best.cost = INFINITY;
    int evals0 = s->evaluations;
    // scaling and shifting the recorded C; bursts where that lands 10 cm or more short
    int rc = fit_scaled(&f);
    if (!rc && isfinite(f.best.cost) && landing_error(&f, &f.best) >= 0.1 &&
        landing_ahead(&f, &f.best) < D)
        rc = fit_bursts(&f);
    if (rc)
        return msyn_fail(err, n, rc, "throw: cannot create the optimizer");
    if (!isfinite(f.best.cost))
        return msyn_fail(err, n, MSYN_EOPTIM, "throw: no adapted throw landed");
    // the best throw again, with the target mat and the path
    rc = msyn_skel_throw_eval(s, &f.best.change, f.best.report.release_time_s, D, r);
    r->cost = f.best.cost;
    r->evaluations = s->evaluations - evals0;
    if (rc)
        return msyn_fail(err, n, rc, "throw: the adapted throw diverged");
    return 0;
}
