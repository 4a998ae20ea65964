#include "batch.h"
#include "atomic_write.h"
#include "errors.h"
#include "json_file.h"

#include <json.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *const path_keys[] = {"target", "emg", "synergies", "coeffs", "kinematics",
                                        "bvh", "params", "truth"};
enum { N_PATHS = sizeof path_keys / sizeof path_keys[0] };
static const char *const other_keys[] = {"kind", "channels", "from", "to", "dt", "synergy_count",
                                         "passes", "hold_arm", "mode", "adapt", "dof_weights",
                                         "emg_aligned", "load"};
enum { N_OTHER = sizeof other_keys / sizeof other_keys[0] };

static char **path_slot(msyn_batch_job *j, int k)
{
    char **slot[N_PATHS] = {&j->target, &j->emg,    &j->synergies, &j->coeffs,
                            &j->kinematics, &j->bvh, &j->params, &j->truth};
    return slot[k];
}

static int known(const char *key, int with_name)
{
    if (with_name && !strcmp(key, "name"))
        return 1;
    for (int k = 0; k < N_PATHS; k++)
        if (!strcmp(key, path_keys[k]))
            return 1;
    for (int k = 0; k < N_OTHER; k++)
        if (!strcmp(key, other_keys[k]))
            return 1;
    return 0;
}

// "M.json: jobs[2] (s3)" or "M.json: defaults" into where.
typedef struct entry {
    const char *file;
    char where[MSYN_BATCH_NAME + 32];
} entry;

static int one_of(const char *v, const char *a, const char *b, const char *c)
{
    return !strcmp(v, a) || !strcmp(v, b) || (c && !strcmp(v, c));
}

// Two numbers [a, b] with a < b (and a > 0 if positive) into out; 0 or -1.
static int pair(json_object *v, int positive, double *out)
{
    if (!json_object_is_type(v, json_type_array) || json_object_array_length(v) != 2)
        return -1;
    for (int i = 0; i < 2; i++) {
        json_object *x = json_object_array_get_idx(v, i);
        if (!json_object_is_type(x, json_type_double) && !json_object_is_type(x, json_type_int))
            return -1;
        out[i] = json_object_get_double(x);
    }
    return isfinite(out[0]) && isfinite(out[1]) && out[0] < out[1] && (!positive || out[0] > 0)
               ? 0 : -1;
}

// "load": {"mass", "window", "bounds", "body"} into j; NULL or what is wrong.
static const char *set_load(msyn_batch_job *j, json_object *v)
{
    json_object *m, *w, *b, *body;
    if (!json_object_is_type(v, json_type_object) || !json_object_object_get_ex(v, "mass", &m) ||
        !json_object_object_get_ex(v, "window", &w))
        return "load must be {\"mass\": KG, \"window\": [T0, T1]} (\"bounds\", \"body\" optional)";
    json_object_object_foreach(v, key, x) {
        (void)x;
        if (!one_of(key, "mass", "window", "bounds") && strcmp(key, "body"))
            return "load: keys are mass, window, bounds, body";
    }
    j->load_mass = json_object_get_double(m);
    if (!(json_object_is_type(m, json_type_double) || json_object_is_type(m, json_type_int)) ||
        !(j->load_mass > 0 && isfinite(j->load_mass)))
        return "load: mass must be a number of kg > 0";
    if (pair(w, 0, j->load_window))
        return "load: window must be [T0, T1] s with T0 < T1";
    j->load_bounds[0] = j->load_bounds[1] = 0;
    if (json_object_object_get_ex(v, "bounds", &b) && pair(b, 1, j->load_bounds))
        return "load: bounds must be [LO, HI] kg with 0 < LO < HI";
    j->load_body[0] = '\0';
    if (json_object_object_get_ex(v, "body", &body)) {
        if (!json_object_is_type(body, json_type_string) ||
            strlen(json_object_get_string(body)) >= sizeof j->load_body)
            return "load: body must be a body's name";
        snprintf(j->load_body, sizeof j->load_body, "%s", json_object_get_string(body));
    }
    return NULL;
}

// One key's value into the job; 0 or MSYN_EINVAL with a message.
static int set_key(msyn_batch_job *j, const char *dir, const char *key, json_object *v,
                   const entry *e, char *err, size_t n)
{
    json_type t = json_object_get_type(v);
    int is_num = t == json_type_double || t == json_type_int, is_str = t == json_type_string;
    const char *s = is_str ? json_object_get_string(v) : "";
    double x = is_num ? json_object_get_double(v) : NAN;
    for (int k = 0; k < N_PATHS; k++)
        if (!strcmp(key, path_keys[k])) {
            if (!is_str || !s[0])
                return msyn_fail(err, n, MSYN_EINVAL, "%s: %s: %s must be a file name", e->file,
                                 e->where, key);
            char **slot = path_slot(j, k);
            free(*slot);
            size_t len = strlen(dir) + strlen(s) + 2;
            if (!(*slot = malloc(len)))
                return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
            if (s[0] == '/' || !dir[0])
                snprintf(*slot, len, "%s", s);
            else
                snprintf(*slot, len, "%s/%s", dir, s);
            return 0;
        }
    const char *bad = NULL;
    if (!strcmp(key, "kind")) {
        if (!is_str || strcmp(s, "pipeline"))
            bad = "kind must be \"pipeline\"";
    } else if (!strcmp(key, "channels")) {
        free(j->channels);
        if (!is_str || !(j->channels = strdup(s)))
            bad = "channels must be a string such as \"DeltA=m1,DeltP=m2\"";
    } else if (!strcmp(key, "from") || !strcmp(key, "to")) {
        if (!is_num || !isfinite(x) || x < 0)
            bad = "from and to must be times >= 0 (s)";
        else
            *(!strcmp(key, "from") ? &j->from : &j->to) = x;
    } else if (!strcmp(key, "dt")) {
        if (!is_num || !(x > 0 && x <= 0.01))
            bad = "dt must be in (0, 0.01] s";
        j->dt = x;
    } else if (!strcmp(key, "synergy_count") || !strcmp(key, "passes")) {
        int is_count = !strcmp(key, "synergy_count"), hi = is_count ? 32 : 8;
        if (t != json_type_int || json_object_get_int(v) < 1 || json_object_get_int(v) > hi)
            bad = is_count ? "synergy_count must be an integer 1..32" : "passes must be an integer 1..8";
        else
            *(is_count ? &j->synergy_count : &j->passes) = json_object_get_int(v);
    } else if (!strcmp(key, "hold_arm") || !strcmp(key, "emg_aligned")) {
        int hold = !strcmp(key, "hold_arm");
        if (t != json_type_boolean)
            bad = hold ? "hold_arm must be true or false" : "emg_aligned must be true or false";
        *(hold ? &j->hold_arm : &j->emg_aligned) = json_object_get_boolean(v);
    } else if (!strcmp(key, "load")) {
        bad = set_load(j, v);
    } else {
        char *slot = !strcmp(key, "mode") ? j->mode : !strcmp(key, "adapt") ? j->adapt : j->dof_weights;
        int good = is_str && (!strcmp(key, "mode") ? one_of(s, "joint", "per-dof", NULL)
                              : !strcmp(key, "adapt") ? one_of(s, "penalised", "dynamics", "paper")
                                                      : one_of(s, "balanced", "equal", NULL));
        if (!good)
            bad = !strcmp(key, "mode") ? "mode must be \"joint\" or \"per-dof\""
                  : !strcmp(key, "adapt") ? "adapt must be \"penalised\", \"dynamics\" or \"paper\""
                                          : "dof_weights must be \"balanced\" or \"equal\"";
        else
            snprintf(slot, 16, "%s", s);
    }
    return bad ? msyn_fail(err, n, MSYN_EINVAL, "%s: %s: %s", e->file, e->where, bad) : 0;
}

// Every key of o (unknown ones refused) into j.
static int set_keys(msyn_batch_job *j, const char *dir, json_object *o, int with_name,
                    const entry *e, char *err, size_t n)
{
    if (!json_object_is_type(o, json_type_object))
        return msyn_fail(err, n, MSYN_EINVAL, "%s: %s: not an object", e->file, e->where);
    json_object_object_foreach(o, key, v) {
        if (!known(key, with_name))
            return msyn_fail(err, n, MSYN_EINVAL, "%s: %s: unknown key \"%s\"", e->file, e->where,
                             key);
        if (strcmp(key, "name")) {
            int rc = set_key(j, dir, key, v, e, err, n);
            if (rc)
                return rc;
        }
    }
    return 0;
}

// The inputs that go together, and every file there.
static int check_job(const msyn_batch_job *j, const entry *e, char *err, size_t n)
{
    const char *bad = NULL;
    if (!j->target)
        bad = "target is required";
    else if (!!j->emg + !!(j->synergies || j->coeffs) != 1)
        bad = "give emg, or synergies with coeffs";
    else if (!!j->synergies != !!j->coeffs)
        bad = "synergies and coeffs go together";
    else if (j->kinematics && j->bvh)
        bad = "give kinematics or bvh, not both";
    else if (j->channels && !j->emg)
        bad = "channels maps EMG channels: it needs emg";
    else if (j->to >= 0 && !(j->to > j->from))
        bad = "to must be after from";
    if (bad)
        return msyn_fail(err, n, MSYN_EINVAL, "%s: %s: %s", e->file, e->where, bad);
    for (int k = 0; k < N_PATHS; k++) {
        char *p = *path_slot((msyn_batch_job *)j, k);
        struct stat st;
        if (p && (stat(p, &st) || !S_ISREG(st.st_mode)))
            return msyn_fail(err, n, MSYN_EINVAL, "%s: %s: %s: no such file %s", e->file, e->where,
                             path_keys[k], p);
    }
    return 0;
}

static int good_name(const char *s)
{
    size_t len = strlen(s);
    if (len < 1 || len >= MSYN_BATCH_NAME || s[0] == '.' || !strncmp(s, "summary", 7))
        return 0;
    for (size_t i = 0; i < len; i++)
        if (!(s[i] >= 'a' && s[i] <= 'z') && !(s[i] >= 'A' && s[i] <= 'Z') &&
            !(s[i] >= '0' && s[i] <= '9') && !strchr("._-", s[i]))
            return 0;
    return 1;
}

static void free_job(msyn_batch_job *j)
{
    for (int k = 0; k < N_PATHS; k++)
        free(*path_slot(j, k));
    free(j->channels);
}

// A copy of the defaults with fresh strings; 0 or MSYN_ENOMEM.
static int copy_job(msyn_batch_job *dst, const msyn_batch_job *src)
{
    *dst = *src;
    int rc = 0;
    for (int k = 0; k < N_PATHS; k++) {
        char **d = path_slot(dst, k);
        if (*d && !(*d = strdup(*d)))
            rc = MSYN_ENOMEM;
    }
    if (dst->channels && !(dst->channels = strdup(dst->channels)))
        rc = MSYN_ENOMEM;
    return rc;
}

static int read_jobs(json_object *root, const char *file, const char *dir, msyn_batch *b,
                     char *err, size_t n)
{
    json_object *jobs, *defs = NULL;
    entry e = {.file = file, .where = "manifest"};
    json_object_object_foreach(root, key, v) {
        (void)v;
        if (strcmp(key, "jobs") && strcmp(key, "defaults"))
            return msyn_fail(err, n, MSYN_EINVAL, "%s: unknown key \"%s\" (jobs, defaults)", file,
                             key);
    }
    if (!json_object_object_get_ex(root, "jobs", &jobs) || !json_object_is_type(jobs, json_type_array) ||
        json_object_array_length(jobs) < 1)
        return msyn_fail(err, n, MSYN_EINVAL, "%s: \"jobs\" must be a non-empty array", file);
    msyn_batch_job base = {.to = -1.0};
    json_object_object_get_ex(root, "defaults", &defs);
    snprintf(e.where, sizeof e.where, "defaults");
    int rc = defs ? set_keys(&base, dir, defs, 0, &e, err, n) : 0;
    size_t count = json_object_array_length(jobs);
    b->jobs = calloc(count, sizeof *b->jobs);
    if (!rc && !b->jobs)
        rc = msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    for (size_t i = 0; !rc && i < count; i++) {
        json_object *o = json_object_array_get_idx(jobs, i), *name;
        msyn_batch_job *j = &b->jobs[i];
        if (copy_job(j, &base)) {
            rc = msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
            break;
        }
        b->n_jobs = (int)i + 1;
        const char *s = json_object_is_type(o, json_type_object) &&
                                json_object_object_get_ex(o, "name", &name) &&
                                json_object_is_type(name, json_type_string)
                            ? json_object_get_string(name) : NULL;
        snprintf(e.where, sizeof e.where, "jobs[%zu]%s%.*s%s", i, s ? " (" : "",
                 MSYN_BATCH_NAME, s ? s : "", s ? ")" : "");
        if (!s || !good_name(s)) {
            rc = msyn_fail(err, n, MSYN_EINVAL, "%s: %s: \"name\" must be 1..%d letters, digits, "
                           "'.', '_' or '-' (not starting with '.' or \"summary\")", file,
                           e.where, MSYN_BATCH_NAME - 1);
            break;
        }
        snprintf(j->name, sizeof j->name, "%s", s);
        for (size_t k = 0; k < i; k++)
            if (!strcmp(b->jobs[k].name, j->name))
                rc = msyn_fail(err, n, MSYN_EINVAL, "%s: %s: name \"%s\" is already jobs[%zu]'s",
                               file, e.where, j->name, k);
        if (!rc)
            rc = set_keys(j, dir, o, 1, &e, err, n);
        if (!rc)
            rc = check_job(j, &e, err, n);
    }
    free_job(&base);
    return rc;
}

int msyn_batch_read(const char *path, msyn_batch *b, char *err, size_t n)
{
    memset(b, 0, sizeof *b);
    json_object *root = json_object_from_file(path);
    if (!root) {
        struct stat st;
        return msyn_fail(err, n, stat(path, &st) ? MSYN_EIO : MSYN_EINVAL, "%s: %s", path,
                         stat(path, &st) ? "cannot read" : "not valid JSON");
    }
    int rc = json_object_is_type(root, json_type_object)
                 ? 0 : msyn_fail(err, n, MSYN_EINVAL, "%s: not a JSON object", path);
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash)
        *slash = '\0';
    else
        dir[0] = '\0';
    if (!rc)
        rc = read_jobs(root, path, dir, b, err, n);
    json_object_put(root);
    if (rc)
        msyn_batch_free(b);
    return rc;
}

void msyn_batch_free(msyn_batch *b)
{
    for (int i = 0; i < b->n_jobs; i++)
        free_job(&b->jobs[i]);
    free(b->jobs);
    memset(b, 0, sizeof *b);
}

const char *msyn_batch_job_dir(char *buf, size_t n, const char *dir, const msyn_batch_job *job)
{
    snprintf(buf, n, "%s/%s", dir, job->name);
    return buf;
}

int msyn_batch_job_finished(const char *dir, const msyn_batch_job *job)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s/status.json", dir, job->name);
    return access(path, F_OK) == 0;
}

char *msyn_batch_status_json(const msyn_batch_job *job, int ok, const char *message, double seconds)
{
    json_object *o = json_object_new_object();
    json_object_object_add(o, "name", json_object_new_string(job->name));
    json_object_object_add(o, "status", json_object_new_string(ok ? "ok" : "failed"));
    json_object_object_add(o, "message", json_object_new_string(message ? message : ""));
    json_object_object_add(o, "seconds", json_object_new_double(seconds));
    const char *s = json_object_to_json_string_ext(o, JSON_C_TO_STRING_PRETTY |
                                                          JSON_C_TO_STRING_NOSLASHESCAPE);
    size_t len = strlen(s);
    char *out = malloc(len + 2);
    if (out)
        snprintf(out, len + 2, "%s\n", s);
    json_object_put(o);
    return out;
}

static double dof_value(json_object *o, int j)
{
    static const char *const names[3] = {"shoulder", "elbow", "wrist"};
    json_object *v;
    return o && json_object_object_get_ex(o, names[j], &v) ? json_object_get_double(v) : NAN;
}

int msyn_batch_read_row(const char *dir, const msyn_batch_job *job, msyn_batch_row *row, char *err,
                        size_t n)
{
    memset(row, 0, sizeof *row);
    row->c_correlation = NAN;
    char path[4200];
    snprintf(path, sizeof path, "%s/%s/status.json", dir, job->name);
    json_object *st = json_object_from_file(path), *v;
    if (!st)
        return msyn_fail(err, n, MSYN_EIO, "%s: cannot read", path);
    row->finished = 1;
    row->ok = json_object_object_get_ex(st, "status", &v) && !strcmp(json_object_get_string(v), "ok");
    if (json_object_object_get_ex(st, "message", &v))
        snprintf(row->message, sizeof row->message, "%s", json_object_get_string(v));
    if (json_object_object_get_ex(st, "seconds", &v))
        row->seconds = json_object_get_double(v);
    json_object_put(st);
    snprintf(path, sizeof path, "%s/%s/report.json", dir, job->name);
    json_object *rep = row->ok ? json_object_from_file(path) : NULL, *stages;
    if (row->ok && !rep)
        return msyn_fail(err, n, MSYN_EIO, "%s: cannot read", path);
    if (rep && json_object_object_get_ex(rep, "stages", &stages)) {
        int ns = (int)json_object_array_length(stages);
        for (int s = 0; s < ns && s < 3; s++) {
            json_object *o = json_object_array_get_idx(stages, s), *r2 = NULL, *nm;
            if (json_object_object_get_ex(o, "name", &nm))
                snprintf(row->stage[s], sizeof row->stage[s], "%s", json_object_get_string(nm));
            json_object_object_get_ex(o, "r2", &r2);
            for (int j = 0; j < 3; j++)
                row->r2[s][j] = dof_value(r2, j);
            row->n_stages = s + 1;
        }
    }
    if (rep && json_object_object_get_ex(rep, "c_correlation", &v))
        row->c_correlation = json_object_get_double(v);
    json_object_put(rep);
    return 0;
}

static const char *const stage_names[3] = {"raw", "calibrated", "adapted"};
static const char *const dof_names[3] = {"shoulder", "elbow", "wrist"};

// A number for the CSV: %.6g, or empty when not known.
static void csv_number(FILE *fp, double v)
{
    if (isfinite(v))
        fprintf(fp, ",%.6g", v);
    else
        fputs(",", fp);
}

static int write_csv(const char *dir, const msyn_batch *b, const msyn_batch_row *rows, char *err,
                     size_t n)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/summary.csv", dir);
    msyn_atomic_file f;
    int rc = msyn_atomic_open(&f, path, err, n);
    if (rc)
        return rc;
    fputs("job,status", f.fp);
    for (int s = 0; s < 3; s++)
        for (int j = 0; j < 3; j++)
            fprintf(f.fp, ",r2_%s_%s", stage_names[s], dof_names[j]);
    fputs(",c_correlation,seconds,message\n", f.fp);
    for (int i = 0; i < b->n_jobs; i++) {
        const msyn_batch_row *r = &rows[i];
        fprintf(f.fp, "%s,%s", b->jobs[i].name, !r->finished ? "unfinished" : r->ok ? "ok" : "failed");
        for (int s = 0; s < 3; s++)
            for (int j = 0; j < 3; j++)
                csv_number(f.fp, s < r->n_stages ? r->r2[s][j] : NAN);
        csv_number(f.fp, r->ok ? r->c_correlation : NAN);
        fprintf(f.fp, ",%.3f,\"", r->seconds);
        for (const char *c = r->message; *c; c++) // CSV quoting: a quote doubled, no newline
            fputs(*c == '"' ? "\"\"" : *c == '\n' ? " " : (char[2]){*c, 0}, f.fp);
        fputs("\"\n", f.fp);
    }
    return msyn_atomic_commit(&f, err, n);
}

static json_object *number_or_null(double v)
{
    return isfinite(v) ? json_object_new_double(v) : NULL;
}

int msyn_batch_write_summary(const char *dir, const msyn_batch *b, const msyn_batch_row *rows,
                             char *err, size_t n)
{
    int rc = write_csv(dir, b, rows, err, n), failed = 0;
    if (rc)
        return rc;
    json_object *root = json_object_new_object(), *jobs = json_object_new_array();
    for (int i = 0; i < b->n_jobs; i++) {
        const msyn_batch_row *r = &rows[i];
        json_object *o = json_object_new_object(), *stages = json_object_new_object();
        failed += !r->ok;
        json_object_object_add(o, "name", json_object_new_string(b->jobs[i].name));
        json_object_object_add(o, "status", json_object_new_string(
            !r->finished ? "unfinished" : r->ok ? "ok" : "failed"));
        if (r->message[0])
            json_object_object_add(o, "message", json_object_new_string(r->message));
        for (int s = 0; s < r->n_stages; s++) {
            json_object *d = json_object_new_object();
            for (int j = 0; j < 3; j++)
                json_object_object_add(d, dof_names[j], number_or_null(r->r2[s][j]));
            json_object_object_add(stages, r->stage[s], d);
        }
        json_object_object_add(o, "r2", stages);
        json_object_object_add(o, "c_correlation", r->ok ? number_or_null(r->c_correlation) : NULL);
        json_object_object_add(o, "seconds", json_object_new_double(r->seconds));
        json_object_array_add(jobs, o);
    }
    json_object_object_add(root, "jobs", jobs);
    json_object_object_add(root, "n_jobs", json_object_new_int(b->n_jobs));
    json_object_object_add(root, "n_failed", json_object_new_int(failed));
    char path[4200];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    rc = msyn_json_write_file(path, root, err, n);
    json_object_put(root);
    return rc;
}
