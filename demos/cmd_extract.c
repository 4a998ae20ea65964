// msyn extract: EMG CSV files -> envelopes -> NMF -> W.csv, C.csv, a JSON report
// and the paper's figures 7 (bars of each w_i) and 8 (c_i(t)).
#include "atomic_write.h"
#include "cli.h"
#include "json_file.h"
#include "csv_table.h"
#include "emg.h"
#include "errors.h"
#include "nmf.h"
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

typedef struct trial {
    const char *path;
    msyn_table t;
    double fs;   // input sampling rate
    int n_out;   // samples after resampling
    double *env; // m x n_out, channels as rows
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

int msyn_cmd_extract(int argc, char **argv)
{
    const char *emg[MAX_TRIALS], *channels = NULL, *keep = NULL, *mvc_list = NULL, *out = NULL;
    const char *report = NULL;
    int n_trials = 0, envelope = 0, normalise = 1;
    long n_syn = 0, restarts = 5, seed = 1, max_iter = 500;
    double vaf_threshold = 0.90, rate = 0.0;
    int have_vaf = 0;
    enum { O_RAW = 256, O_ENV, O_MVC, O_NONORM, O_RESTARTS, O_SEED, O_MAXIT, O_KEEP };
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
        switch (c) {
        case 'e':
            if (n_trials == MAX_TRIALS) {
                fprintf(stderr, "msyn extract: more than %d --emg files\n", MAX_TRIALS);
                return MSYN_EXIT_BAD_INPUT;
            }
            emg[n_trials++] = optarg;
            break;
        case 'c': channels = optarg; break;
        case O_KEEP: keep = optarg; break;
        case O_RAW: envelope = 0; break;
        case O_ENV: envelope = 1; break;
        case O_MVC: mvc_list = optarg; break;
        case O_NONORM: normalise = 0; break;
        case 'r':
            if (msyn_cli_double(CMD, "rate", optarg, &rate))
                return MSYN_EXIT_BAD_INPUT;
            if (!(rate > 0)) {
                fprintf(stderr, "msyn extract: --rate: %g Hz must be > 0\n", rate);
                return MSYN_EXIT_BAD_INPUT;
            }
            break;
        case 'n':
            if (msyn_cli_int(CMD, "synergies", optarg, 1, MSYN_NMF_MAX_K, &n_syn))
                return MSYN_EXIT_BAD_INPUT;
            break;
        case 'v':
            if (msyn_cli_double(CMD, "vaf", optarg, &vaf_threshold))
                return MSYN_EXIT_BAD_INPUT;
            if (!(vaf_threshold > 0 && vaf_threshold <= 1)) {
                fprintf(stderr, "msyn extract: --vaf: %g must lie in (0, 1]\n", vaf_threshold);
                return MSYN_EXIT_BAD_INPUT;
            }
            have_vaf = 1;
            break;
        case O_RESTARTS:
            if (msyn_cli_int(CMD, "restarts", optarg, 1, 1000, &restarts))
                return MSYN_EXIT_BAD_INPUT;
            break;
        case O_SEED:
            if (msyn_cli_int(CMD, "seed", optarg, 0, 2147483647L, &seed))
                return MSYN_EXIT_BAD_INPUT;
            break;
        case O_MAXIT:
            if (msyn_cli_int(CMD, "max-iter", optarg, 1, 1000000, &max_iter))
                return MSYN_EXIT_BAD_INPUT;
            break;
        case 'o': out = optarg; break;
        case 'j': report = optarg; break;
        case 'h': help(stdout); return MSYN_EXIT_OK;
        default: help(stderr); return MSYN_EXIT_BAD_INPUT;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "msyn extract: unexpected argument '%s'\n", argv[optind]);
        return MSYN_EXIT_BAD_INPUT;
    }
    if (!n_trials || !out) {
        fprintf(stderr, "msyn extract: %s is required (see msyn extract --help)\n",
                !n_trials ? "--emg FILE.csv" : "--out DIR");
        return MSYN_EXIT_BAD_INPUT;
    }
    if (n_syn && have_vaf) {
        fprintf(stderr, "msyn extract: give --synergies N or --vaf X, not both\n");
        return MSYN_EXIT_BAD_INPUT;
    }
    if (mvc_list && !normalise) {
        fprintf(stderr, "msyn extract: --mvc and --no-normalise exclude each other\n");
        return MSYN_EXIT_BAD_INPUT;
    }

    double t_start = now();
    int status = MSYN_EXIT_BAD_INPUT, m = 0, n_keep = 0, n_mvc = 0, reached = 1;
    char err[1024], **chan = NULL, **kept = NULL, **kept_as = NULL, **mvc_txt = NULL;
    int renamed = 0;
    int *col = NULL;
    double *mvc = NULL, *scale = NULL, *A = NULL, *vaf_by_n = NULL;
    trial tr[MAX_TRIALS];
    memset(tr, 0, sizeof tr);
    msyn_nmf_result res;
    memset(&res, 0, sizeof res);
    msyn_synergy_set all, outset;
    memset(&all, 0, sizeof all);
    memset(&outset, 0, sizeof outset);
    json_object *rep = NULL;

    // --- read and check every input before computing anything -------------
    for (int i = 0; i < n_trials; i++) {
        tr[i].path = emg[i];
        int rc = msyn_table_read(emg[i], 0, &tr[i].t, err, sizeof err);
        if (!rc)
            rc = msyn_table_check_time(&tr[i].t, emg[i], 2, err, sizeof err);
        if (rc) {
            fprintf(stderr, "msyn extract: %s\n", err);
            goto done;
        }
        if (tr[i].t.n_cols < 2) {
            fprintf(stderr, "msyn extract: %s:1:2: no EMG channel after time_s\n", emg[i]);
            goto done;
        }
        if (sampling_rate(&tr[i], &tr[i].fs))
            goto done;
    }
    // Channels: named ones, or every column of the first file; the same in every file.
    if (channels) {
        if (msyn_split_names(channels, &chan, &m)) {
            fprintf(stderr, "msyn extract: --channels: empty name in '%s'\n", channels);
            goto done;
        }
    } else {
        m = tr[0].t.n_cols - 1;
        chan = malloc(sizeof(char *) * (size_t)m);
        if (!chan) {
            status = MSYN_EXIT_INTERNAL;
            goto done;
        }
        for (int c = 0; c < m; c++)
            chan[c] = tr[0].t.names[c + 1];
    }
    col = malloc(sizeof(int) * (size_t)m * (size_t)n_trials);
    if (!col) {
        status = MSYN_EXIT_INTERNAL;
        goto done;
    }
    for (int i = 0; i < n_trials; i++) {
        const msyn_table *t = &tr[i].t;
        if (msyn_name_map((const char *const *)t->names + 1, t->n_cols - 1, (const char *const *)chan,
                          m, col + (size_t)i * (size_t)m, err, sizeof err)) {
            fprintf(stderr, "msyn extract: %s:1: %s (%s)\n", emg[i], err,
                    channels ? "--channels" : "channels of the first --emg file");
            goto done;
        }
        for (int c = 0; c < m; c++)
            col[(size_t)i * (size_t)m + (size_t)c]++; // table column: after time_s
        if (envelope)
            for (int r = 0; r < t->n_rows; r++)
                for (int c = 0; c < m; c++) {
                    int k = col[(size_t)i * (size_t)m + (size_t)c];
                    double v = t->data[(size_t)r * (size_t)t->n_cols + (size_t)k];
                    if (v < 0) {
                        fprintf(stderr,
                                "msyn extract: %s:%d:%d (%s): negative envelope value %g "
                                "(--envelope input must be >= 0; raw EMG needs --raw)\n",
                                emg[i], msyn_table_line(t, r), k + 1, t->names[k], v);
                        goto done;
                    }
                }
        if (!envelope) {
            if (tr[i].fs < 1000.0) {
                fprintf(stderr,
                        "msyn extract: %s:2:1 (time_s): sampled at %g Hz; raw EMG needs >= 1000 Hz "
                        "(or give --envelope)\n",
                        emg[i], tr[i].fs);
                goto done;
            }
            if (t->n_rows <= 27) {
                fprintf(stderr,
                        "msyn extract: %s:%d: %d samples; the zero-phase band-pass needs more than 27\n",
                        emg[i], msyn_table_line(t, t->n_rows - 1), t->n_rows);
                goto done;
            }
        }
    }
    if (keep) {
        int *idx = NULL;
        if (msyn_split_names(keep, &kept, &n_keep) || !(idx = malloc(sizeof(int) * (size_t)n_keep)) ||
            !(kept_as = malloc(sizeof(char *) * (size_t)n_keep))) {
            free(idx);
            fprintf(stderr, "msyn extract: --keep: empty name in '%s'\n", keep);
            goto done;
        }
        // "channel=muscle" items map a channel onto a model muscle's name.
        for (int i = 0; i < n_keep; i++) {
            char *eq = strchr(kept[i], '=');
            kept_as[i] = eq ? eq + 1 : kept[i];
            if (eq)
                *eq = '\0';
            if (!kept[i][0] || !kept_as[i][0]) {
                free(idx);
                fprintf(stderr, "msyn extract: --keep: empty name in '%s'\n", keep);
                goto done;
            }
            renamed |= eq != NULL;
            for (int d = 0; d < i; d++)
                if (!strcmp(kept_as[i], kept_as[d])) {
                    free(idx);
                    fprintf(stderr, "msyn extract: --keep: muscle name '%s' given twice\n", kept_as[i]);
                    goto done;
                }
        }
        int rc = msyn_name_map((const char *const *)chan, m, (const char *const *)kept, n_keep, idx,
                               err, sizeof err);
        free(idx);
        if (rc) {
            fprintf(stderr, "msyn extract: --keep: %s among the %d extracted channels of %s:1\n", err,
                    m, emg[0]);
            goto done;
        }
    }
    if (mvc_list) {
        if (msyn_split_names(mvc_list, &mvc_txt, &n_mvc) || n_mvc != m) {
            fprintf(stderr, "msyn extract: --mvc: %d values for %d channels\n", mvc_txt ? n_mvc : 0, m);
            goto done;
        }
        mvc = malloc(sizeof(double) * (size_t)m);
        if (!mvc) {
            status = MSYN_EXIT_INTERNAL;
            goto done;
        }
        for (int c = 0; c < m; c++)
            if (msyn_cli_double(CMD, "mvc", mvc_txt[c], &mvc[c]))
                goto done;
            else if (!(mvc[c] > 0)) {
                fprintf(stderr, "msyn extract: --mvc: value %g for %s must be > 0\n", mvc[c], chan[c]);
                goto done;
            }
    }
    double out_rate = rate > 0 ? rate : tr[0].fs;
    for (int i = 1; i < n_trials && !(rate > 0); i++)
        if (fabs(tr[i].fs - tr[0].fs) > 1e-6 * tr[0].fs) {
            fprintf(stderr,
                    "msyn extract: %s:2:1 (time_s): sampled at %g Hz, but %s at %g Hz; "
                    "give --rate to resample both\n",
                    emg[i], tr[i].fs, emg[0], tr[0].fs);
            goto done;
        }
    size_t total = 0;
    for (int i = 0; i < n_trials; i++) {
        tr[i].n_out = rate > 0 ? msyn_emg_resample_count(tr[i].t.n_rows, tr[i].fs, out_rate)
                               : tr[i].t.n_rows;
        total += (size_t)tr[i].n_out;
    }
    if (total < (size_t)m) {
        const msyn_table *t = &tr[n_trials - 1].t;
        fprintf(stderr,
                "msyn extract: %s:%d: %zu samples in all for %d channels; NMF needs at least as "
                "many samples as channels\n",
                emg[n_trials - 1], msyn_table_line(t, t->n_rows - 1), total, m);
        goto done;
    }
    if (n_syn > m) {
        fprintf(stderr, "msyn extract: --synergies %ld: more than the %d channels of %s:1\n", n_syn, m,
                emg[0]);
        goto done;
    }
    if (total > (size_t)0x7fffffff) {
        fprintf(stderr, "msyn extract: %zu samples are too many\n", total);
        goto done;
    }

    // --- envelopes, normalisation, concatenation ---------------------------
    status = MSYN_EXIT_INTERNAL;
    msyn_emg_def ed = msyn_default_emg_def();
    A = malloc(sizeof(double) * (size_t)m * total);
    scale = malloc(sizeof(double) * (size_t)m);
    vaf_by_n = malloc(sizeof(double) * (size_t)m);
    if (!A || !scale || !vaf_by_n)
        goto oom;
    double *x = NULL;
    size_t off = 0;
    for (int i = 0; i < n_trials; i++) {
        const msyn_table *t = &tr[i].t;
        int nr = t->n_rows;
        if (!(x = malloc(sizeof(double) * (size_t)nr)))
            goto oom;
        for (int c = 0; c < m; c++) {
            int k = col[(size_t)i * (size_t)m + (size_t)c];
            for (int r = 0; r < nr; r++)
                x[r] = t->data[(size_t)r * (size_t)t->n_cols + (size_t)k];
            if (!envelope && msyn_emg_envelope(&ed, x, nr, tr[i].fs, x, err, sizeof err)) {
                fprintf(stderr, "msyn extract: %s: %s\n", emg[i], err);
                free(x);
                status = MSYN_EXIT_BAD_INPUT; // the recording's fault (e.g. amplitudes overflow)
                goto done;
            }
            double *dst = A + (size_t)c * total + off;
            if (rate > 0)
                msyn_emg_resample(x, nr, tr[i].fs, out_rate, dst);
            else
                memcpy(dst, x, sizeof(double) * (size_t)nr);
        }
        free(x);
        off += (size_t)tr[i].n_out;
    }
    for (int c = 0; c < m; c++) {
        scale[c] = 1.0;
        if (normalise && msyn_emg_normalise(A + (size_t)c * total, (int)total, mvc ? mvc[c] : 0.0,
                                            &scale[c])) {
            fprintf(stderr, "msyn extract: %s:1:%d (%s): the channel's envelope is zero throughout "
                            "(cannot normalise)\n", emg[0], col[c] + 1, chan[c]);
            status = MSYN_EXIT_BAD_INPUT;
            goto done;
        }
    }

    // --- NMF ----------------------------------------------------------------
    msyn_nmf_def nd = msyn_default_nmf_def();
    nd.restarts = (int)restarts, nd.seed = (uint64_t)seed, nd.max_iter = (int)max_iter;
    double t_nmf = now();
    int rc;
    if (n_syn) {
        nd.n_synergies = (int)n_syn;
        rc = msyn_nmf(A, m, (int)total, &nd, &res, err, sizeof err);
    } else
        rc = msyn_nmf_choose(A, m, (int)total, &nd, vaf_threshold, m, &res, vaf_by_n, &reached, err,
                             sizeof err);
    t_nmf = now() - t_nmf;
    if (rc) {
        fprintf(stderr, "msyn extract: %s\n", err);
        status = rc == MSYN_EINVAL ? MSYN_EXIT_BAD_INPUT : MSYN_EXIT_INTERNAL;
        goto done;
    }
    int k = res.k;
    if (msyn_synergy_set_init(&all, m, k, (int)total, (const char *const *)chan))
        goto oom;
    memcpy(all.W, res.W, sizeof(double) * (size_t)m * (size_t)k);
    memcpy(all.C, res.C, sizeof(double) * (size_t)k * total);
    off = 0;
    double t_off = 0.0;
    for (int i = 0; i < n_trials; i++) { // trials follow each other one sample apart
        for (int j = 0; j < tr[i].n_out; j++)
            all.time[off + (size_t)j] = t_off + j / out_rate;
        off += (size_t)tr[i].n_out;
        t_off += tr[i].n_out / out_rate;
    }
    double vaf_keep = res.vaf, r2_keep = res.r2;
    if (keep) {
        if (msyn_synergy_set_select(&all, (const char *const *)kept,
                                    renamed ? (const char *const *)kept_as : NULL, n_keep, &outset,
                                    err, sizeof err)) {
            fprintf(stderr, "msyn extract: --keep: %s\n", err);
            status = MSYN_EXIT_BAD_INPUT;
            goto done;
        }
        double *Ak = malloc(sizeof(double) * (size_t)n_keep * total);
        int *idx = malloc(sizeof(int) * (size_t)n_keep);
        if (!Ak || !idx) {
            free(Ak), free(idx);
            goto oom;
        }
        msyn_name_map((const char *const *)chan, m, (const char *const *)kept, n_keep, idx, NULL, 0);
        for (int i = 0; i < n_keep; i++)
            memcpy(Ak + (size_t)i * total, A + (size_t)idx[i] * total, sizeof(double) * total);
        rc = msyn_nmf_fit(Ak, outset.W, outset.C, n_keep, (int)total, k, &vaf_keep, &r2_keep);
        free(Ak), free(idx);
        if (rc)
            goto oom;
    }
    const msyn_synergy_set *ws = keep ? &outset : &all;

    // --- outputs: everything is computed; each file appears whole ----------
    if (msyn_cli_mkdir(CMD, out)) {
        status = MSYN_EXIT_BAD_INPUT;
        goto done;
    }
    char pw[4200], pc[4200], fw[4200], fc[4200], pj[4200];
    msyn_cli_path(pw, sizeof pw, out, "W.csv");
    msyn_cli_path(pc, sizeof pc, out, "C.csv");
    msyn_cli_path(fw, sizeof fw, out, "W.png");
    msyn_cli_path(fc, sizeof fc, out, "C.png");
    if (!report)
        report = msyn_cli_path(pj, sizeof pj, out, "extract.json");
    if (msyn_synergy_set_write(ws, pw, pc, err, sizeof err) || figure_w(fw, ws, err, sizeof err) ||
        figure_c(fc, ws, err, sizeof err)) {
        fprintf(stderr, "msyn extract: %s\n", err);
        goto done;
    }
    double seconds_total = now() - t_start;

    rep = json_object_new_object();
    json_object *inputs = json_object_new_array();
    for (int i = 0; i < n_trials; i++) {
        json_object *o = json_object_new_object();
        json_object_object_add(o, "file", json_object_new_string(emg[i]));
        json_object_object_add(o, "samples", json_object_new_int(tr[i].t.n_rows));
        json_object_object_add(o, "sampling_hz", json_object_new_double(tr[i].fs));
        json_object_array_add(inputs, o);
    }
    json_object_object_add(rep, "command", json_object_new_string("extract"));
    json_object_object_add(rep, "inputs", inputs);
    json_object_object_add(rep, "input", json_object_new_string(envelope ? "envelope" : "raw"));
    if (!envelope) {
        json_object *ch = json_object_new_object();
        json_object_object_add(ch, "band_pass_hz", double_array((double[]){ed.band_low_hz, ed.band_high_hz}, 2, 1));
        json_object_object_add(ch, "band_pass_order", json_object_new_int(ed.band_order));
        json_object_object_add(ch, "envelope_low_pass_hz", json_object_new_double(ed.envelope_hz));
        json_object_object_add(ch, "envelope_order", json_object_new_int(ed.envelope_order));
        json_object_object_add(ch, "zero_phase", json_object_new_boolean(1));
        json_object_object_add(rep, "emg_chain", ch);
    }
    json_object_object_add(rep, "normalisation",
                           json_object_new_string(!normalise ? "none" : mvc ? "mvc" : "max"));
    json_object_object_add(rep, "normalisation_divisor", double_array(scale, m, 1));
    json_object_object_add(rep, "rate_hz", json_object_new_double(out_rate));
    json_object_object_add(rep, "samples", json_object_new_int64((int64_t)total));
    json_object_object_add(rep, "channels", string_array(chan, m));
    json_object_object_add(rep, "muscles_out", string_array(ws->muscles, ws->n_muscles));
    if (keep)
        json_object_object_add(rep, "muscles_out_channels", string_array(kept, n_keep));
    json_object_object_add(rep, "n_synergies", json_object_new_int(k));
    json_object_object_add(rep, "n_synergies_rule",
                           json_object_new_string(n_syn ? "given" : "smallest N with VAF >= threshold"));
    if (!n_syn) {
        json_object_object_add(rep, "vaf_threshold", json_object_new_double(vaf_threshold));
        json_object_object_add(rep, "threshold_reached", json_object_new_boolean(reached));
        json_object_object_add(rep, "vaf_by_n", double_array(vaf_by_n, k, 1));
    }
    json_object_object_add(rep, "vaf", json_object_new_double(res.vaf));
    json_object_object_add(rep, "r2", json_object_new_double(res.r2));
    if (keep) {
        json_object_object_add(rep, "vaf_kept_rows", json_object_new_double(vaf_keep));
        json_object_object_add(rep, "r2_kept_rows", json_object_new_double(r2_keep));
    }
    json_object_object_add(rep, "iterations", json_object_new_int(res.iterations));
    json_object_object_add(rep, "total_iterations", json_object_new_int(res.total_iterations));
    json_object_object_add(rep, "converged", json_object_new_boolean(res.converged));
    json_object_object_add(rep, "restarts", json_object_new_int(nd.restarts));
    json_object_object_add(rep, "best_start", json_object_new_int(res.best_start));
    json_object_object_add(rep, "seed", json_object_new_int64((int64_t)nd.seed));
    json_object_object_add(rep, "tolerance", json_object_new_double(nd.tol));
    json_object_object_add(rep, "w_normalisation", json_object_new_string("unit max per column"));
    json_object *wj = json_object_new_object();
    for (int i = 0; i < ws->n_muscles; i++)
        json_object_object_add(wj, ws->muscles[i], double_array(ws->W + (size_t)i * (size_t)k, k, 1));
    json_object_object_add(rep, "W", wj);
    json_object_object_add(rep, "seconds", json_object_new_double(t_nmf));
    json_object_object_add(rep, "seconds_total", json_object_new_double(seconds_total));
    json_object *files = json_object_new_object();
    json_object_object_add(files, "W", json_object_new_string(pw));
    json_object_object_add(files, "C", json_object_new_string(pc));
    json_object_object_add(files, "figure_W", json_object_new_string(fw));
    json_object_object_add(files, "figure_C", json_object_new_string(fc));
    json_object_object_add(rep, "files", files);
    if (write_json(report, rep))
        goto done;

    printf("msyn extract: %d trial%s, %d channels, %zu samples at %g Hz (%s input)\n", n_trials,
           n_trials > 1 ? "s" : "", m, total, out_rate, envelope ? "envelope" : "raw");
    if (!n_syn) {
        printf("VAF by N:");
        for (int j = 0; j < k; j++)
            printf(" %d:%.4f", j + 1, vaf_by_n[j]);
        printf("  (threshold %.2f%s)\n", vaf_threshold, reached ? "" : ", not reached");
    }
    printf("N = %d synergies: VAF %.4f, R2 %.4f, %d iterations (best of %d starts), %.3f s\n", k,
           res.vaf, res.r2, res.iterations, nd.restarts, t_nmf);
    if (keep)
        printf("kept %d rows: VAF %.4f, R2 %.4f\n", n_keep, vaf_keep, r2_keep);
    printf("%-16s", "muscle");
    for (int j = 0; j < k; j++)
        printf("   w%-5d", j + 1);
    printf("\n");
    for (int i = 0; i < ws->n_muscles; i++) {
        printf("%-16s", ws->muscles[i]);
        for (int j = 0; j < k; j++)
            printf(" %7.3f", ws->W[(size_t)i * (size_t)k + (size_t)j]);
        printf("\n");
    }
    printf("wrote %s, %s, %s, %s, %s\n", pw, pc, fw, fc, report);
    status = MSYN_EXIT_OK;
    goto done;
oom:
    fprintf(stderr, "msyn extract: out of memory\n");
    status = MSYN_EXIT_INTERNAL;
done:
    if (rep)
        json_object_put(rep);
    msyn_synergy_set_free(&all);
    msyn_synergy_set_free(&outset);
    msyn_nmf_free(&res);
    for (int i = 0; i < n_trials; i++)
        msyn_table_free(&tr[i].t);
    free(chan);
    free(kept), free(kept_as), free(mvc_txt), free(col), free(mvc), free(scale), free(A), free(vaf_by_n);
    return status;
}
