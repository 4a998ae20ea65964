#include "throw_atlas.h"
#include "pool.h"
#include "throw_atlas_internal.h"

#include <math.h>
#include <nlopt.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

double msyn_atlas_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

msyn_atlas_options msyn_default_atlas_options(void)
{
    msyn_atlas_options o = {
        .d0 = 2.0, .d1 = 9.0, .dstep = 0.5, .h0 = 0.0, .h1 = 2.0, .hstep = 0.5, .threads = 1,
        .reach_radius = 0.1, .landing_scale = 0.01, .w_change = 0.01, .shift_scale = 0.02,
        .pace_scale = 0.05, .w_gain = 0.1, .gain_spread = 0.2, .w_release = 10.0, .release_scale = 0.02, .gain_max = 3.0,
        .shift_max = 0.15, .pace_min = 0.6, .pace_max = 1.4, .release_window = 0.1, .evals = 160,
        .stop_error = 0.003, .predictive_stops = 1, .burst_evals = 240, .burst_scale = 0.05,
        .burst_len_max = 0.8, .burst_release_window = 0.3, .burst_global_evals = 0,
        .burst_population = 200};
    return o;
}

// FNV-1a 64 over n bytes, continuing from h.
static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++)
        h = (h ^ b[i]) * 1099511628211ull;
    return h;
}

void msyn_throw_atlas_fingerprints(const msyn_skel_throw *s, char model_fp[17], char synergy_fp[17])
{
    uint64_t h = 14695981039346656037ull;
    char *json = msyn_param_set_to_json(&s->ps);
    if (json)
        h = fnv(h, json, strlen(json));
    free(json);
    h = fnv(h, s->target, sizeof(double) * 3 * (size_t)s->n_target);
    h = fnv(h, s->target_time, sizeof(double) * (size_t)s->n_target);
    if (s->kin.n_samples)
        h = fnv(h, s->kin.value, sizeof(double) * (size_t)s->kin.n_samples * (size_t)s->kin.n_channels);
    const msyn_ball_def *b = &s->ball_def;
    double ball[5] = {b->mass, b->radius, b->grip_offset[0], b->grip_offset[1], b->grip_offset[2]};
    h = fnv(h, ball, sizeof ball);
    snprintf(model_fp, 17, "%016llx", (unsigned long long)h);
    uint64_t w = 14695981039346656037ull;
    w = fnv(w, &s->n_syn, sizeof s->n_syn);
    w = fnv(w, s->W, sizeof(double) * (size_t)s->n_muscles * (size_t)s->n_syn);
    w = fnv(w, s->C0, sizeof(double) * (size_t)s->n_target * (size_t)s->n_syn);
    snprintf(synergy_fp, 17, "%016llx", (unsigned long long)w);
}

// The spawn point in the skeleton's frame: the kinematics' first root (x, y).
static void spawn_of(const msyn_skel_throw *s, double sp[2])
{
    sp[0] = sp[1] = 0.0;
    if (s->kin.n_samples > 0 && s->kin.n_channels >= 2) {
        double *q = malloc(sizeof(double) * (size_t)s->kin.n_channels);
        int cursor = 0;
        if (q) {
            msyn_signal_at(&s->kin, s->target_time[0], q, &cursor);
            sp[0] = q[0], sp[1] = q[1];
        }
        free(q);
    }
}

static int grid_count(double a, double b, double step)
{
    if (!(step > 0) || !isfinite(a) || !isfinite(b) || b < a)
        return 0;
    return (int)floor((b - a) / step + 1e-9) + 1;
}

int msyn_throw_atlas_init(msyn_throw_atlas *a, const msyn_skel_throw *s,
                          const msyn_atlas_options *o, char *err, size_t n)
{
    memset(a, 0, sizeof *a);
    a->nd = grid_count(o->d0, o->d1, o->dstep);
    a->nh = grid_count(o->h0, o->h1, o->hstep);
    if (a->nd < 1 || a->nh < 1 || (long)a->nd * a->nh > MSYN_ATLAS_MAX_CELLS || !(o->d0 > 0) ||
        !(o->h0 >= 0))
        return msyn_fail(err, n, MSYN_EINVAL, "atlas: grid d %g:%g:%g, h %g:%g:%g must be d0 > 0, "
                         "h0 >= 0, steps > 0, at most %d cells", o->d0, o->d1, o->dstep, o->h0,
                         o->h1, o->hstep, MSYN_ATLAS_MAX_CELLS);
    if (!(o->reach_radius > 0) || !(o->landing_scale > 0) || !(o->evals > 0) ||
        !(o->pace_min > 0) || !(o->pace_max >= o->pace_min) || !(o->gain_max > 0) ||
        !(o->shift_max >= 0) || !(o->release_window > 0) || !(o->shift_scale > 0) ||
        !(o->pace_scale > 0) || !(o->release_scale > 0) || !(o->burst_evals >= 0) ||
        !(o->burst_scale > 0) || !(o->burst_len_max > 0) || !(o->burst_release_window > 0) ||
        !(o->burst_global_evals >= 0) || !(o->burst_population > 0))
        return msyn_fail(err, n, MSYN_EINVAL, "atlas options: reach_radius, landing_scale, evals, "
                         "gain_max, release_window, burst_len_max and the scales must be > 0, "
                         "burst_evals >= 0, 0 < pace_min <= pace_max");
    a->d0 = o->d0, a->dstep = o->dstep, a->h0 = o->h0, a->hstep = o->hstep;
    a->n_syn = s->n_syn, a->n_target = s->n_target;
    a->t0 = s->target_time[0], a->period = s->target_time[1] - s->target_time[0];
    a->pivot = s->release0, a->dt = s->sim.def.dt, a->reach_radius = o->reach_radius;
    a->ball_radius = s->ball_def.radius;
    dVector3 g;
    dWorldGetGravity(s->sk->world, g);
    a->gravity = -g[2];
    a->predictive_stops = o->predictive_stops;
    spawn_of(s, a->spawn);
    msyn_throw_atlas_fingerprints(s, a->model_fp, a->synergy_fp);
    a->cell = calloc((size_t)a->nd * a->nh, sizeof *a->cell);
    a->C0 = malloc(sizeof(double) * (size_t)a->n_target * a->n_syn);
    if (!a->cell || !a->C0) {
        msyn_throw_atlas_free(a);
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    }
    memcpy(a->C0, s->C0, sizeof(double) * (size_t)a->n_target * a->n_syn);
    for (int ih = 0; ih < a->nh; ih++)
        for (int id = 0; id < a->nd; id++) {
            msyn_atlas_cell *c = &a->cell[ih * a->nd + id];
            c->d = a->d0 + id * a->dstep, c->h = a->h0 + ih * a->hstep;
            c->error = INFINITY;
        }
    return 0;
}

void msyn_throw_atlas_free(msyn_throw_atlas *a)
{
    free(a->cell);
    free(a->C0);
    memset(a, 0, sizeof *a);
}

msyn_skel_throw_change msyn_throw_shape_change(const msyn_throw_atlas *a, const msyn_throw_shape *sh)
{
    msyn_skel_throw_change c = msyn_skel_throw_recorded();
    for (int j = 0; j < a->n_syn; j++)
        c.gain[j] = sh->gain[j], c.shift[j] = sh->shift[j];
    c.pace = sh->pace, c.pivot = a->pivot, c.c_max = 1.0;
    if (sh->bursts) {
        c.bursts = 1, c.burst_ramp = MSYN_ATLAS_BURST_RAMP;
        memcpy(c.burst_on, sh->burst_on, sizeof c.burst_on);
        memcpy(c.burst_len, sh->burst_len, sizeof c.burst_len);
    }
    return c;
}

double msyn_throw_shape_correlation(const msyn_throw_atlas *a, const msyn_throw_shape *sh)
{
    msyn_skel_throw_change c = msyn_throw_shape_change(a, sh);
    int N = a->n_syn, nt = a->n_target, m = N * nt;
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    for (int j = 0; j < N; j++)
        for (int k = 0; k < nt; k++) {
            double t = a->t0 + k * a->period, x = a->C0[k * N + j];
            double y = msyn_skel_throw_change_value(a->C0, nt, N, a->t0, a->period, &c, j, t);
            sx += x, sy += y, sxx += x * x, syy += y * y, sxy += x * y;
        }
    double vx = sxx - sx * sx / m, vy = syy - sy * sy / m;
    return vx > 0 && vy > 0 ? (sxy - sx * sy / m) / sqrt(vx * vy) : NAN;
}

int msyn_atlas_land_at(double h, double radius, double g, double dt, const double *p,
                       const double *v, double L[3])
{
    double vz = v[2] - 0.5 * g * dt, z0 = p[2] - radius - h, disc = vz * vz + 2 * g * z0;
    if (disc < 0)
        return 1;
    double tau = (vz + sqrt(disc)) / g;
    if (!(tau > 0))
        return 1;
    L[0] = p[0] + v[0] * tau, L[1] = p[1] + v[1] * tau, L[2] = h;
    return 0;
}

// One cell's fit state.
typedef struct cell_ctx {
    msyn_skel_throw *s;
    const msyn_throw_atlas *a;
    const msyn_atlas_options *o;
    double d, h, lo_t, hi_t;
    double *rows;
    int cap, rollouts, diverged;
    nlopt_opt opt;
    double release_ref;         ///< the release the cost measures from: the start's
    int mode;                   ///< 0: x = a gain factor on base; 1: x = the gains; 2: every
                                ///< number; 3: x = the bursts' (onset, length)
    msyn_throw_shape base;
    // the best so far
    double best_cost, best_error;
    msyn_throw_shape best;
    double best_row[7], best_L[3];
} cell_ctx;

msyn_release_pick msyn_atlas_pick_release(const msyn_throw_atlas *a, const double *rows,
                                          int n_rows, double d, double h, double lo_t,
                                          double hi_t, double ls, double w_release,
                                          double release_scale, double release_ref)
{
    msyn_release_pick best = {.row = -1, .cost = INFINITY, .error = INFINITY};
    for (int i = 0; i < n_rows; i++) {
        const double *r = rows + 7 * i;
        double L[3];
        if (r[0] < lo_t || r[0] > hi_t || r[6] < 0.0 ||
            msyn_atlas_land_at(h, a->ball_radius, a->gravity, a->dt, r + 1, r + 4, L))
            continue;
        double e = fabs(hypot(L[0] - a->spawn[0], L[1] - a->spawn[1]) - d);
        double tr = (r[0] - release_ref) / release_scale;
        double cost = e * e / (ls * ls) + w_release * tr * tr;
        if (cost < best.cost)
            best = (msyn_release_pick){.row = i, .cost = cost, .error = e, .L = {L[0], L[1], L[2]}};
    }
    return best;
}

static msyn_throw_shape shape_of(const cell_ctx *f, const double *x)
{
    int N = f->a->n_syn;
    msyn_throw_shape sh = f->base;
    if (f->mode == 3) {
        for (int j = 0; j < N; j++)
            for (int b = 0; b < MSYN_ST_BURSTS; b++)
                sh.burst_on[j][b] = x[2 * (j * MSYN_ST_BURSTS + b)],
                sh.burst_len[j][b] = x[2 * (j * MSYN_ST_BURSTS + b) + 1];
        return sh;
    }
    for (int j = 0; j < N; j++)
        if (f->mode == 0)
            sh.gain[j] = fmin(f->o->gain_max, f->base.gain[j] * x[0]);
        else
            sh.gain[j] = x[j];
    if (f->mode == 2) {
        sh.pace = exp(x[2 * N]);
        for (int j = 0; j < N; j++)
            sh.shift[j] = x[N + j];
    }
    return sh;
}

// The smooth family's change from the recorded C(t) (the cost's w_change term).
static double smooth_change(const msyn_atlas_options *o, int N, const msyn_throw_shape *sh)
{
    double mean = 0;
    for (int j = 0; j < N; j++)
        mean += sh->gain[j] / N;
    double change = pow(log(sh->pace) / o->pace_scale, 2) + o->w_gain * N * (mean - 1) * (mean - 1);
    for (int j = 0; j < N; j++)
        change += pow((sh->gain[j] - mean) / o->gain_spread, 2) + pow(sh->shift[j] / o->shift_scale, 2);
    return change;
}

// The burst family's change from the start's bursts (so neighbours stay alike).
static double burst_change(const cell_ctx *f, const msyn_throw_shape *sh)
{
    double change = 0;
    for (int j = 0; j < f->a->n_syn; j++)
        for (int b = 0; b < MSYN_ST_BURSTS; b++)
            change += pow((sh->burst_on[j][b] - f->base.burst_on[j][b]) / f->o->burst_scale, 2) +
                      pow((sh->burst_len[j][b] - f->base.burst_len[j][b]) / f->o->burst_scale, 2);
    return change;
}

static double cell_cost(unsigned nx, const double *x, double *grad, void *data)
{
    (void)nx, (void)grad;
    cell_ctx *f = data;
    const msyn_atlas_options *o = f->o;
    int N = f->a->n_syn, n_rows = 0;
    msyn_throw_shape sh = shape_of(f, x);
    msyn_skel_throw_change c = msyn_throw_shape_change(f->a, &sh);
    f->rollouts++;
    if (msyn_skel_throw_hold(f->s, &c, f->hi_t + f->a->dt, f->rows, f->cap, &n_rows)) {
        f->diverged++;
        return 1e6;
    }
    msyn_release_pick p = msyn_atlas_pick_release(f->a, f->rows, n_rows, f->d, f->h, f->lo_t, f->hi_t,
                                  o->landing_scale, o->w_release, o->release_scale, f->release_ref);
    if (p.row < 0)
        return 1e6;
    double change = f->mode == 3 ? burst_change(f, &sh) : smooth_change(o, N, &sh);
    double cost = p.cost + o->w_change * change;
    if (cost < f->best_cost) {
        f->best_cost = cost, f->best_error = p.error, f->best = sh;
        memcpy(f->best_row, f->rows + 7 * p.row, sizeof f->best_row);
        memcpy(f->best_L, p.L, sizeof f->best_L);
    }
    // a gain on the whole C(t) is a line search, the bursts a fallback: done once within stop_error
    if (p.error < o->stop_error && f->opt && (f->mode == 0 || f->mode == 3))
        nlopt_force_stop(f->opt);
    return cost;
}

// The cell from its fit's best throw.
static void fill_cell(const cell_ctx *f, msyn_atlas_cell *c)
{
    const msyn_throw_atlas *a = f->a;
    c->d = f->d, c->h = f->h;
    c->shape = f->best;
    c->shape.release = f->best_row[0] - 0.5 * a->dt;
    c->error = f->best_error;
    c->reachable = c->error <= a->reach_radius;
    c->bursts = c->shape.bursts;
    c->landing[0] = f->best_L[0] - a->spawn[0], c->landing[1] = f->best_L[1] - a->spawn[1];
    c->landing[2] = f->h;
    c->bearing = atan2(c->landing[1], c->landing[0]);
    for (int k = 0; k < 3; k++)
        c->release_pos[k] = f->best_row[1 + k] - (k < 2 ? a->spawn[k] : 0.0),
        c->release_vel[k] = f->best_row[4 + k];
    const double *v = c->release_vel;
    c->release_speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    c->release_angle_deg = atan2(v[2], hypot(v[0], v[1])) * 180.0 / M_PI;
    c->correlation = msyn_throw_shape_correlation(a, &c->shape);
    c->rollouts = f->rollouts;
}

// One BOBYQA run over f's coordinates from x within [lo, hi]; with
// population > 0 a CRS2 run instead (global, seeded: the same search every run).
static void optimize_with(cell_ctx *f, int nx, double *x, const double *lo, const double *hi,
                          const double *step0, int evals, int population)
{
    enum { NX = 2 * MSYN_ST_NMAX * MSYN_ST_BURSTS + 1 }; // the most: the bursts'
    double step[NX], l[NX], h[NX];
    for (int i = 0; i < nx && i < NX; i++) {
        l[i] = lo[i], h[i] = hi[i];
        x[i] = fmin(h[i], fmax(l[i], x[i]));
        step[i] = fmin(step0[i], 0.25 * (h[i] - l[i]));
        if (!(step[i] > 0)) // a degenerate range: a fixed coordinate
            step[i] = 0.0, l[i] = h[i] = x[i];
    }
    f->opt = nlopt_create(population > 0 ? NLOPT_GN_CRS2_LM : NLOPT_LN_BOBYQA, (unsigned)nx);
    if (!f->opt)
        return;
    if (population > 0) {
        nlopt_srand(1); // NLopt's generator is per thread: seeded here, every run the same
        nlopt_set_population(f->opt, (unsigned)population);
    }
    nlopt_set_lower_bounds(f->opt, l);
    nlopt_set_upper_bounds(f->opt, h);
    nlopt_set_min_objective(f->opt, cell_cost, f);
    nlopt_set_initial_step(f->opt, step);
    nlopt_set_maxeval(f->opt, evals);
    nlopt_set_xtol_rel(f->opt, 1e-4);
    double fx;
    nlopt_optimize(f->opt, x, &fx);
    nlopt_destroy(f->opt);
    f->opt = NULL;
}

static void optimize(cell_ctx *f, int nx, double *x, const double *lo, const double *hi,
                     const double *step0, int evals)
{
    optimize_with(f, nx, x, lo, hi, step0, evals, 0);
}

// A smooth shape's C(t) as bursts: per synergy its first runs at or above
// 0.5 (up to len_max long); missing ones of length 0 at the recorded release.
static msyn_throw_shape bursts_of(const msyn_throw_atlas *a, const msyn_throw_shape *sm,
                                  double len_max)
{
    msyn_throw_shape b = {.pace = 1.0, .release = sm->release, .bursts = 1};
    msyn_skel_throw_change c = msyn_throw_shape_change(a, sm);
    int N = a->n_syn, nt = a->n_target;
    for (int j = 0; j < N; j++) {
        int k = 0;
        double on = -1;
        b.gain[j] = 1.0;
        for (int i = 0; i < nt; i++) {
            double t = a->t0 + i * a->period;
            double v = msyn_skel_throw_change_value(a->C0, nt, N, a->t0, a->period, &c, j, t);
            if (v >= 0.5 && on < 0)
                on = t;
            if ((v < 0.5 || i == nt - 1) && on >= 0) {
                if (k < MSYN_ST_BURSTS)
                    b.burst_on[j][k] = on, b.burst_len[j][k] = fmin(len_max, t - on), k++;
                on = -1;
            }
        }
        for (; k < MSYN_ST_BURSTS; k++)
            b.burst_on[j][k] = a->pivot, b.burst_len[j][k] = 0.0;
    }
    return b;
}

// The burst fallback from seed: BOBYQA over every burst's onset and length,
// after (global set: a seed not itself a burst cell's) a CRS2 search from it.
// f's best becomes the bursts' only if they land nearer than the smooth best.
static void fit_bursts(cell_ctx *f, const msyn_throw_shape *seed, int global)
{
    const msyn_throw_atlas *a = f->a;
    const msyn_atlas_options *o = f->o;
    int N = a->n_syn, nx = 2 * N * MSYN_ST_BURSTS;
    double T = a->t0 + (a->n_target - 1) * a->period;
    double x[2 * MSYN_ST_NMAX * MSYN_ST_BURSTS], lo[2 * MSYN_ST_NMAX * MSYN_ST_BURSTS],
        hi[2 * MSYN_ST_NMAX * MSYN_ST_BURSTS], step[2 * MSYN_ST_NMAX * MSYN_ST_BURSTS];
    for (int j = 0; j < N; j++)
        for (int b = 0; b < MSYN_ST_BURSTS; b++) {
            int i = 2 * (j * MSYN_ST_BURSTS + b);
            x[i] = seed->burst_on[j][b], lo[i] = a->t0, hi[i] = T, step[i] = 0.02;
            x[i + 1] = seed->burst_len[j][b], lo[i + 1] = 0.0, hi[i + 1] = o->burst_len_max;
            step[i + 1] = 0.02;
        }
    cell_ctx smooth = *f;
    f->lo_t = fmax(a->t0 + a->dt, a->pivot - o->burst_release_window);
    f->hi_t = fmin(T, a->pivot + o->burst_release_window);
    f->mode = 3, f->base = *seed, f->best_cost = INFINITY, f->best_error = INFINITY;
    if (global && o->burst_global_evals > 0) {
        optimize_with(f, nx, x, lo, hi, step, o->burst_global_evals, o->burst_population);
        if (isfinite(f->best_cost)) // the local search from the global one's best
            for (int j = 0; j < N; j++)
                for (int b = 0; b < MSYN_ST_BURSTS; b++)
                    x[2 * (j * MSYN_ST_BURSTS + b)] = f->best.burst_on[j][b],
                    x[2 * (j * MSYN_ST_BURSTS + b) + 1] = f->best.burst_len[j][b];
    }
    if (!(f->best_error < o->stop_error))
        optimize(f, nx, x, lo, hi, step, o->burst_evals);
    if (!(f->best_error < smooth.best_error)) { // the smooth throw stands
        f->best_cost = smooth.best_cost, f->best_error = smooth.best_error, f->best = smooth.best;
        memcpy(f->best_row, smooth.best_row, sizeof f->best_row);
        memcpy(f->best_L, smooth.best_L, sizeof f->best_L);
    }
}

int msyn_throw_atlas_fit_cell(msyn_skel_throw *s, const msyn_throw_atlas *a, double d, double h,
                              const msyn_throw_shape *start, const msyn_atlas_options *o,
                              msyn_atlas_cell *c, char *err, size_t n)
{
    double t_start = msyn_atlas_now();
    int N = a->n_syn;
    if (!(d > 0) || !(h >= 0) || !isfinite(d) || !isfinite(h))
        return msyn_fail(err, n, MSYN_EINVAL, "atlas: cell d %g m must be > 0, h %g m >= 0", d, h);
    cell_ctx f = {.s = s, .a = a, .o = o, .d = d, .h = h, .best_cost = INFINITY,
                  .best_error = INFINITY};
    f.lo_t = fmax(a->t0 + a->dt, a->pivot - o->release_window);
    f.hi_t = fmin(a->t0 + (a->n_target - 1) * a->period, a->pivot + o->release_window);
    double burst_hi = fmin(a->t0 + (a->n_target - 1) * a->period, a->pivot + o->burst_release_window);
    f.cap = (int)ceil((fmax(f.hi_t, burst_hi) - a->t0) / a->dt) + 4 * s->sim.steps_per_sample + 8;
    f.rows = malloc(sizeof(double) * 7 * (size_t)f.cap);
    if (!f.rows)
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    f.base.pace = 1.0;
    for (int j = 0; j < N; j++)
        f.base.gain[j] = 1.0;
    if (start)
        f.base = *start;
    if (!(f.base.pace > 0))
        f.base.pace = 1.0;
    f.release_ref = start ? start->release : a->pivot;
    int from_bursts = start && start->bursts; // continuation keeps the burst family
    // stage 1: the start's C(t) scaled as a whole (the closest to the recorded
    // one: a gain leaves the correlation 1 until the cap)
    double x[2 * MSYN_ST_NMAX + 1] = {1.0}, lo[2 * MSYN_ST_NMAX + 1] = {0.0},
           hi[2 * MSYN_ST_NMAX + 1] = {o->gain_max}, step[2 * MSYN_ST_NMAX + 1] = {0.05};
    if (!from_bursts)
        optimize(&f, 1, x, lo, hi, step, o->evals / 4);
    // stage 2 while short of half the reach radius: every gain; stage 3: every number
    for (f.mode = 1; !from_bursts && f.mode <= 2 && f.best_error > 0.5 * o->reach_radius &&
                     isfinite(f.best_cost) && f.rollouts < o->evals; f.mode++) {
        msyn_throw_shape b = f.best;
        f.base = b;
        for (int j = 0; j < N; j++) {
            x[j] = b.gain[j], lo[j] = 0.0, hi[j] = o->gain_max, step[j] = 0.1;
            x[N + j] = b.shift[j], lo[N + j] = -o->shift_max, hi[N + j] = o->shift_max,
                  step[N + j] = 0.02;
        }
        x[2 * N] = log(b.pace), lo[2 * N] = log(o->pace_min), hi[2 * N] = log(o->pace_max);
        step[2 * N] = 0.05;
        int nx = f.mode == 1 ? N : 2 * N + 1, left = o->evals - f.rollouts;
        optimize(&f, nx, x, lo, hi, step, f.mode == 1 ? left / 2 : left);
    }
    // the burst fallback where no smooth throw reaches
    if (o->burst_evals > 0 && f.best_error > a->reach_radius) {
        msyn_throw_shape seed = from_bursts ? *start
                                : bursts_of(a, isfinite(f.best_cost) ? &f.best : &f.base,
                                            o->burst_len_max);
        fit_bursts(&f, &seed, !from_bursts);
    }
    free(f.rows);
    if (!isfinite(f.best_cost))
        return msyn_fail(err, n, f.diverged ? MSYN_EDIVERGED : MSYN_EOPTIM,
                         "atlas: no throw reaches height %g m for d %g m", h, d);
    memset(c, 0, sizeof *c);
    fill_cell(&f, c);
    c->seconds = msyn_atlas_now() - t_start;
    return 0;
}

// The build's state shared by its jobs.
typedef struct build_ctx {
    msyn_throw_factory make;
    void *make_ctx;
    const msyn_atlas_options *o;
    msyn_throw_atlas *a;
    msyn_skel_throw **sim;     ///< per worker, made on first use
    int *rc;                   ///< per worker
    char (*err)[256];          ///< per worker
    int id0;                   ///< the first row's sweep starts at this column
    int *job;                  ///< job i's cell (wavefront_jobs)
    int *cell_done;            ///< 1: cell i is fitted (under lock)
    pthread_mutex_t lock;
    pthread_cond_t cell_cond;
    atomic_int done;
} build_ctx;

// The worker's throw object (made on its first job); NULL after a failure.
static msyn_skel_throw *worker_sim(build_ctx *b, int worker)
{
    if (b->sim[worker] || b->rc[worker])
        return b->sim[worker];
    msyn_skel_throw *s = calloc(1, sizeof *s);
    if (!s) {
        b->rc[worker] = msyn_fail(b->err[worker], sizeof b->err[worker], MSYN_ENOMEM, "out of memory");
        return NULL;
    }
    b->rc[worker] = b->make(b->make_ctx, s, b->err[worker], sizeof b->err[worker]);
    if (b->rc[worker]) {
        free(s);
        return NULL;
    }
    s->sk->predictive_stops = b->o->predictive_stops;
    return b->sim[worker] = s;
}

// A cell fitted (or, if its fit failed, left at its target with a 1e9 m error).
static void fit_one(build_ctx *b, msyn_skel_throw *s, int ih, int id, const msyn_throw_shape *start)
{
    msyn_throw_atlas *a = b->a;
    msyn_atlas_cell *c = &a->cell[ih * a->nd + id];
    char e[256];
    double d0 = c->d, h0 = c->h;
    // a start no throw of which gets there: the recorded throw instead
    if (msyn_throw_atlas_fit_cell(s, a, d0, h0, start, b->o, c, e, sizeof e) &&
        (!start || msyn_throw_atlas_fit_cell(s, a, d0, h0, NULL, b->o, c, e, sizeof e))) {
        double d = c->d, h = c->h;
        memset(c, 0, sizeof *c);
        c->d = d, c->h = h, c->error = 1e9, c->shape.pace = 1.0; // no throw landed there
        for (int j = 0; j < a->n_syn; j++)
            c->shape.gain[j] = 1.0;
    }
    int done = atomic_fetch_add(&b->done, 1) + 1;
    if (b->o->progress)
        b->o->progress(b->o->progress_ctx, done, a->nd * a->nh, c);
}

// The start of the first row's sweep: the cell nearest the recorded throw's own distance at h.
static int first_cell(const msyn_throw_atlas *a, msyn_skel_throw *s, double h)
{
    msyn_throw_shape rec = {.pace = 1.0};
    for (int j = 0; j < a->n_syn; j++)
        rec.gain[j] = 1.0;
    msyn_skel_throw_change c = msyn_throw_shape_change(a, &rec);
    int cap = (int)ceil((a->pivot + 0.1 - a->t0) / a->dt) + 64, n_rows = 0, best = 0;
    double *rows = malloc(sizeof(double) * 7 * (size_t)cap);
    if (rows && !msyn_skel_throw_hold(s, &c, a->pivot + 0.05, rows, cap, &n_rows)) {
        double L[3], bestd = INFINITY;
        for (int i = 0; i < n_rows; i++) // the recorded release: the row nearest the pivot
            if (fabs(rows[7 * i] - a->pivot) < bestd &&
                !msyn_atlas_land_at(h, a->ball_radius, a->gravity, a->dt, rows + 7 * i + 1,
                                    rows + 7 * i + 4, L)) {
                bestd = fabs(rows[7 * i] - a->pivot);
                double r = hypot(L[0] - a->spawn[0], L[1] - a->spawn[1]);
                best = (int)lround((r - a->d0) / a->dstep);
            }
    }
    free(rows);
    return best < 0 ? 0 : best >= a->nd ? a->nd - 1 : best;
}

// The first row's sweep order: outwards from id0 along d, the two directions
// interleaved (id0, id0 + 1, id0 - 1, id0 + 2, id0 - 2, ..., then whichever
// side is longer). Each cell's predecessor in its direction comes earlier.
static void sweep_order(int nd, int id0, int *order)
{
    int k = 0;
    order[k++] = id0;
    for (int r = 1; k < nd; r++) {
        if (id0 + r < nd)
            order[k++] = id0 + r;
        if (id0 - r >= 0)
            order[k++] = id0 - r;
    }
}

// The jobs' cells in wavefront order: column p of the sweep order and row h
// on wavefront p + h, wavefronts in turn (h ascending within one). A cell
// depends on one cell only (dependency_of), which is on an earlier wavefront
// (the one below it: the wavefront before; the first row's previous cell in
// its direction: earlier in the sweep order).
static void wavefront_jobs(const msyn_throw_atlas *a, const int *order, int *job)
{
    int k = 0;
    for (int w = 0; w < a->nd + a->nh - 1; w++)
        for (int h = 0; h < a->nh && h <= w; h++)
            if (w - h < a->nd)
                job[k++] = h * a->nd + order[w - h];
}

// The cell whose fit cell i starts from, -1 for none: below it, or in the
// first row the one before it in the sweep from id0.
static int dependency_of(const msyn_throw_atlas *a, int id0, int i)
{
    int id = i % a->nd, ih = i / a->nd;
    if (ih > 0)
        return i - a->nd;
    return id == id0 ? -1 : id > id0 ? id - 1 : id + 1;
}

static void wait_cell(build_ctx *b, int i)
{
    pthread_mutex_lock(&b->lock);
    while (!b->cell_done[i])
        pthread_cond_wait(&b->cell_cond, &b->lock);
    pthread_mutex_unlock(&b->lock);
}

static void mark_cell(build_ctx *b, int i)
{
    pthread_mutex_lock(&b->lock);
    b->cell_done[i] = 1;
    pthread_cond_broadcast(&b->cell_cond);
    pthread_mutex_unlock(&b->lock);
}

// The start of first-row cell id: nothing (the recorded throw) for id0; else
// the last reachable cell between id0 and id, walking from id0 towards id
// (id0's own even if it is unreachable) - the serial sweep's continuation.
static const msyn_throw_shape *first_row_start(const msyn_throw_atlas *a, int id0, int id)
{
    if (id == id0)
        return NULL;
    int dir = id > id0 ? 1 : -1, from = id0;
    for (int k = id0 + dir; k != id; k += dir)
        if (a->cell[k].reachable)
            from = k;
    return &a->cell[from].shape;
}

// Job i: cell job[i], once the cell it depends on is done. In the first row
// that is the cell before it in the sweep (so are all the cells between it
// and id0: each waited for its own predecessor), above it the cell below
// (continuation upwards: neighbours in h keep one kind of throw). So every
// cell starts from what the serial sweep gave it, whatever the thread count,
// while the columns overlap.
//
// No deadlock: a cell's dependency is on an earlier wavefront, so its job
// comes earlier; the pool hands jobs out in index order, so a job only ever
// waits on a job already handed out to a worker, and the lowest-index job
// not yet done waits on nothing (its dependency is done), so the build always
// advances. Every job marks its cell done, even when it fits nothing.
static void build_cell(size_t i, int worker, void *ctx)
{
    build_ctx *b = ctx;
    msyn_throw_atlas *a = b->a;
    int cell = b->job[i], dep = dependency_of(a, b->id0, cell);
    if (dep >= 0)
        wait_cell(b, dep);
    msyn_skel_throw *s = worker_sim(b, worker);
    if (s && cell < a->nd)
        fit_one(b, s, 0, cell, first_row_start(a, b->id0, cell));
    else if (s)
        fit_one(b, s, cell / a->nd, cell % a->nd, &a->cell[dep].shape);
    mark_cell(b, cell);
}

// How far the plan interpolated at (d, h) lands beyond d, thrown as planned
// (the interpolated release); 0 if it does not come down there.
static double midway_error(const msyn_throw_atlas *a, msyn_skel_throw *s, double d, double h)
{
    msyn_throw_shape sh;
    double psi, e, L[3], err = 0.0;
    int reach, n_rows = 0;
    if (msyn_throw_atlas_interpolate_raw(a, d, h, &sh, &psi, &e, &reach) || !reach)
        return 0.0;
    int cap = (int)ceil((sh.release + 0.01 - a->t0) / a->dt) + 16;
    double *rows = malloc(sizeof(double) * 7 * (size_t)cap);
    msyn_skel_throw_change c = msyn_throw_shape_change(a, &sh);
    if (rows && !msyn_skel_throw_hold(s, &c, sh.release + 2 * a->dt, rows, cap, &n_rows))
        for (int i = 0; i < n_rows; i++) // the ball leaves at the first step from the release
            if (rows[7 * i] >= sh.release - 1e-9) {
                if (!msyn_atlas_land_at(h, a->ball_radius, a->gravity, a->dt, rows + 7 * i + 1,
                                        rows + 7 * i + 4, L))
                    err = hypot(L[0] - a->spawn[0], L[1] - a->spawn[1]) - d;
                break;
            }
    free(rows);
    return err;
}

// Cell i's midway errors towards its next cells in d and in h.
static void build_midway(size_t i, int worker, void *ctx)
{
    build_ctx *b = ctx;
    msyn_throw_atlas *a = b->a;
    msyn_skel_throw *s = worker_sim(b, worker);
    msyn_atlas_cell *c = &a->cell[i];
    int id = (int)i % a->nd, ih = (int)i / a->nd;
    if (!s || !c->reachable)
        return;
    // between cells of one family only (the plan never blends two)
    if (id + 1 < a->nd && a->cell[i + 1].reachable && a->cell[i + 1].bursts == c->bursts)
        c->mid_d_error = midway_error(a, s, c->d + 0.5 * a->dstep, c->h);
    if (ih + 1 < a->nh && a->cell[i + a->nd].reachable && a->cell[i + a->nd].bursts == c->bursts)
        c->mid_h_error = midway_error(a, s, c->d, c->h + 0.5 * a->hstep);
}

int msyn_throw_atlas_build(msyn_throw_factory make, void *ctx, const msyn_atlas_options *o,
                           msyn_throw_atlas *a, char *err, size_t n)
{
    double t0 = msyn_atlas_now();
    msyn_skel_throw *s = calloc(1, sizeof *s);
    if (!s)
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    int rc = make(ctx, s, err, n), id0 = 0;
    if (!rc) {
        s->sk->predictive_stops = o->predictive_stops;
        rc = msyn_throw_atlas_init(a, s, o, err, n);
        if (!rc)
            id0 = first_cell(a, s, a->h0);
        msyn_skel_throw_free(s);
    }
    free(s);
    if (rc)
        return rc;
    msyn_pool *pool = msyn_pool_create(o->threads, err, n);
    if (!pool) {
        msyn_throw_atlas_free(a);
        return MSYN_ENOMEM;
    }
    int T = msyn_pool_threads(pool);
    build_ctx b = {.make = make, .make_ctx = ctx, .o = o, .a = a};
    b.sim = calloc((size_t)T, sizeof *b.sim);
    b.rc = calloc((size_t)T, sizeof *b.rc);
    b.err = calloc((size_t)T, sizeof *b.err);
    if (!b.sim || !b.rc || !b.err)
        rc = msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    size_t n_cells = (size_t)(a->nd * a->nh);
    int *order = calloc((size_t)a->nd, sizeof *order);
    b.id0 = id0;
    b.job = calloc(n_cells, sizeof *b.job);
    b.cell_done = calloc(n_cells, sizeof *b.cell_done);
    if (!order || !b.job || !b.cell_done)
        rc = msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    else
        sweep_order(a->nd, id0, order), wavefront_jobs(a, order, b.job);
    free(order);
    atomic_init(&b.done, 0);
    pthread_mutex_init(&b.lock, NULL);
    pthread_cond_init(&b.cell_cond, NULL);
    if (!rc)
        msyn_pool_run(pool, n_cells, build_cell, &b);
    if (!rc)
        msyn_pool_run(pool, (size_t)(a->nd * a->nh), build_midway, &b);
    msyn_pool_destroy(pool);
    for (int w = 0; b.sim && w < T; w++) {
        if (!rc && b.rc[w])
            rc = msyn_fail(err, n, b.rc[w], "%s", b.err[w]);
        if (b.sim[w])
            msyn_skel_throw_free(b.sim[w]);
        free(b.sim[w]);
    }
    free(b.sim), free(b.rc), free(b.err), free(b.job), free(b.cell_done);
    pthread_mutex_destroy(&b.lock);
    pthread_cond_destroy(&b.cell_cond);
    if (rc)
        msyn_throw_atlas_free(a);
    else
        a->build_seconds = msyn_atlas_now() - t0;
    return rc;
}

int msyn_throw_atlas_summary(const msyn_throw_atlas *a, double *median_correlation,
                             double *min_release_angle_deg)
{
    int nc = a->nd * a->nh, m = 0;
    double *r = malloc(sizeof(double) * (size_t)(nc ? nc : 1)), lo = INFINITY;
    for (int i = 0; i < nc; i++)
        if (a->cell[i].reachable) {
            if (r && isfinite(a->cell[i].correlation))
                r[m++] = a->cell[i].correlation;
            lo = fmin(lo, a->cell[i].release_angle_deg);
        }
    for (int i = 1; i < m; i++) // insertion sort: a few hundred cells at most
        for (int k = i; k > 0 && r[k - 1] > r[k]; k--) {
            double t = r[k];
            r[k] = r[k - 1], r[k - 1] = t;
        }
    if (median_correlation)
        *median_correlation = m ? (m % 2 ? r[m / 2] : 0.5 * (r[m / 2 - 1] + r[m / 2])) : NAN;
    if (min_release_angle_deg)
        *min_release_angle_deg = isfinite(lo) ? lo : NAN;
    free(r);
    int count = 0;
    for (int i = 0; i < nc; i++)
        count += a->cell[i].reachable;
    return count;
}
