// The run-time plan: bilinear interpolation of the atlas's cells, then an
// optional refinement within a rollout and wall-clock budget.
#include "throw_atlas.h"
#include "throw_atlas_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

msyn_plan_options msyn_default_plan_options(void)
{
    msyn_plan_options o = {.sim = NULL, .refine_ms = 0.0, .max_rollouts = 6, .tolerance = 0.005,
                           .release_adjust = 0.05};
    return o;
}

// Accumulates a weighted average of cells.
typedef struct blend {
    double w, gain[MSYN_ST_NMAX], shift[MSYN_ST_NMAX], pace, release, bx, by, err;
    double on[MSYN_ST_NMAX][MSYN_ST_BURSTS], len[MSYN_ST_NMAX][MSYN_ST_BURSTS];
} blend;

static void blend_add(blend *b, const msyn_throw_atlas *a, const msyn_atlas_cell *c, double w)
{
    b->w += w;
    for (int j = 0; j < a->n_syn; j++)
        b->gain[j] += w * c->shape.gain[j], b->shift[j] += w * c->shape.shift[j];
    for (int j = 0; j < a->n_syn; j++)
        for (int k = 0; k < MSYN_ST_BURSTS; k++)
            b->on[j][k] += w * c->shape.burst_on[j][k], b->len[j][k] += w * c->shape.burst_len[j][k];
    b->pace += w * c->shape.pace, b->release += w * c->shape.release;
    b->bx += w * cos(c->bearing), b->by += w * sin(c->bearing);
    b->err += w * (hypot(c->landing[0], c->landing[1]) - c->d);
}

int msyn_throw_atlas_interpolate_raw(const msyn_throw_atlas *a, double d, double h,
                                     msyn_throw_shape *sh, double *bearing, double *dist_error,
                                     int *reachable)
{
    if (!isfinite(d) || !isfinite(h))
        return MSYN_EINVAL;
    double fd = (d - a->d0) / a->dstep, fh = (h - a->h0) / a->hstep;
    const double eps = 1e-9;
    int in_grid = fd >= -eps && fd <= a->nd - 1 + eps && fh >= -eps && fh <= a->nh - 1 + eps;
    blend b = {0};
    int all = 1, family = 0;
    if (in_grid) {
        fd = fmin(fmax(fd, 0.0), a->nd - 1), fh = fmin(fmax(fh, 0.0), a->nh - 1);
        int i0 = a->nd > 1 ? (int)fmin(floor(fd), a->nd - 2) : 0;
        int k0 = a->nh > 1 ? (int)fmin(floor(fh), a->nh - 2) : 0;
        double u = fd - i0, v = fh - k0, wmax = 0;
        // one family only: the family of the reachable corner of largest weight
        for (int pass = 0; pass < 2; pass++)
            for (int dk = 0; dk <= (a->nh > 1); dk++)
                for (int di = 0; di <= (a->nd > 1); di++) {
                    double w = (di ? u : 1 - u) * (dk ? v : 1 - v);
                    if (!(w > 0))
                        continue;
                    const msyn_atlas_cell *c = &a->cell[(k0 + dk) * a->nd + i0 + di];
                    if (pass == 0 && c->reachable && w > wmax)
                        wmax = w, family = c->bursts;
                    else if (pass == 1 && c->reachable && c->bursts == family)
                        blend_add(&b, a, c, w);
                    else if (pass == 1)
                        all = 0;
                }
    }
    if (!(b.w > 0)) { // the nearest reachable cell
        double best = INFINITY;
        const msyn_atlas_cell *near = NULL;
        for (int i = 0; i < a->nd * a->nh; i++) {
            const msyn_atlas_cell *c = &a->cell[i];
            double r = hypot(c->d - d, c->h - h);
            if (c->reachable && r < best)
                best = r, near = c;
        }
        if (!near)
            return MSYN_EINVAL;
        memset(&b, 0, sizeof b);
        blend_add(&b, a, near, 1.0);
        in_grid = 0, family = near->bursts;
    }
    memset(sh, 0, sizeof *sh);
    for (int j = 0; j < a->n_syn; j++)
        sh->gain[j] = b.gain[j] / b.w, sh->shift[j] = b.shift[j] / b.w;
    sh->pace = b.pace / b.w, sh->release = b.release / b.w;
    sh->bursts = family;
    for (int j = 0; family && j < a->n_syn; j++)
        for (int k = 0; k < MSYN_ST_BURSTS; k++)
            sh->burst_on[j][k] = b.on[j][k] / b.w, sh->burst_len[j][k] = b.len[j][k] / b.w;
    *bearing = atan2(b.by, b.bx);
    *dist_error = b.err / b.w;
    *reachable = in_grid && all;
    return 0;
}

// The midway errors at (d, h): each bump-weighted, blended bilinearly along
// the other axis (0 outside the grid).
static double midway(const msyn_throw_atlas *a, double d, double h)
{
    double fd = (d - a->d0) / a->dstep, fh = (h - a->h0) / a->hstep;
    if (!(fd >= 0 && fd <= a->nd - 1 && fh >= 0 && fh <= a->nh - 1))
        return 0.0;
    int i0 = a->nd > 1 ? (int)fmin(floor(fd), a->nd - 2) : 0;
    int k0 = a->nh > 1 ? (int)fmin(floor(fh), a->nh - 2) : 0;
    double u = fd - i0, v = fh - k0;
    const msyn_atlas_cell *c = &a->cell[k0 * a->nd + i0];
    double md = c->mid_d_error, mh = c->mid_h_error;
    if (a->nh > 1)
        md = (1 - v) * md + v * c[a->nd].mid_d_error;
    if (a->nd > 1)
        mh = (1 - u) * mh + u * c[1].mid_h_error;
    return (a->nd > 1 ? 4 * u * (1 - u) * md : 0.0) + (a->nh > 1 ? 4 * v * (1 - v) * mh : 0.0);
}

int msyn_throw_atlas_interpolate(const msyn_throw_atlas *a, double d, double h,
                                 msyn_throw_shape *sh, double *bearing, double *dist_error,
                                 int *reachable)
{
    int rc = msyn_throw_atlas_interpolate_raw(a, d, h, sh, bearing, dist_error, reachable);
    double delta = rc ? 0.0 : midway(a, d, h);
    if (delta != 0.0) { // ask for the distance that lands at d
        int r2;
        double q = d - delta;
        rc = msyn_throw_atlas_interpolate_raw(a, q, h, sh, bearing, dist_error, &r2);
        if (!rc)
            *dist_error = (q + delta + *dist_error) - d;
    }
    return rc;
}

void msyn_throw_plan_coeffs(const msyn_throw_atlas *a, const msyn_planned_throw *p, double *C)
{
    msyn_skel_throw_change c = msyn_throw_shape_change(a, &p->shape);
    for (int k = 0; k < a->n_target; k++)
        for (int j = 0; j < a->n_syn; j++)
            C[k * a->n_syn + j] = msyn_skel_throw_change_value(
                a->C0, a->n_target, a->n_syn, a->t0, a->period, &c, j, a->t0 + k * a->period);
}

// The target in the thrower's terms: height h along up, horizontal distance d
// and unit direction dir (world), bearing beta in the character's base frame
// (forward +x for heading 0, left = up x +x).
typedef struct aim {
    double h, d, dir[3], beta;
    double up[3], pos[3];
} aim;

static int aim_of(const msyn_thrower_place *pl, const double *target, aim *m)
{
    double un = sqrt(pl->up[0] * pl->up[0] + pl->up[1] * pl->up[1] + pl->up[2] * pl->up[2]);
    if (!(un > 0) || !isfinite(un))
        return 1;
    double rel[3];
    for (int k = 0; k < 3; k++) {
        m->up[k] = pl->up[k] / un, m->pos[k] = pl->position[k];
        rel[k] = target[k] - pl->position[k];
        if (!isfinite(rel[k]))
            return 1;
    }
    m->h = rel[0] * m->up[0] + rel[1] * m->up[1] + rel[2] * m->up[2];
    double hz[3];
    for (int k = 0; k < 3; k++)
        hz[k] = rel[k] - m->h * m->up[k];
    m->d = sqrt(hz[0] * hz[0] + hz[1] * hz[1] + hz[2] * hz[2]);
    double x[3] = {1, 0, 0}, left[3] = {m->up[1] * x[2] - m->up[2] * x[1],
                                        m->up[2] * x[0] - m->up[0] * x[2],
                                        m->up[0] * x[1] - m->up[1] * x[0]};
    for (int k = 0; k < 3; k++)
        m->dir[k] = m->d > 0 ? hz[k] / m->d : x[k];
    m->beta = atan2(m->dir[0] * left[0] + m->dir[1] * left[1] + m->dir[2] * left[2],
                    m->dir[0] * x[0] + m->dir[1] * x[1] + m->dir[2] * x[2]);
    return 0;
}

// The plan from a shape landing at radius r and bearing psi (character frame).
static void set_plan(msyn_planned_throw *p, const aim *m, const msyn_throw_shape *sh, double r,
                     double psi)
{
    p->shape = *sh;
    p->bearing = psi;
    p->heading = remainder(m->beta - psi, 2 * M_PI);
    for (int k = 0; k < 3; k++)
        p->predicted_landing[k] = m->pos[k] + m->h * m->up[k] + r * m->dir[k];
    p->predicted_error = fabs(r - m->d);
}

// Refinement: held rollouts of the plan asked for at distance q, each with its
// release solved near the planned one; secant steps on q until the landing is
// within tolerance or the budget is spent. The best rollout becomes the plan.
static int refine(const msyn_throw_atlas *a, const aim *m, const msyn_plan_options *o,
                  msyn_planned_throw *p, char *err, size_t n)
{
    double t0 = msyn_atlas_now(), last = 0.0;
    msyn_skel_throw *s = o->sim;
    s->sk->predictive_stops = a->predictive_stops;
    int cap = (int)ceil((a->t0 + (a->n_target - 1) * a->period) / a->dt) + 16;
    double *rows = malloc(sizeof(double) * 7 * (size_t)cap);
    if (!rows)
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    double q = m->d, q_prev = NAN, r_prev = NAN, best = INFINITY;
    int rc = 0;
    while (p->rollouts < o->max_rollouts && !rc) {
        double spent = msyn_atlas_now() - t0;
        if (1e3 * (spent + last) > o->refine_ms)
            break;
        msyn_throw_shape sh;
        double psi, e;
        int reach;
        if (msyn_throw_atlas_interpolate(a, q, m->h, &sh, &psi, &e, &reach))
            break;
        msyn_skel_throw_change c = msyn_throw_shape_change(a, &sh);
        double start = msyn_atlas_now();
        int n_rows = 0;
        rc = msyn_skel_throw_hold(s, &c, sh.release + o->release_adjust + a->dt, rows, cap, &n_rows);
        p->rollouts++;
        last = msyn_atlas_now() - start;
        if (rc) {
            rc = msyn_fail(err, n, rc, "throw plan: a refinement rollout diverged");
            break;
        }
        msyn_release_pick pk = msyn_atlas_pick_release(a, rows, n_rows, m->d, m->h,
                                                       sh.release - o->release_adjust,
                                                       sh.release + o->release_adjust + 0.5 * a->dt,
                                                       0.01, 1e-4, 0.01, sh.release);
        if (pk.row < 0) { // nothing comes down at h: ask the atlas for a longer throw
            q += 0.5 * a->dstep;
            continue;
        }
        double Lx = pk.L[0] - a->spawn[0], Ly = pk.L[1] - a->spawn[1], r = hypot(Lx, Ly);
        if (pk.error < best) {
            best = pk.error;
            sh.release = rows[7 * pk.row] - 0.5 * a->dt;
            set_plan(p, m, &sh, r, atan2(Ly, Lx));
            p->refined = 1;
        }
        if (best <= o->tolerance)
            break;
        double slope = 1.0;
        if (isfinite(q_prev) && fabs(q - q_prev) > 1e-6) {
            double sl = (r - r_prev) / (q - q_prev);
            if (sl > 0.2 && sl < 5.0)
                slope = sl;
        }
        q_prev = q, r_prev = r;
        q += (m->d - r) / slope;
    }
    free(rows);
    p->refine_ms = 1e3 * (msyn_atlas_now() - t0);
    return rc;
}

int msyn_throw_plan(const msyn_throw_atlas *a, const msyn_thrower_place *place,
                    const double target[3], const msyn_plan_options *o, msyn_planned_throw *p,
                    char *err, size_t n)
{
    double t0 = msyn_atlas_now();
    msyn_plan_options defaults = msyn_default_plan_options();
    if (!o)
        o = &defaults;
    memset(p, 0, sizeof *p);
    aim m;
    if (!target || !place || aim_of(place, target, &m))
        return msyn_fail(err, n, MSYN_EINVAL, "throw plan: target, position and up must be "
                         "finite, up non-zero");
    p->d = m.d, p->h = m.h;
    double psi, e;
    msyn_throw_shape sh;
    if (msyn_throw_atlas_interpolate(a, m.d, m.h, &sh, &psi, &e, &p->reachable))
        return msyn_fail(err, n, MSYN_EINVAL, "throw plan: the atlas has no reachable cell");
    set_plan(p, &m, &sh, m.d + e, psi);
    p->plan_us = 1e6 * (msyn_atlas_now() - t0);
    if (!o->sim || !(o->refine_ms > 0) || o->max_rollouts < 1)
        return 0;
    return refine(a, &m, o, p, err, n);
}

int msyn_throw_atlas_release_goal(const msyn_throw_atlas *a, double speed, double angle_deg,
                                  double *d, double *h, int *cell)
{
    if (!isfinite(speed) || !isfinite(angle_deg))
        return MSYN_EINVAL;
    int best = -1;
    double bd = INFINITY;
    for (int i = 0; i < a->nd * a->nh; i++) {
        const msyn_atlas_cell *c = &a->cell[i];
        double r = pow(c->release_speed - speed, 2) + pow((c->release_angle_deg - angle_deg) / 10, 2);
        if (c->reachable && r < bd)
            bd = r, best = i;
    }
    if (best < 0)
        return MSYN_EINVAL;
    *d = a->cell[best].d, *h = a->cell[best].h;
    if (cell)
        *cell = best;
    return 0;
}
