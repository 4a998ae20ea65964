// msyn extract: EMG CSV files -> envelopes -> NMF (msyn_extract_trials,
// core/synergy_extract.h) -> W.csv, C.csv, a JSON report and the paper's
// figures 7 (bars of each w_i) and 8 (c_i(t)).
#include "atomic_write.h"
#include "cli.h"
#include "json_file.h"
#include "csv_table.h"
#include "emg.h"
#include "errors.h"
#include "nmf.h"
#include "synergy_extract.h"
#include "plot.h"
#include "synergy_set.h"

#include <getopt.h>
#include <json-c/json.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define CMD "extract"
enum { MAX_TRIALS = 256 };

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: msyn extract --emg FILE.csv [--emg FILE2.csv ...] --out DIR [options]\n\n"
            "EMG (time_s,<channel>,...) -> per-channel envelopes -> NMF A ~ W C (ANLS, block\n"
            "principal pivoting). Several --emg files are trials, concatenated in time.\n\n"
            "  --emg FILE         EMG CSV; repeat for more trials (same channels in each)\n"
            "  --channels a,b,..  extract from these channels only (default: all)\n"
            "  --keep a[=m1],..   keep only these rows of W in the outputs (e.g. the model's\n"
            "                     muscles), after extracting from all --channels; a=m1 renames\n"
            "                     channel a to model muscle m1 in W.csv and the figures\n"
            "  --raw              input is raw EMG (default): band-pass 10-450 Hz, rectify,\n"
            "                     6 Hz low-pass, all zero-phase; needs >= 1000 Hz\n"
            "  --envelope         input is already an envelope (every value >= 0)\n"
            "  --mvc v1,v2,..     normalise each channel by this MVC envelope value\n"
            "                     (default: by its maximum over all trials)\n"
            "  --no-normalise     leave amplitudes as they are\n"
            "  --rate HZ          resample envelopes to HZ before factorising (default: input rate)\n"
            "  --synergies N      factorise with N synergies\n"
            "  --vaf X            smallest N whose VAF >= X (default 0.90)\n"
            "  --restarts R       seeded random starts, best kept (default 5)\n"
            "  --seed S           seed of the starts (default 1)\n"
            "  --max-iter I       ANLS iteration cap (default 500)\n"
            "  --out DIR          writes DIR/W.csv, DIR/C.csv, DIR/W.png (fig. 7), DIR/C.png (fig. 8)\n"
            "  --report FILE      JSON report (default DIR/extract.json)\n\n"
            "W columns are scaled to unit maximum and C scaled to match, so W C is unchanged.\n"
            "exit status: 0 success, 1 internal failure, 2 bad input\n");
}

enum { O_RAW = 256, O_ENV, O_MVC, O_NONORM, O_RESTARTS, O_SEED, O_MAXIT, O_KEEP };

typedef struct trial {
    const char *path;
    msyn_table t;
    double fs;    // input sampling rate
    double *data; // the extracted channels, channel-major (m x rows)
} trial;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// Sampling rate from time_s; every step must match the first one within 1%.
static int sampling_rate(const trial *tr, double *fs)
{
    const msyn_table *t = &tr->t;
    int n = t->n_rows, w = t->n_cols;
    double first = t->data[(size_t)w] - t->data[0];
    for (int r = 2; r < n; r++) {
        double step = t->data[(size_t)r * (size_t)w] - t->data[(size_t)(r - 1) * (size_t)w];
        if (fabs(step - first) > 0.01 * first) {
            fprintf(stderr,
                    "msyn extract: %s:%d:1 (time_s): step %g s differs from the first step %g s; "
                    "samples must be evenly spaced\n",
                    tr->path, msyn_table_line(t, r), step, first);
            return -1;
        }
    }
    *fs = (n - 1) / (t->data[(size_t)(n - 1) * (size_t)w] - t->data[0]);
    return 0;
}

static json_object *string_array(char *const *v, int n)
{
    json_object *a = json_object_new_array();
    for (int i = 0; i < n; i++)
        json_object_array_add(a, json_object_new_string(v[i]));
    return a;
}

static json_object *double_array(const double *v, int n, int stride)
{
    json_object *a = json_object_new_array();
    for (int i = 0; i < n; i++)
        json_object_array_add(a, json_object_new_double(v[(size_t)i * (size_t)stride]));
    return a;
}

static int write_json(const char *path, json_object *o)
{
    char err[512];
    if (msyn_json_write_file(path, o, err, sizeof err)) {
        fprintf(stderr, "msyn extract: %s\n", err);
        return -1;
    }
    return 0;
}

// Bar labels are written flat and scale with the page: drop the "_EMG<n>"-style
// channel suffix common in EMG exports, when the shorter names stay distinct.
static void short_names(char *const *names, int m, char (*out)[64])
{
    int distinct = 1;
    for (int i = 0; i < m; i++) {
        snprintf(out[i], sizeof out[i], "%s", names[i]);
        size_t len = strlen(out[i]);
        while (len > 0 && out[i][len - 1] >= '0' && out[i][len - 1] <= '9')
            len--;
        if (len >= 3 && !strncmp(out[i] + len - 3, "EMG", 3)) {
            len -= 3;
            while (len > 0 && (out[i][len - 1] == '_' || out[i][len - 1] == '.' || out[i][len - 1] == ' '))
                len--;
            if (len > 0)
                out[i][len] = '\0';
        }
    }
    for (int i = 0; i < m && distinct; i++)
        for (int j = 0; j < i && distinct; j++)
            distinct = strcmp(out[i], out[j]) != 0;
    if (!distinct)
        for (int i = 0; i < m; i++)
            snprintf(out[i], sizeof out[i], "%s", names[i]);
}

// Fig. 7: one bar panel per synergy, a bar per muscle.
static int figure_w(const char *path, const msyn_synergy_set *s, char *err, size_t n)
{
    int m = s->n_muscles, k = s->n_synergies;
    double *cols = malloc(sizeof(double) * (size_t)m * (size_t)k);
    const double **vals = malloc(sizeof(double *) * (size_t)k);
    char (*titles)[32] = malloc(sizeof(*titles) * (size_t)k);
    const char **tp = malloc(sizeof(char *) * (size_t)k);
    char (*names)[64] = malloc(sizeof(*names) * (size_t)m);
    const char **np = malloc(sizeof(char *) * (size_t)m);
    int rc = MSYN_ENOMEM;
    if (cols && vals && titles && tp && names && np) {
        for (int j = 0; j < k; j++) {
            for (int i = 0; i < m; i++)
                cols[(size_t)j * (size_t)m + (size_t)i] = s->W[(size_t)i * (size_t)k + (size_t)j];
            vals[j] = cols + (size_t)j * (size_t)m;
            snprintf(titles[j], sizeof titles[j], "w%d", j + 1);
            tp[j] = titles[j];
        }
        short_names(s->muscles, m, names);
        size_t longest = 0;
        for (int i = 0; i < m; i++) {
            np[i] = names[i];
            longest = strlen(names[i]) > longest ? strlen(names[i]) : longest;
        }
        int width = (int)((double)(longest + 3) * 9.0 * m / 0.89), height = 300 * k + 140;
        rc = msyn_plot_bars(path, width < 900 ? 900 : width > 4000 ? 4000 : width, height,
                            "Synergies (W columns, unit max)", np, m, vals, tp, k, err, n);
    } else
        msyn_fail(err, n, rc, "out of memory");
    free(cols), free(vals), free(titles), free(tp), free(names), free(np);
    return rc;
}

// Fig. 8: c_i(t), one panel per synergy.
static int figure_c(const char *path, const msyn_synergy_set *s, char *err, size_t n)
{
    int k = s->n_synergies;
    msyn_series *se = malloc(sizeof(msyn_series) * (size_t)k);
    msyn_panel *p = malloc(sizeof(msyn_panel) * (size_t)k);
    char (*titles)[48] = malloc(sizeof(*titles) * (size_t)k);
    if (!se || !p || !titles) {
        free(se), free(p), free(titles);
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    }
    for (int j = 0; j < k; j++) {
        se[j] = (msyn_series){NULL, s->time, s->C + (size_t)j * (size_t)s->n_samples, s->n_samples, 0, j};
        snprintf(titles[j], sizeof titles[j], "c%d(t)", j + 1);
        p[j] = (msyn_panel){titles[j], j + 1 == k ? "time (s, trials concatenated)" : "", "", &se[j], 1};
    }
    int rc = msyn_plot_lines(path, 1000, 250 * k + 100, p, k, 1, err, n);
    free(se), free(p), free(titles);
    return rc;
}

// The command line.
typedef struct extract_args {
    const char *emg[MAX_TRIALS], *channels, *keep, *mvc_list, *out, *report;
    int n_trials, envelope, normalise, have_vaf;
    long n_syn, restarts, seed, max_iter;
    double vaf_threshold, rate;
} extract_args;

// One run: the arguments, the trials read, the names parsed, the extraction (on the heap).
typedef struct extract_job {
    extract_args a;
    trial tr[MAX_TRIALS];
    msyn_emg_trial et[MAX_TRIALS];
    int m, n_keep, n_mvc, renamed;
    char **chan, **kept, **kept_as, **mvc_txt;
    int *col;          // n_trials x m table columns of the channels
    double *mvc;
    msyn_trials_def def;
    msyn_trials_result res;
    double t_start;
} extract_job;

static int out_of_memory(void)
{
    fprintf(stderr, "msyn extract: out of memory\n");
    return MSYN_EXIT_INTERNAL;
}

static void free_job(extract_job *j)
{
    msyn_trials_result_free(&j->res);
    for (int i = 0; i < j->a.n_trials; i++) {
        msyn_table_free(&j->tr[i].t);
        free(j->tr[i].data);
    }
    free(j->chan), free(j->kept), free(j->kept_as), free(j->mvc_txt), free(j->col), free(j->mvc);
}

// The options with a number; 0 or an exit status.
static int parse_number(extract_args *a, int c, const char *arg)
{
    switch (c) {
    case 'r':
        if (msyn_cli_double(CMD, "rate", arg, &a->rate))
            return MSYN_EXIT_BAD_INPUT;
        if (!(a->rate > 0)) {
            fprintf(stderr, "msyn extract: --rate: %g Hz must be > 0\n", a->rate);
            return MSYN_EXIT_BAD_INPUT;
        }
        return 0;
    case 'n': return msyn_cli_int(CMD, "synergies", arg, 1, MSYN_NMF_MAX_K, &a->n_syn) ? MSYN_EXIT_BAD_INPUT : 0;
    case 'v':
        if (msyn_cli_double(CMD, "vaf", arg, &a->vaf_threshold))
            return MSYN_EXIT_BAD_INPUT;
        if (!(a->vaf_threshold > 0 && a->vaf_threshold <= 1)) {
            fprintf(stderr, "msyn extract: --vaf: %g must lie in (0, 1]\n", a->vaf_threshold);
            return MSYN_EXIT_BAD_INPUT;
        }
        a->have_vaf = 1;
        return 0;
    case O_RESTARTS: return msyn_cli_int(CMD, "restarts", arg, 1, 1000, &a->restarts) ? MSYN_EXIT_BAD_INPUT : 0;
    case O_SEED: return msyn_cli_int(CMD, "seed", arg, 0, 2147483647L, &a->seed) ? MSYN_EXIT_BAD_INPUT : 0;
    default: return msyn_cli_int(CMD, "max-iter", arg, 1, 1000000, &a->max_iter) ? MSYN_EXIT_BAD_INPUT : 0;
    }
}

// The options into a; -1 to go on, else the exit status.
static int parse_args(extract_args *a, int argc, char **argv)
{
    static const struct option opts[] = {
        {"emg", required_argument, 0, 'e'},        {"channels", required_argument, 0, 'c'},
        {"keep", required_argument, 0, O_KEEP},    {"raw", no_argument, 0, O_RAW},
        {"envelope", no_argument, 0, O_ENV},       {"mvc", required_argument, 0, O_MVC},
        {"no-normalise", no_argument, 0, O_NONORM}, {"rate", required_argument, 0, 'r'},
        {"synergies", required_argument, 0, 'n'},  {"vaf", required_argument, 0, 'v'},
        {"restarts", required_argument, 0, O_RESTARTS}, {"seed", required_argument, 0, O_SEED},
        {"max-iter", required_argument, 0, O_MAXIT}, {"out", required_argument, 0, 'o'},
        {"report", required_argument, 0, 'j'},     {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0}};
    optind = 1;
    for (int c; (c = getopt_long(argc, argv, "e:c:r:n:v:o:j:h", opts, NULL)) != -1;) {
        int status = 0;
        switch (c) {
        case 'e':
            if (a->n_trials == MAX_TRIALS) {
                fprintf(stderr, "msyn extract: more than %d --emg files\n", MAX_TRIALS);
                return MSYN_EXIT_BAD_INPUT;
            }
            a->emg[a->n_trials++] = optarg;
            break;
        case 'c': a->channels = optarg; break;
        case O_KEEP: a->keep = optarg; break;
        case O_RAW: a->envelope = 0; break;
        case O_ENV: a->envelope = 1; break;
        case O_MVC: a->mvc_list = optarg; break;
        case O_NONORM: a->normalise = 0; break;
        case 'r': case 'n': case 'v': case O_RESTARTS: case O_SEED: case O_MAXIT:
            status = parse_number(a, c, optarg);
            break;
        case 'o': a->out = optarg; break;
        case 'j': a->report = optarg; break;
        case 'h': help(stdout); return MSYN_EXIT_OK;
        default: help(stderr); return MSYN_EXIT_BAD_INPUT;
        }
        if (status)
            return status;
    }
    if (optind < argc) {
        fprintf(stderr, "msyn extract: unexpected argument '%s'\n", argv[optind]);
        return MSYN_EXIT_BAD_INPUT;
    }
    return -1;
}

// The options that go together; 0 or an exit status.
static int check_args(const extract_args *a)
{
    if (!a->n_trials || !a->out) {
        fprintf(stderr, "msyn extract: %s is required (see msyn extract --help)\n",
                !a->n_trials ? "--emg FILE.csv" : "--out DIR");
        return MSYN_EXIT_BAD_INPUT;
    }
    if (a->n_syn && a->have_vaf) {
        fprintf(stderr, "msyn extract: give --synergies N or --vaf X, not both\n");
        return MSYN_EXIT_BAD_INPUT;
    }
    if (a->mvc_list && !a->normalise) {
        fprintf(stderr, "msyn extract: --mvc and --no-normalise exclude each other\n");
        return MSYN_EXIT_BAD_INPUT;
    }
    return 0;
}

// Every --emg file read, its time column checked; 0 or an exit status.
static int read_trials(extract_job *j)
{
    char err[1024];
    for (int i = 0; i < j->a.n_trials; i++) {
        trial *tr = &j->tr[i];
        tr->path = j->a.emg[i];
        int rc = msyn_table_read(tr->path, 0, &tr->t, err, sizeof err);
        if (!rc)
            rc = msyn_table_check_time(&tr->t, tr->path, 2, err, sizeof err);
        if (rc) {
            fprintf(stderr, "msyn extract: %s\n", err);
            return MSYN_EXIT_BAD_INPUT;
        }
        if (tr->t.n_cols < 2) {
            fprintf(stderr, "msyn extract: %s:1:2: no EMG channel after time_s\n", tr->path);
            return MSYN_EXIT_BAD_INPUT;
        }
        if (sampling_rate(tr, &tr->fs))
            return MSYN_EXIT_BAD_INPUT;
    }
    return 0;
}

// Channels: named ones, or every column of the first file; found in every file.
static int map_channels(extract_job *j)
{
    char err[1024];
    const extract_args *a = &j->a;
    if (a->channels) {
        if (msyn_split_names(a->channels, &j->chan, &j->m)) {
            fprintf(stderr, "msyn extract: --channels: empty name in '%s'\n", a->channels);
            return MSYN_EXIT_BAD_INPUT;
        }
    } else {
        j->m = j->tr[0].t.n_cols - 1;
        if (!(j->chan = malloc(sizeof(char *) * (size_t)j->m)))
            return out_of_memory();
        for (int c = 0; c < j->m; c++)
            j->chan[c] = j->tr[0].t.names[c + 1];
    }
    int m = j->m;
    if (!(j->col = malloc(sizeof(int) * (size_t)m * (size_t)a->n_trials)))
        return out_of_memory();
    for (int i = 0; i < a->n_trials; i++) {
        const msyn_table *t = &j->tr[i].t;
        int *col = j->col + (size_t)i * (size_t)m;
        if (msyn_name_map((const char *const *)t->names + 1, t->n_cols - 1,
                          (const char *const *)j->chan, m, col, err, sizeof err)) {
            fprintf(stderr, "msyn extract: %s:1: %s (%s)\n", a->emg[i], err,
                    a->channels ? "--channels" : "channels of the first --emg file");
            return MSYN_EXIT_BAD_INPUT;
        }
        for (int c = 0; c < m; c++)
            col[c]++; // table column: after time_s
    }
    return 0;
}

// What the input kind needs of every trial: envelopes >= 0; raw EMG >= 1 kHz, > 27 samples.
static int check_values(const extract_job *j)
{
    for (int i = 0; i < j->a.n_trials; i++) {
        const msyn_table *t = &j->tr[i].t;
        const char *path = j->a.emg[i];
        for (int r = 0; j->a.envelope && r < t->n_rows; r++)
            for (int c = 0; c < j->m; c++) {
                int k = j->col[(size_t)i * (size_t)j->m + (size_t)c];
                double v = t->data[(size_t)r * (size_t)t->n_cols + (size_t)k];
                if (v < 0) {
                    fprintf(stderr, "msyn extract: %s:%d:%d (%s): negative envelope value %g "
                            "(--envelope input must be >= 0; raw EMG needs --raw)\n",
                            path, msyn_table_line(t, r), k + 1, t->names[k], v);
                    return MSYN_EXIT_BAD_INPUT;
                }
            }
        if (!j->a.envelope && j->tr[i].fs < 1000.0) {
            fprintf(stderr, "msyn extract: %s:2:1 (time_s): sampled at %g Hz; raw EMG needs >= 1000 "
                    "Hz (or give --envelope)\n", path, j->tr[i].fs);
            return MSYN_EXIT_BAD_INPUT;
        }
        if (!j->a.envelope && t->n_rows <= 27) {
            fprintf(stderr, "msyn extract: %s:%d: %d samples; the zero-phase band-pass needs more "
                    "than 27\n", path, msyn_table_line(t, t->n_rows - 1), t->n_rows);
            return MSYN_EXIT_BAD_INPUT;
        }
    }
    return 0;
}

// --keep a[=m1],...: the rows kept and their names; 0 or an exit status.
static int parse_keep(extract_job *j)
{
    const char *keep = j->a.keep;
    char err[1024];
    if (msyn_split_names(keep, &j->kept, &j->n_keep) ||
        !(j->kept_as = malloc(sizeof(char *) * (size_t)j->n_keep))) {
        fprintf(stderr, "msyn extract: --keep: empty name in '%s'\n", keep);
        return MSYN_EXIT_BAD_INPUT;
    }
    for (int i = 0; i < j->n_keep; i++) { // "channel=muscle" maps a channel onto a model muscle
        char *eq = strchr(j->kept[i], '=');
        j->kept_as[i] = eq ? eq + 1 : j->kept[i];
        if (eq)
            *eq = '\0';
        if (!j->kept[i][0] || !j->kept_as[i][0]) {
            fprintf(stderr, "msyn extract: --keep: empty name in '%s'\n", keep);
            return MSYN_EXIT_BAD_INPUT;
        }
        j->renamed |= eq != NULL;
        for (int d = 0; d < i; d++)
            if (!strcmp(j->kept_as[i], j->kept_as[d])) {
                fprintf(stderr, "msyn extract: --keep: muscle name '%s' given twice\n", j->kept_as[i]);
                return MSYN_EXIT_BAD_INPUT;
            }
    }
    int *idx = malloc(sizeof(int) * (size_t)j->n_keep);
    int rc = idx ? msyn_name_map((const char *const *)j->chan, j->m, (const char *const *)j->kept,
                                 j->n_keep, idx, err, sizeof err)
                 : MSYN_ENOMEM;
    free(idx);
    if (rc) {
        fprintf(stderr, "msyn extract: --keep: %s among the %d extracted channels of %s:1\n",
                rc == MSYN_ENOMEM ? "out of memory" : err, j->m, j->a.emg[0]);
        return MSYN_EXIT_BAD_INPUT;
    }
    return 0;
}

// --mvc v1,...: one divisor > 0 per channel; 0 or an exit status.
static int parse_mvc(extract_job *j)
{
    if (msyn_split_names(j->a.mvc_list, &j->mvc_txt, &j->n_mvc) || j->n_mvc != j->m) {
        fprintf(stderr, "msyn extract: --mvc: %d values for %d channels\n", j->mvc_txt ? j->n_mvc : 0,
                j->m);
        return MSYN_EXIT_BAD_INPUT;
    }
    if (!(j->mvc = malloc(sizeof(double) * (size_t)j->m)))
        return out_of_memory();
    for (int c = 0; c < j->m; c++) {
        if (msyn_cli_double(CMD, "mvc", j->mvc_txt[c], &j->mvc[c]))
            return MSYN_EXIT_BAD_INPUT;
        if (!(j->mvc[c] > 0)) {
            fprintf(stderr, "msyn extract: --mvc: value %g for %s must be > 0\n", j->mvc[c], j->chan[c]);
            return MSYN_EXIT_BAD_INPUT;
        }
    }
    return 0;
}

// Rates that agree, enough samples, N within the channels; 0 or an exit status.
static int check_sizes(const extract_job *j)
{
    const extract_args *a = &j->a;
    double out_rate = a->rate > 0 ? a->rate : j->tr[0].fs;
    for (int i = 1; i < a->n_trials && !(a->rate > 0); i++)
        if (fabs(j->tr[i].fs - j->tr[0].fs) > 1e-6 * j->tr[0].fs) {
            fprintf(stderr, "msyn extract: %s:2:1 (time_s): sampled at %g Hz, but %s at %g Hz; "
                    "give --rate to resample both\n", a->emg[i], j->tr[i].fs, a->emg[0], j->tr[0].fs);
            return MSYN_EXIT_BAD_INPUT;
        }
    size_t total = 0;
    for (int i = 0; i < a->n_trials; i++)
        total += (size_t)(a->rate > 0 ? msyn_emg_resample_count(j->tr[i].t.n_rows, j->tr[i].fs, out_rate)
                                      : j->tr[i].t.n_rows);
    if (total < (size_t)j->m) {
        const msyn_table *t = &j->tr[a->n_trials - 1].t;
        fprintf(stderr, "msyn extract: %s:%d: %zu samples in all for %d channels; NMF needs at least "
                "as many samples as channels\n", a->emg[a->n_trials - 1],
                msyn_table_line(t, t->n_rows - 1), total, j->m);
        return MSYN_EXIT_BAD_INPUT;
    }
    if (a->n_syn > j->m) {
        fprintf(stderr, "msyn extract: --synergies %ld: more than the %d channels of %s:1\n", a->n_syn,
                j->m, a->emg[0]);
        return MSYN_EXIT_BAD_INPUT;
    }
    if (total > (size_t)0x7fffffff) {
        fprintf(stderr, "msyn extract: %zu samples are too many\n", total);
        return MSYN_EXIT_BAD_INPUT;
    }
    return 0;
}

// Everything read and checked before anything is computed; 0 or an exit status.
static int load(extract_job *j)
{
    int status = read_trials(j);
    if (!status)
        status = map_channels(j);
    if (!status)
        status = check_values(j);
    if (!status && j->a.keep)
        status = parse_keep(j);
    if (!status && j->a.mvc_list)
        status = parse_mvc(j);
    if (!status)
        status = check_sizes(j);
    return status;
}

// The trials as the library takes them (channel-major) and the settings.
static int prepare(extract_job *j)
{
    int m = j->m;
    for (int i = 0; i < j->a.n_trials; i++) {
        const msyn_table *t = &j->tr[i].t;
        if (!(j->tr[i].data = malloc(sizeof(double) * (size_t)m * (size_t)t->n_rows)))
            return out_of_memory();
        for (int c = 0; c < m; c++) {
            int k = j->col[(size_t)i * (size_t)m + (size_t)c];
            for (int r = 0; r < t->n_rows; r++)
                j->tr[i].data[(size_t)c * (size_t)t->n_rows + (size_t)r] =
                    t->data[(size_t)r * (size_t)t->n_cols + (size_t)k];
        }
        j->et[i] = (msyn_emg_trial){.data = j->tr[i].data, .n = t->n_rows, .fs = j->tr[i].fs};
    }
    msyn_trials_def *d = &j->def;
    *d = msyn_default_trials_def();
    d->extract.rate = j->a.rate;
    d->extract.n_synergies = (int)j->a.n_syn;
    d->extract.vaf = j->a.vaf_threshold;
    d->extract.nmf.restarts = (int)j->a.restarts;
    d->extract.nmf.seed = (uint64_t)j->a.seed;
    d->extract.nmf.max_iter = (int)j->a.max_iter;
    d->envelope = j->a.envelope;
    d->normalise = j->a.normalise;
    d->mvc = j->mvc;
    d->keep = (const char *const *)j->kept;
    d->keep_as = j->renamed ? (const char *const *)j->kept_as : NULL;
    d->n_keep = j->a.keep ? j->n_keep : 0;
    return 0;
}

// The extraction (synergy_extract.h); 0 or an exit status, the data's faults named by file.
static int run(extract_job *j)
{
    char err[1024];
    int rc = msyn_extract_trials(j->et, j->a.n_trials, j->m, (const char *const *)j->chan, &j->def,
                                 &j->res, err, sizeof err);
    if (!rc)
        return 0;
    const msyn_trials_result *r = &j->res;
    if (r->failed_trial >= 0) { // the recording's fault (e.g. amplitudes overflow)
        fprintf(stderr, "msyn extract: %s: %s\n", j->a.emg[r->failed_trial], err);
        return MSYN_EXIT_BAD_INPUT;
    }
    if (r->failed_channel >= 0) {
        fprintf(stderr, "msyn extract: %s:1:%d (%s): %s\n", j->a.emg[0], j->col[r->failed_channel] + 1,
                j->chan[r->failed_channel], err);
        return MSYN_EXIT_BAD_INPUT;
    }
    fprintf(stderr, "msyn extract: %s\n", err);
    return rc == MSYN_EINVAL ? MSYN_EXIT_BAD_INPUT : MSYN_EXIT_INTERNAL;
}

// The output paths.
typedef struct out_paths {
    char w[4200], c[4200], fw[4200], fc[4200], report[4200];
} out_paths;

// W.csv, C.csv and the figures: everything is computed; each file appears whole.
static int write_files(const extract_job *j, out_paths *p)
{
    char err[1024];
    const char *out = j->a.out;
    const msyn_synergy_set *ws = j->a.keep ? &j->res.kept : &j->res.all;
    if (msyn_cli_mkdir(CMD, out))
        return MSYN_EXIT_BAD_INPUT;
    msyn_cli_path(p->w, sizeof p->w, out, "W.csv");
    msyn_cli_path(p->c, sizeof p->c, out, "C.csv");
    msyn_cli_path(p->fw, sizeof p->fw, out, "W.png");
    msyn_cli_path(p->fc, sizeof p->fc, out, "C.png");
    if (j->a.report)
        snprintf(p->report, sizeof p->report, "%s", j->a.report);
    else
        msyn_cli_path(p->report, sizeof p->report, out, "extract.json");
    if (msyn_synergy_set_write(ws, p->w, p->c, err, sizeof err) || figure_w(p->fw, ws, err, sizeof err) ||
        figure_c(p->fc, ws, err, sizeof err)) {
        fprintf(stderr, "msyn extract: %s\n", err);
        return MSYN_EXIT_BAD_INPUT;
    }
    return 0;
}

// The report's inputs, EMG chain and normalisation.
static void report_inputs(json_object *rep, const extract_job *j)
{
    const extract_args *a = &j->a;
    json_object *inputs = json_object_new_array();
    for (int i = 0; i < a->n_trials; i++) {
        json_object *o = json_object_new_object();
        json_object_object_add(o, "file", json_object_new_string(a->emg[i]));
        json_object_object_add(o, "samples", json_object_new_int(j->tr[i].t.n_rows));
        json_object_object_add(o, "sampling_hz", json_object_new_double(j->tr[i].fs));
        json_object_array_add(inputs, o);
    }
    json_object_object_add(rep, "command", json_object_new_string("extract"));
    json_object_object_add(rep, "inputs", inputs);
    json_object_object_add(rep, "input", json_object_new_string(a->envelope ? "envelope" : "raw"));
    if (!a->envelope) {
        const msyn_emg_def *ed = &j->def.extract.emg;
        json_object *ch = json_object_new_object();
        json_object_object_add(ch, "band_pass_hz", double_array((double[]){ed->band_low_hz, ed->band_high_hz}, 2, 1));
        json_object_object_add(ch, "band_pass_order", json_object_new_int(ed->band_order));
        json_object_object_add(ch, "envelope_low_pass_hz", json_object_new_double(ed->envelope_hz));
        json_object_object_add(ch, "envelope_order", json_object_new_int(ed->envelope_order));
        json_object_object_add(ch, "zero_phase", json_object_new_boolean(1));
        json_object_object_add(rep, "emg_chain", ch);
    }
    json_object_object_add(rep, "normalisation",
                           json_object_new_string(!a->normalise ? "none" : j->mvc ? "mvc" : "max"));
    json_object_object_add(rep, "normalisation_divisor", double_array(j->res.scale, j->m, 1));
    json_object_object_add(rep, "rate_hz", json_object_new_double(j->res.rate));
    json_object_object_add(rep, "samples", json_object_new_int64((int64_t)j->res.n_samples));
}

// The report's factorisation: N, VAF, iterations, W.
static void report_nmf(json_object *rep, const extract_job *j)
{
    const msyn_trials_result *r = &j->res;
    const msyn_nmf_def *nd = &j->def.extract.nmf;
    const msyn_synergy_set *ws = j->a.keep ? &r->kept : &r->all;
    int k = r->nmf.k;
    json_object_object_add(rep, "channels", string_array(j->chan, j->m));
    json_object_object_add(rep, "muscles_out", string_array(ws->muscles, ws->n_muscles));
    if (j->a.keep)
        json_object_object_add(rep, "muscles_out_channels", string_array(j->kept, j->n_keep));
    json_object_object_add(rep, "n_synergies", json_object_new_int(k));
    json_object_object_add(rep, "n_synergies_rule",
                           json_object_new_string(j->a.n_syn ? "given" : "smallest N with VAF >= threshold"));
    if (!j->a.n_syn) {
        json_object_object_add(rep, "vaf_threshold", json_object_new_double(j->a.vaf_threshold));
        json_object_object_add(rep, "threshold_reached", json_object_new_boolean(r->reached));
        json_object_object_add(rep, "vaf_by_n", double_array(r->vaf_by_n, k, 1));
    }
    json_object_object_add(rep, "vaf", json_object_new_double(r->nmf.vaf));
    json_object_object_add(rep, "r2", json_object_new_double(r->nmf.r2));
    if (j->a.keep) {
        json_object_object_add(rep, "vaf_kept_rows", json_object_new_double(r->vaf_kept));
        json_object_object_add(rep, "r2_kept_rows", json_object_new_double(r->r2_kept));
    }
    json_object_object_add(rep, "iterations", json_object_new_int(r->nmf.iterations));
    json_object_object_add(rep, "total_iterations", json_object_new_int(r->nmf.total_iterations));
    json_object_object_add(rep, "converged", json_object_new_boolean(r->nmf.converged));
    json_object_object_add(rep, "restarts", json_object_new_int(nd->restarts));
    json_object_object_add(rep, "best_start", json_object_new_int(r->nmf.best_start));
    json_object_object_add(rep, "seed", json_object_new_int64((int64_t)nd->seed));
    json_object_object_add(rep, "tolerance", json_object_new_double(nd->tol));
    json_object_object_add(rep, "w_normalisation", json_object_new_string("unit max per column"));
    json_object *wj = json_object_new_object();
    for (int i = 0; i < ws->n_muscles; i++)
        json_object_object_add(wj, ws->muscles[i], double_array(ws->W + (size_t)i * (size_t)k, k, 1));
    json_object_object_add(rep, "W", wj);
}

// The JSON report; 0 or an exit status.
static int write_report(const extract_job *j, const out_paths *p, double seconds_total)
{
    json_object *rep = json_object_new_object();
    report_inputs(rep, j);
    report_nmf(rep, j);
    json_object_object_add(rep, "seconds", json_object_new_double(j->res.nmf_seconds));
    json_object_object_add(rep, "seconds_total", json_object_new_double(seconds_total));
    json_object *files = json_object_new_object();
    json_object_object_add(files, "W", json_object_new_string(p->w));
    json_object_object_add(files, "C", json_object_new_string(p->c));
    json_object_object_add(files, "figure_W", json_object_new_string(p->fw));
    json_object_object_add(files, "figure_C", json_object_new_string(p->fc));
    json_object_object_add(rep, "files", files);
    int rc = write_json(p->report, rep);
    json_object_put(rep);
    return rc ? MSYN_EXIT_BAD_INPUT : 0;
}

static void print_summary(const extract_job *j, const out_paths *p)
{
    const extract_args *a = &j->a;
    const msyn_trials_result *r = &j->res;
    const msyn_synergy_set *ws = a->keep ? &r->kept : &r->all;
    int k = r->nmf.k;
    printf("msyn extract: %d trial%s, %d channels, %d samples at %g Hz (%s input)\n", a->n_trials,
           a->n_trials > 1 ? "s" : "", j->m, r->n_samples, r->rate, a->envelope ? "envelope" : "raw");
    if (!a->n_syn) {
        printf("VAF by N:");
        for (int i = 0; i < k; i++)
            printf(" %d:%.4f", i + 1, r->vaf_by_n[i]);
        printf("  (threshold %.2f%s)\n", a->vaf_threshold, r->reached ? "" : ", not reached");
    }
    printf("N = %d synergies: VAF %.4f, R2 %.4f, %d iterations (best of %d starts), %.3f s\n", k,
           r->nmf.vaf, r->nmf.r2, r->nmf.iterations, j->def.extract.nmf.restarts, r->nmf_seconds);
    if (a->keep)
        printf("kept %d rows: VAF %.4f, R2 %.4f\n", j->n_keep, r->vaf_kept, r->r2_kept);
    printf("%-16s", "muscle");
    for (int i = 0; i < k; i++)
        printf("   w%-5d", i + 1);
    printf("\n");
    for (int i = 0; i < ws->n_muscles; i++) {
        printf("%-16s", ws->muscles[i]);
        for (int c = 0; c < k; c++)
            printf(" %7.3f", ws->W[(size_t)i * (size_t)k + (size_t)c]);
        printf("\n");
    }
    printf("wrote %s, %s, %s, %s, %s\n", p->w, p->c, p->fw, p->fc, p->report);
}

// Parse, load, extract, write; the exit status.
static int extract_main(extract_job *j, int argc, char **argv)
{
    int status = parse_args(&j->a, argc, argv);
    if (status >= 0)
        return status;
    if ((status = check_args(&j->a)))
        return status;
    j->t_start = now();
    if ((status = load(j)) || (status = prepare(j)) || (status = run(j)))
        return status;
    out_paths *p = malloc(sizeof *p);
    if (!p)
        return out_of_memory();
    status = write_files(j, p);
    if (!status)
        status = write_report(j, p, now() - j->t_start);
    if (!status)
        print_summary(j, p);
    free(p);
    return status;
}

int msyn_cmd_extract(int argc, char **argv)
{
    extract_job *j = calloc(1, sizeof *j);
    if (!j) {
        fprintf(stderr, "msyn extract: out of memory\n");
        return MSYN_EXIT_INTERNAL;
    }
    j->a.normalise = 1, j->a.restarts = 5, j->a.seed = 1, j->a.max_iter = 500;
    j->a.vaf_threshold = 0.90;
    int status = extract_main(j, argc, argv);
    free_job(j);
    free(j);
    return status;
}
