#include "throw_atlas_run.h"
#include "character.h"
#include "cli.h"
#include "json_file.h"
#include "pool.h"
#include "throw_atlas.h"
#include "throw_frames.h"

#include <json.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int msyn_atlas_run_add_target(msyn_atlas_run *r, const char *text)
{
    double *t = r->target[r->n_targets];
    char tail;
    if (r->n_targets + r->n_goals >= MSYN_ATLAS_RUN_MAX_TARGETS ||
        sscanf(text, "%lf,%lf,%lf%c", &t[0], &t[1], &t[2], &tail) != 3 || !isfinite(t[0]) ||
        !isfinite(t[1]) || !isfinite(t[2]) || fabs(t[0]) > 1e3 || fabs(t[1]) > 1e3 ||
        fabs(t[2]) > 1e3) {
        fprintf(stderr, "msyn throw: --target %s: want x,y,z (m, finite, |.| <= 1000), at most %d "
                "targets\n", text, MSYN_ATLAS_RUN_MAX_TARGETS);
        return MSYN_EXIT_BAD_INPUT;
    }
    r->n_targets++;
    return 0;
}

int msyn_atlas_run_add_goal(msyn_atlas_run *r, const char *text)
{
    double *g = r->goal[r->n_goals];
    char tail;
    if (r->n_goals + r->n_targets >= MSYN_ATLAS_RUN_MAX_TARGETS ||
        sscanf(text, "%lf,%lf%c", &g[0], &g[1], &tail) != 2 || !(g[0] > 0 && g[0] <= 100) ||
        !(g[1] >= -90 && g[1] <= 90)) {
        fprintf(stderr, "msyn throw: --release %s: want SPEED,ANGLE_DEG (speed in (0, 100] m/s, "
                "angle in [-90, 90] degrees above horizontal), at most %d targets and goals\n",
                text, MSYN_ATLAS_RUN_MAX_TARGETS);
        return MSYN_EXIT_BAD_INPUT;
    }
    r->n_goals++;
    return 0;
}

static json_object *vec(const double *v)
{
    json_object *a = json_object_new_array();
    for (int k = 0; k < 3; k++)
        json_object_array_add(a, json_object_new_double(v[k]));
    return a;
}

static json_object *target_json(const double *T, const msyn_planned_throw *p, const double *L,
                                double e)
{
    json_object *o = json_object_new_object();
    json_object_object_add(o, "target", vec(T));
    json_object_object_add(o, "landing", vec(L));
    json_object_object_add(o, "landing_error_m", json_object_new_double(e));
    json_object_object_add(o, "predicted_landing", vec(p->predicted_landing));
    json_object_object_add(o, "predicted_error_m", json_object_new_double(p->predicted_error));
    json_object_object_add(o, "plan_us", json_object_new_double(p->plan_us));
    json_object_object_add(o, "refine_ms", json_object_new_double(p->refine_ms));
    json_object_object_add(o, "rollouts", json_object_new_int(p->rollouts));
    json_object_object_add(o, "reachable", json_object_new_boolean(p->reachable));
    json_object_object_add(o, "refined", json_object_new_boolean(p->refined));
    json_object_object_add(o, "heading_rad", json_object_new_double(p->heading));
    json_object_object_add(o, "release_time_s", json_object_new_double(p->shape.release));
    json_object_object_add(o, "hit", json_object_new_boolean(e <= 0.1));
    return o;
}

// A release goal's report entry: the target's, with the goal and the cell it picked.
static json_object *goal_json(const double *goal, const msyn_atlas_cell *c, json_object *o)
{
    json_object *g = json_object_new_object(), *k = json_object_new_object();
    json_object_object_add(g, "speed_mps", json_object_new_double(goal[0]));
    json_object_object_add(g, "angle_deg", json_object_new_double(goal[1]));
    json_object_object_add(o, "release_goal", g);
    json_object_object_add(k, "d", json_object_new_double(c->d));
    json_object_object_add(k, "h", json_object_new_double(c->h));
    json_object_object_add(k, "release_speed_mps", json_object_new_double(c->release_speed));
    json_object_object_add(k, "release_angle_deg", json_object_new_double(c->release_angle_deg));
    json_object_object_add(k, "bursts", json_object_new_boolean(c->bursts));
    json_object_object_add(o, "goal_cell", k);
    return o;
}

// --frames: target i's planned throw again on s (its own frame: the side view
// along the throw, the mat at the plan's d), captured as msyn throw --frames
// does: DIR/frames, DIR/strip.png, DIR/throw.gif for the first target, with
// _K (K = i + 1) for the others. 0 or a code with a message.
static int write_frames(const msyn_atlas_run *r, const msyn_throw_atlas *a, msyn_skel_throw *s,
                        int i, const msyn_planned_throw *p, char *err, size_t n)
{
    msyn_frames *fr = calloc(1, sizeof *fr);
    msyn_skel_throw_result *again = malloc(sizeof *again);
    int rc = fr && again ? 0 : msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    char k[16] = "", name[64], fdir[4096], path[4096], gpath[4096], title[160];
    if (i > 0)
        snprintf(k, sizeof k, "_%d", i + 1);
    if (!rc) {
        msyn_skel_throw_change c = msyn_throw_shape_change(a, &p->shape);
        int stops = s->sk->predictive_stops;
        s->sk->predictive_stops = a->predictive_stops; // the atlas's physics
        fr->t_from = 0.5, s->on_sample = msyn_frames_capture, s->sample_ctx = fr;
        rc = msyn_skel_throw_eval(s, &c, p->shape.release, p->d, again);
        s->on_sample = NULL, s->sample_ctx = NULL, s->sk->predictive_stops = stops;
        if (rc)
            rc = msyn_fail(err, n, rc, "the throw for the frames of target %d failed", i + 1);
    }
    snprintf(title, sizeof title, "target %d: d %.2f m, h %.2f m (%s C(t)), planned", i + 1, p->d,
             p->h, p->shape.bursts ? "burst" : "smooth");
    snprintf(name, sizeof name, "frames%s", k);
    msyn_cli_path(fdir, sizeof fdir, r->out, name);
    if (!rc && msyn_cli_mkdir("throw", fdir))
        rc = msyn_fail(err, n, MSYN_EIO, "cannot create %s", fdir);
    if (!rc) {
        char strip[64], gif[64];
        snprintf(strip, sizeof strip, "strip%s.png", k);
        snprintf(gif, sizeof gif, "throw%s.gif", k);
        rc = msyn_frames_write(fr, fdir, 2, msyn_cli_path(path, sizeof path, r->out, strip),
                               msyn_cli_path(gpath, sizeof gpath, r->out, gif), title, err, n);
    }
    free(fr), free(again);
    return rc;
}

// One target's outcome.
typedef struct target_out {
    int rc;
    char err[512];
    msyn_planned_throw p;
    double L[3], e;
} target_out;

// The targets' jobs: per worker a throw object for the refinement (worker 0:
// the one given; the others made on their first job), per target an outcome.
typedef struct targets_ctx {
    const msyn_atlas_run *r;
    const msyn_throw_atlas *a;
    msyn_skel_throw *given, **own;
    target_out *out;
} targets_ctx;

// The throw object a worker refines with; NULL (message in o) if it cannot be made.
static msyn_skel_throw *worker_throw(targets_ctx *t, int worker, target_out *o)
{
    if (worker == 0 || t->r->refine_ms <= 0) // no refinement: s is only read
        return t->given;
    if (!t->own[worker]) {
        msyn_skel_throw *s = calloc(1, sizeof *s);
        if (!s || !t->r->make) {
            free(s);
            o->rc = MSYN_ENOMEM, snprintf(o->err, sizeof o->err, "no throw for worker %d", worker);
            return NULL;
        }
        if ((o->rc = t->r->make(t->r->make_ctx, s, o->err, sizeof o->err))) {
            free(s);
            return NULL;
        }
        t->own[worker] = s;
    }
    return t->own[worker];
}

// Job i: plan and execute target i into its outcome.
static void one(size_t i, int worker, void *ctx)
{
    targets_ctx *t = ctx;
    target_out *o = &t->out[i];
    msyn_skel_throw *s = worker_throw(t, worker, o);
    if (!s)
        return;
    msyn_character_def def = msyn_default_character_def();
    msyn_character_def_set_throw(&def, s);
    msyn_thrower_place place = msyn_character_place(&def);
    msyn_plan_options po = msyn_default_plan_options();
    po.sim = t->r->refine_ms > 0 ? s : NULL;
    po.refine_ms = t->r->refine_ms;
    const double *T = t->r->target[i];
    o->rc = msyn_throw_plan(t->a, &place, T, &po, &o->p, o->err, sizeof o->err);
    if (!o->rc)
        o->rc = msyn_character_throw_plan(&def, t->a, &o->p, T, o->L, NULL, o->err, sizeof o->err);
    if (!o->rc)
        o->e = sqrt(pow(o->L[0] - T[0], 2) + pow(o->L[1] - T[1], 2) + pow(o->L[2] - T[2], 2));
}

// Target i's line on stdout.
static void print_target(const double *T, const target_out *o)
{
    const msyn_planned_throw *p = &o->p;
    printf("target (%.2f, %.2f, %.2f) m: d %.2f m, h %.2f m, %s; planned in %.1f us%s, refined "
           "%.1f ms (%d rollouts); lands (%.3f, %.3f, %.3f), %.1f cm off (predicted %.1f cm): %s\n",
           T[0], T[1], T[2], p->d, p->h, p->reachable ? "reachable" : "OUTSIDE the reachable region",
           p->plan_us, "", p->refine_ms, p->rollouts, o->L[0], o->L[1], o->L[2], 100 * o->e,
           100 * p->predicted_error, o->e <= 0.1 ? "hit (within 10 cm)" : "MISSED");
}

// Every target on a pool of r->threads, then, in target order, the lines and
// report entries; 0 or a code with a message (the first target that failed).
static int run_targets(const msyn_atlas_run *r, const msyn_throw_atlas *a, msyn_skel_throw *s,
                       const int *goal_cell, json_object *arr, int *hits, char *err, size_t n)
{
    msyn_pool *pool = msyn_pool_create(r->make || r->refine_ms <= 0 ? r->threads : 1, err, n);
    if (!pool)
        return MSYN_ENOMEM;
    int T = msyn_pool_threads(pool), rc = 0;
    targets_ctx t = {.r = r, .a = a, .given = s, .own = calloc((size_t)T, sizeof *t.own),
                     .out = calloc((size_t)r->n_targets, sizeof *t.out)};
    if (!t.own || !t.out)
        rc = MSYN_ENOMEM, snprintf(err, n, "out of memory");
    else
        msyn_pool_run(pool, (size_t)r->n_targets, one, &t);
    msyn_pool_destroy(pool);
    for (int i = 0; !rc && i < r->n_targets; i++) {
        const target_out *o = &t.out[i];
        if ((rc = o->rc)) {
            snprintf(err, n, "%s", o->err);
            break;
        }
        int g = i - (r->n_targets - r->n_goals); // release goals come after the targets
        if (g >= 0)
            printf("release goal %.2f m/s, %.1f deg: nearest cell's release %.2f m/s, %.1f deg; ",
                   r->goal[g][0], r->goal[g][1], a->cell[goal_cell[g]].release_speed,
                   a->cell[goal_cell[g]].release_angle_deg);
        print_target(r->target[i], o);
        *hits += o->e <= 0.1;
        json_object *e = target_json(r->target[i], &o->p, o->L, o->e);
        json_object_array_add(arr, g >= 0 ? goal_json(r->goal[g], &a->cell[goal_cell[g]], e) : e);
    }
    if (!rc && r->frames && msyn_cli_mkdir("throw", r->out))
        rc = MSYN_EIO, snprintf(err, n, "cannot create %s", r->out);
    for (int i = 0; !rc && r->frames && i < r->n_targets; i++)
        rc = write_frames(r, a, s, i, &t.out[i].p, err, n);
    for (int w = 0; t.own && w < T; w++)
        if (t.own[w]) {
            msyn_skel_throw_free(t.own[w]);
            free(t.own[w]);
        }
    free(t.own), free(t.out);
    return rc;
}

// The release goals as targets after r's own: each the reachable cell
// nearest it, at (d, 0, h) (the thrower at the origin, z up); 0 or MSYN_EINVAL.
static int add_goals(msyn_atlas_run *all, const msyn_throw_atlas *a, int *goal_cell, char *err,
                     size_t n)
{
    for (int g = 0; g < all->n_goals; g++) {
        double d, h;
        if (msyn_throw_atlas_release_goal(a, all->goal[g][0], all->goal[g][1], &d, &h, &goal_cell[g]))
            return msyn_fail(err, n, MSYN_EINVAL, "%s: no reachable cell for --release %g,%g",
                             all->atlas, all->goal[g][0], all->goal[g][1]);
        double *T = all->target[all->n_targets++];
        T[0] = d, T[1] = 0.0, T[2] = h;
    }
    return 0;
}

int msyn_atlas_run_targets(const msyn_atlas_run *r, msyn_skel_throw *s)
{
    char err[512], path[4096];
    msyn_throw_atlas a;
    msyn_atlas_run all = *r;
    int goal_cell[MSYN_ATLAS_RUN_MAX_TARGETS];
    int rc = msyn_throw_atlas_read(r->atlas, &a, err, sizeof err);
    if (!rc && ((rc = msyn_throw_atlas_check(&a, s, r->atlas, err, sizeof err)) ||
                (rc = add_goals(&all, &a, goal_cell, err, sizeof err))))
        msyn_throw_atlas_free(&a);
    if (rc) {
        fprintf(stderr, "msyn throw: %s\n", err);
        return rc == MSYN_ENOMEM ? MSYN_EXIT_INTERNAL : MSYN_EXIT_BAD_INPUT;
    }
    r = &all;
    json_object *o = json_object_new_object(), *arr = json_object_new_array();
    int hits = 0;
    rc = run_targets(r, &a, s, goal_cell, arr, &hits, err, sizeof err);
    json_object_object_add(o, "atlas", json_object_new_string(r->atlas));
    json_object_object_add(o, "targets", arr);
    json_object_object_add(o, "targets_hit", json_object_new_int(hits));
    if (!rc && msyn_cli_mkdir("throw", r->out))
        rc = MSYN_EIO, snprintf(err, sizeof err, "cannot create %s", r->out);
    else if (!rc)
        rc = msyn_json_write_file(r->report ? r->report
                                            : msyn_cli_path(path, sizeof path, r->out, "report.json"),
                                  o, err, sizeof err);
    json_object_put(o);
    msyn_throw_atlas_free(&a);
    if (rc)
        fprintf(stderr, "msyn throw: %s\n", err);
    else
        printf("%d of %d targets hit (within 10 cm)\n", hits, r->n_targets);
    return rc ? MSYN_EXIT_INTERNAL : MSYN_EXIT_OK;
}
