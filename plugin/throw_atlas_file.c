// The atlas as a JSON file: written whole (atomically), read with every field
// checked (present, finite, in range), the file and field named on failure.
#include "throw_atlas.h"
#include "json_file.h"
#include "text_file.h"

#include <json.h>
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

static json_object *num_array(const double *v, int n)
{
    json_object *a = json_object_new_array();
    for (int i = 0; i < n; i++)
        json_object_array_add(a, json_object_new_double(v[i]));
    return a;
}

static json_object *cell_json(const msyn_throw_atlas *a, const msyn_atlas_cell *c)
{
    json_object *o = json_object_new_object();
    json_object_object_add(o, "d", json_object_new_double(c->d));
    json_object_object_add(o, "h", json_object_new_double(c->h));
    json_object_object_add(o, "reachable", json_object_new_boolean(c->reachable));
    json_object_object_add(o, "bursts", json_object_new_boolean(c->bursts));
    json_object_object_add(o, "landing_error_m", json_object_new_double(c->error));
    json_object_object_add(o, "gain", num_array(c->shape.gain, a->n_syn));
    json_object_object_add(o, "shift_s", num_array(c->shape.shift, a->n_syn));
    json_object_object_add(o, "pace", json_object_new_double(c->shape.pace));
    json_object_object_add(o, "release_time_s", json_object_new_double(c->shape.release));
    if (c->bursts) { // per synergy its bursts' onsets and lengths (s)
        json_object *on = json_object_new_array(), *len = json_object_new_array();
        for (int j = 0; j < a->n_syn; j++) {
            json_object_array_add(on, num_array(c->shape.burst_on[j], MSYN_ST_BURSTS));
            json_object_array_add(len, num_array(c->shape.burst_len[j], MSYN_ST_BURSTS));
        }
        json_object_object_add(o, "burst_on_s", on);
        json_object_object_add(o, "burst_len_s", len);
    }
    json_object_object_add(o, "landing", num_array(c->landing, 3));
    json_object_object_add(o, "bearing_rad", json_object_new_double(c->bearing));
    json_object_object_add(o, "release_pos", num_array(c->release_pos, 3));
    json_object_object_add(o, "release_vel", num_array(c->release_vel, 3));
    json_object_object_add(o, "release_speed_mps", json_object_new_double(c->release_speed));
    json_object_object_add(o, "release_angle_deg", json_object_new_double(c->release_angle_deg));
    json_object_object_add(o, "c_correlation", json_object_new_double(c->correlation));
    json_object_object_add(o, "mid_d_error_m", json_object_new_double(c->mid_d_error));
    json_object_object_add(o, "mid_h_error_m", json_object_new_double(c->mid_h_error));
    json_object_object_add(o, "rollouts", json_object_new_int(c->rollouts));
    return o;
}

int msyn_throw_atlas_write(const char *path, const msyn_throw_atlas *a, char *err, size_t n)
{
    json_object *o = json_object_new_object();
    json_object_object_add(o, "format", json_object_new_string(MSYN_ATLAS_FORMAT));
    json_object_object_add(o, "version", json_object_new_int(MSYN_ATLAS_VERSION));
    json_object_object_add(o, "model_fingerprint", json_object_new_string(a->model_fp));
    json_object_object_add(o, "synergy_fingerprint", json_object_new_string(a->synergy_fp));
    double grid[6] = {a->d0, a->dstep, (double)a->nd, a->h0, a->hstep, (double)a->nh};
    json_object *g = json_object_new_object();
    json_object_object_add(g, "d0", json_object_new_double(grid[0]));
    json_object_object_add(g, "d_step", json_object_new_double(grid[1]));
    json_object_object_add(g, "nd", json_object_new_int(a->nd));
    json_object_object_add(g, "h0", json_object_new_double(grid[3]));
    json_object_object_add(g, "h_step", json_object_new_double(grid[4]));
    json_object_object_add(g, "nh", json_object_new_int(a->nh));
    json_object_object_add(o, "grid", g);
    json_object_object_add(o, "n_synergies", json_object_new_int(a->n_syn));
    json_object_object_add(o, "n_target", json_object_new_int(a->n_target));
    json_object_object_add(o, "t0", json_object_new_double(a->t0));
    json_object_object_add(o, "period_s", json_object_new_double(a->period));
    json_object_object_add(o, "pivot_s", json_object_new_double(a->pivot));
    json_object_object_add(o, "dt_s", json_object_new_double(a->dt));
    json_object_object_add(o, "reach_radius_m", json_object_new_double(a->reach_radius));
    json_object_object_add(o, "spawn", num_array(a->spawn, 2));
    json_object_object_add(o, "ball_radius_m", json_object_new_double(a->ball_radius));
    json_object_object_add(o, "gravity", json_object_new_double(a->gravity));
    json_object_object_add(o, "predictive_stops", json_object_new_boolean(a->predictive_stops));
    json_object_object_add(o, "C_recorded", num_array(a->C0, a->n_target * a->n_syn));
    json_object *cells = json_object_new_array();
    for (int i = 0; i < a->nd * a->nh; i++)
        json_object_array_add(cells, cell_json(a, &a->cell[i]));
    json_object_object_add(o, "cells", cells);
    int rc = msyn_json_write_file(path, o, err, n);
    json_object_put(o);
    return rc;
}

// Reading: every field through these, which name the file and field on failure.
typedef struct reader {
    const char *path;
    char *err;
    size_t n;
    int rc;
} reader;

static json_object *field(reader *r, json_object *o, const char *where, const char *key,
                          json_type type)
{
    json_object *v = NULL;
    if (r->rc)
        return NULL;
    if (!json_object_object_get_ex(o, key, &v) || !v) {
        r->rc = msyn_fail(r->err, r->n, MSYN_EPARSE, "%s: %s%s is missing", r->path, where, key);
        return NULL;
    }
    int ok = json_object_is_type(v, type) ||
             (type == json_type_double && json_object_is_type(v, json_type_int));
    if (!ok) {
        r->rc = msyn_fail(r->err, r->n, MSYN_EPARSE, "%s: %s%s has the wrong type", r->path,
                          where, key);
        return NULL;
    }
    return v;
}

static double number(reader *r, json_object *o, const char *where, const char *key)
{
    json_object *v = field(r, o, where, key, json_type_double);
    double x = v ? json_object_get_double(v) : 0.0;
    if (v && !isfinite(x)) {
        r->rc = msyn_fail(r->err, r->n, MSYN_EINVAL, "%s: %s%s is not a finite number", r->path,
                          where, key);
        x = 0.0;
    }
    return x;
}

static int integer(reader *r, json_object *o, const char *where, const char *key)
{
    json_object *v = field(r, o, where, key, json_type_int);
    return v ? json_object_get_int(v) : 0;
}

static void array(reader *r, json_object *o, const char *where, const char *key, double *out,
                  int len)
{
    json_object *v = field(r, o, where, key, json_type_array);
    if (!v)
        return;
    if ((int)json_object_array_length(v) != len) {
        r->rc = msyn_fail(r->err, r->n, MSYN_EINVAL, "%s: %s%s has %d numbers, not %d", r->path,
                          where, key, (int)json_object_array_length(v), len);
        return;
    }
    for (int i = 0; i < len && !r->rc; i++) {
        json_object *e = json_object_array_get_idx(v, (size_t)i);
        double x = e ? json_object_get_double(e) : NAN;
        if (!e || !(json_object_is_type(e, json_type_double) || json_object_is_type(e, json_type_int)) ||
            !isfinite(x))
            r->rc = msyn_fail(r->err, r->n, MSYN_EINVAL, "%s: %s%s[%d] is not a finite number",
                              r->path, where, key, i);
        else
            out[i] = x;
    }
}

static void string(reader *r, json_object *o, const char *key, char *out, size_t cap)
{
    json_object *v = field(r, o, "", key, json_type_string);
    if (v)
        snprintf(out, cap, "%s", json_object_get_string(v));
}

// A burst cell's per-synergy arrays (n_syn x MSYN_ST_BURSTS, lengths >= 0).
static void read_bursts(reader *r, json_object *o, const char *where, const char *key, int n_syn,
                        double out[][MSYN_ST_BURSTS], int lengths)
{
    json_object *v = field(r, o, where, key, json_type_array);
    if (v && (int)json_object_array_length(v) != n_syn)
        r->rc = msyn_fail(r->err, r->n, MSYN_EINVAL, "%s: %s%s has %d entries, not %d synergies",
                          r->path, where, key, (int)json_object_array_length(v), n_syn);
    for (int j = 0; v && !r->rc && j < n_syn; j++) {
        char w[80];
        snprintf(w, sizeof w, "%s%s[%d]", where, key, j);
        json_object *holder = json_object_new_object(); // the entry under a name to reuse array()
        json_object_object_add(holder, "", json_object_get(json_object_array_get_idx(v, (size_t)j)));
        array(r, holder, w, "", out[j], MSYN_ST_BURSTS);
        json_object_put(holder);
        for (int b = 0; lengths && !r->rc && b < MSYN_ST_BURSTS; b++)
            if (out[j][b] < 0)
                r->rc = msyn_fail(r->err, r->n, MSYN_EINVAL, "%s: %s[%d] %g must be >= 0", r->path,
                                  w, b, out[j][b]);
    }
}

static void read_cell(reader *r, json_object *o, const msyn_throw_atlas *a, int i,
                      msyn_atlas_cell *c)
{
    char where[48];
    snprintf(where, sizeof where, "cells[%d].", i);
    json_object *b = field(r, o, where, "reachable", json_type_boolean);
    c->reachable = b ? json_object_get_boolean(b) : 0;
    b = field(r, o, where, "bursts", json_type_boolean);
    c->bursts = b ? json_object_get_boolean(b) : 0;
    c->d = number(r, o, where, "d");
    c->h = number(r, o, where, "h");
    c->error = number(r, o, where, "landing_error_m");
    array(r, o, where, "gain", c->shape.gain, a->n_syn);
    array(r, o, where, "shift_s", c->shape.shift, a->n_syn);
    c->shape.pace = number(r, o, where, "pace");
    c->shape.release = number(r, o, where, "release_time_s");
    c->shape.bursts = c->bursts;
    if (c->bursts) {
        read_bursts(r, o, where, "burst_on_s", a->n_syn, c->shape.burst_on, 0);
        read_bursts(r, o, where, "burst_len_s", a->n_syn, c->shape.burst_len, 1);
    }
    array(r, o, where, "landing", c->landing, 3);
    c->bearing = number(r, o, where, "bearing_rad");
    array(r, o, where, "release_pos", c->release_pos, 3);
    array(r, o, where, "release_vel", c->release_vel, 3);
    c->release_speed = number(r, o, where, "release_speed_mps");
    c->release_angle_deg = number(r, o, where, "release_angle_deg");
    c->correlation = number(r, o, where, "c_correlation");
    c->mid_d_error = number(r, o, where, "mid_d_error_m");
    c->mid_h_error = number(r, o, where, "mid_h_error_m");
    c->rollouts = integer(r, o, where, "rollouts");
    if (!r->rc && !(c->shape.pace > 0))
        r->rc = msyn_fail(r->err, r->n, MSYN_EINVAL, "%s: %space %g must be > 0", r->path, where,
                          c->shape.pace);
    double want_d = a->d0 + (i % a->nd) * a->dstep, want_h = a->h0 + (i / a->nd) * a->hstep;
    if (!r->rc && (fabs(c->d - want_d) > 1e-9 || fabs(c->h - want_h) > 1e-9))
        r->rc = msyn_fail(r->err, r->n, MSYN_EINVAL, "%s: %sd, h (%g, %g) are not the grid's "
                          "(%g, %g)", r->path, where, c->d, c->h, want_d, want_h);
}

static void read_header(reader *r, json_object *root, msyn_throw_atlas *a)
{
    char format[64] = "";
    string(r, root, "format", format, sizeof format);
    if (!r->rc && strcmp(format, MSYN_ATLAS_FORMAT))
        r->rc = msyn_fail(r->err, r->n, MSYN_EINVAL, "%s: format \"%s\" is not \"%s\"", r->path,
                          format, MSYN_ATLAS_FORMAT);
    int version = integer(r, root, "", "version");
    if (!r->rc && version != MSYN_ATLAS_VERSION)
        r->rc = msyn_fail(r->err, r->n, MSYN_EINVAL, "%s: version %d, this library reads version %d "
                          "(rebuild it with msyn atlas)", r->path, version, MSYN_ATLAS_VERSION);
    string(r, root, "model_fingerprint", a->model_fp, sizeof a->model_fp);
    string(r, root, "synergy_fingerprint", a->synergy_fp, sizeof a->synergy_fp);
    json_object *g = field(r, root, "", "grid", json_type_object);
    if (g) {
        a->d0 = number(r, g, "grid.", "d0"), a->dstep = number(r, g, "grid.", "d_step");
        a->nd = integer(r, g, "grid.", "nd");
        a->h0 = number(r, g, "grid.", "h0"), a->hstep = number(r, g, "grid.", "h_step");
        a->nh = integer(r, g, "grid.", "nh");
    }
    if (!r->rc && (a->nd < 1 || a->nh < 1 || (long)a->nd * a->nh > MSYN_ATLAS_MAX_CELLS ||
                   !(a->dstep > 0) || !(a->hstep > 0)))
        r->rc = msyn_fail(r->err, r->n, MSYN_EINVAL, "%s: grid: nd %d, nh %d, steps %g, %g out of "
                          "range", r->path, a->nd, a->nh, a->dstep, a->hstep);
    a->n_syn = integer(r, root, "", "n_synergies");
    a->n_target = integer(r, root, "", "n_target");
    if (!r->rc && (a->n_syn < 1 || a->n_syn > MSYN_ST_NMAX || a->n_target < 3 ||
                   a->n_target > 1000000))
        r->rc = msyn_fail(r->err, r->n, MSYN_EINVAL, "%s: n_synergies %d (1..%d) or n_target %d "
                          "out of range", r->path, a->n_syn, MSYN_ST_NMAX, a->n_target);
    a->t0 = number(r, root, "", "t0");
    a->period = number(r, root, "", "period_s");
    a->pivot = number(r, root, "", "pivot_s");
    a->dt = number(r, root, "", "dt_s");
    a->reach_radius = number(r, root, "", "reach_radius_m");
    array(r, root, "", "spawn", a->spawn, 2);
    a->ball_radius = number(r, root, "", "ball_radius_m");
    a->gravity = number(r, root, "", "gravity");
    json_object *b = field(r, root, "", "predictive_stops", json_type_boolean);
    a->predictive_stops = b ? json_object_get_boolean(b) : 0;
    if (!r->rc && (!(a->period > 0) || !(a->dt > 0) || !(a->gravity > 0)))
        r->rc = msyn_fail(r->err, r->n, MSYN_EINVAL, "%s: period_s, dt_s and gravity must be > 0",
                          r->path);
}

int msyn_throw_atlas_read(const char *path, msyn_throw_atlas *a, char *err, size_t n)
{
    memset(a, 0, sizeof *a);
    int rc = 0;
    char *buf = msyn_read_text_file(path, "atlas", err, n, &rc);
    if (!buf)
        return rc;
    reader r = {.path = path, .err = err, .n = n};
    json_tokener *tok = json_tokener_new();
    json_object *root = tok ? json_tokener_parse_ex(tok, buf, (int)strlen(buf) + 1) : NULL;
    if (!root)
        r.rc = msyn_fail(err, n, MSYN_EPARSE, "%s: not a whole JSON document (truncated?): %s",
                         path, tok ? json_tokener_error_desc(json_tokener_get_error(tok)) : "out of memory");
    else if (!json_object_is_type(root, json_type_object))
        r.rc = msyn_fail(err, n, MSYN_EPARSE, "%s: the top level must be an object", path);
    if (!r.rc)
        read_header(&r, root, a);
    if (!r.rc) {
        a->cell = calloc((size_t)a->nd * a->nh, sizeof *a->cell);
        a->C0 = malloc(sizeof(double) * (size_t)a->n_target * a->n_syn);
        if (!a->cell || !a->C0)
            r.rc = msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    }
    if (!r.rc)
        array(&r, root, "", "C_recorded", a->C0, a->n_target * a->n_syn);
    json_object *cells = r.rc ? NULL : field(&r, root, "", "cells", json_type_array);
    if (cells && (int)json_object_array_length(cells) != a->nd * a->nh)
        r.rc = msyn_fail(err, n, MSYN_EINVAL, "%s: cells has %d entries, the grid %d x %d", path,
                         (int)json_object_array_length(cells), a->nd, a->nh);
    for (int i = 0; !r.rc && cells && i < a->nd * a->nh; i++) {
        json_object *c = json_object_array_get_idx(cells, (size_t)i);
        if (!json_object_is_type(c, json_type_object))
            r.rc = msyn_fail(err, n, MSYN_EPARSE, "%s: cells[%d] is not an object", path, i);
        else
            read_cell(&r, c, a, i, &a->cell[i]);
    }
    if (root)
        json_object_put(root);
    if (tok)
        json_tokener_free(tok);
    free(buf);
    if (r.rc)
        msyn_throw_atlas_free(a);
    return r.rc;
}

int msyn_throw_atlas_check(const msyn_throw_atlas *a, const msyn_skel_throw *s, const char *what,
                           char *err, size_t n)
{
    char model[17], syn[17];
    msyn_throw_atlas_fingerprints(s, model, syn);
    if (strcmp(model, a->model_fp))
        return msyn_fail(err, n, MSYN_EINVAL, "%s: model_fingerprint %s is another model's (this "
                         "one's is %s)", what, a->model_fp, model);
    if (strcmp(syn, a->synergy_fp))
        return msyn_fail(err, n, MSYN_EINVAL, "%s: synergy_fingerprint %s is another synergy "
                         "set's (this one's is %s)", what, a->synergy_fp, syn);
    if (a->n_syn != s->n_syn || a->n_target != s->n_target ||
        fabs(a->dt - s->sim.def.dt) > 1e-12)
        return msyn_fail(err, n, MSYN_EINVAL, "%s: n_synergies, n_target or dt_s differ from the "
                         "throw's", what);
    return 0;
}
