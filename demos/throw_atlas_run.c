#include "throw_atlas_run.h"
#include "character.h"
#include "cli.h"
#include "json_file.h"
#include "throw_atlas.h"

#include <json.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

int msyn_atlas_run_add_target(msyn_atlas_run *r, const char *text)
{
    double *t = r->target[r->n_targets];
    char tail;
    if (r->n_targets == MSYN_ATLAS_RUN_MAX_TARGETS ||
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

// Plan and execute target i; 0 or a code with a message.
static int one(const msyn_atlas_run *r, const msyn_throw_atlas *a, msyn_skel_throw *s, int i,
               json_object *arr, int *hits, char *err, size_t n)
{
    msyn_character_def def = msyn_default_character_def();
    msyn_character_def_set_throw(&def, s);
    msyn_thrower_place place = msyn_character_place(&def);
    msyn_plan_options po = msyn_default_plan_options();
    po.sim = r->refine_ms > 0 ? s : NULL;
    po.refine_ms = r->refine_ms;
    msyn_planned_throw p;
    double L[3];
    const double *T = r->target[i];
    int rc = msyn_throw_plan(a, &place, T, &po, &p, err, n);
    if (!rc)
        rc = msyn_character_throw_plan(&def, a, &p, T, L, NULL, err, n);
    if (rc)
        return rc;
    double e = sqrt(pow(L[0] - T[0], 2) + pow(L[1] - T[1], 2) + pow(L[2] - T[2], 2));
    *hits += e <= 0.1;
    printf("target (%.2f, %.2f, %.2f) m: d %.2f m, h %.2f m, %s; planned in %.1f us%s, refined "
           "%.1f ms (%d rollouts); lands (%.3f, %.3f, %.3f), %.1f cm off (predicted %.1f cm): %s\n",
           T[0], T[1], T[2], p.d, p.h, p.reachable ? "reachable" : "OUTSIDE the reachable region",
           p.plan_us, "", p.refine_ms, p.rollouts, L[0], L[1], L[2], 100 * e,
           100 * p.predicted_error, e <= 0.1 ? "hit (within 10 cm)" : "MISSED");
    json_object_array_add(arr, target_json(T, &p, L, e));
    return 0;
}

int msyn_atlas_run_targets(const msyn_atlas_run *r, msyn_skel_throw *s)
{
    char err[512], path[4096];
    msyn_throw_atlas a;
    int rc = msyn_throw_atlas_read(r->atlas, &a, err, sizeof err);
    if (!rc && (rc = msyn_throw_atlas_check(&a, s, r->atlas, err, sizeof err)))
        msyn_throw_atlas_free(&a);
    if (rc) {
        fprintf(stderr, "msyn throw: %s\n", err);
        return rc == MSYN_ENOMEM ? MSYN_EXIT_INTERNAL : MSYN_EXIT_BAD_INPUT;
    }
    json_object *o = json_object_new_object(), *arr = json_object_new_array();
    int hits = 0;
    for (int i = 0; !rc && i < r->n_targets; i++)
        rc = one(r, &a, s, i, arr, &hits, err, sizeof err);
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
