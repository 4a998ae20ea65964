#include "synergy_extract.h"
#include "errors.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

msyn_extract_def msyn_default_extract_def(void)
{
    return (msyn_extract_def){.emg = msyn_default_emg_def(), .nmf = msyn_default_nmf_def(),
                              .rate = 100.0, .n_synergies = 0, .vaf = 0.90};
}

msyn_trials_def msyn_default_trials_def(void)
{
    msyn_trials_def d = {.extract = msyn_default_extract_def(), .normalise = 1};
    d.extract.rate = 0.0;
    return d;
}

void msyn_trials_result_free(msyn_trials_result *r)
{
    msyn_synergy_set_free(&r->all);
    msyn_synergy_set_free(&r->kept);
    msyn_nmf_free(&r->nmf);
    free(r->scale), free(r->vaf_by_n);
    memset(r, 0, sizeof *r);
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// The settings and the trials' sizes checked; *total gets the samples after resampling.
static int check_trials(const msyn_emg_trial *tr, int n_trials, int m, const msyn_trials_def *d,
                        int *total, char *err, size_t len)
{
    const msyn_extract_def *x = &d->extract;
    if (n_trials < 1 || m < 1 || x->n_synergies < 0 || x->n_synergies > m ||
        (!x->n_synergies && !(x->vaf > 0 && x->vaf <= 1)) || !(x->rate >= 0) ||
        (d->n_keep && !d->keep))
        return msyn_fail(err, len, MSYN_EINVAL, "extract: %d trials, %d channels, n_synergies %d "
                         "(0..channels), vaf %g (0, 1], rate %g Hz (>= 0), %d kept rows",
                         n_trials, m, x->n_synergies, x->vaf, x->rate, d->n_keep);
    double rate = x->rate > 0 ? x->rate : tr[0].fs;
    long long sum = 0;
    for (int i = 0; i < n_trials; i++) {
        if (!tr[i].data || tr[i].n < 2 || !(tr[i].fs > 0))
            return msyn_fail(err, len, MSYN_EINVAL, "extract: trial %d: %d samples at %g Hz", i + 1,
                             tr[i].n, tr[i].fs);
        if (!(x->rate > 0) && fabs(tr[i].fs - tr[0].fs) > 1e-6 * tr[0].fs)
            return msyn_fail(err, len, MSYN_EINVAL, "extract: trial %d sampled at %g Hz, trial 1 at "
                             "%g Hz: give a rate to resample both", i + 1, tr[i].fs, tr[0].fs);
        sum += x->rate > 0 ? msyn_emg_resample_count(tr[i].n, tr[i].fs, rate) : tr[i].n;
    }
    if (sum < m || sum > INT_MAX)
        return msyn_fail(err, len, MSYN_EINVAL, "extract: %lld samples for %d channels (at least "
                         "as many as channels, at most %d)", sum, m, INT_MAX);
    *total = (int)sum;
    return 0;
}

// Every trial's envelopes at the output rate, concatenated into A (m x total);
// 0 or a negative code with a message and r->failed_trial / failed_channel.
static int envelopes(const msyn_emg_trial *tr, int n_trials, int m, const msyn_trials_def *d,
                     double *A, size_t total, msyn_trials_result *r, char *err, size_t len)
{
    double rate = r->rate;
    size_t off = 0;
    for (int i = 0; i < n_trials; i++) {
        int nr = tr[i].n, n_out = d->extract.rate > 0 ? msyn_emg_resample_count(nr, tr[i].fs, rate) : nr;
        double *x = malloc(sizeof(double) * (size_t)nr);
        if (!x)
            return msyn_fail(err, len, MSYN_ENOMEM, "extract: out of memory");
        for (int c = 0; c < m; c++) {
            memcpy(x, tr[i].data + (size_t)c * (size_t)nr, sizeof(double) * (size_t)nr);
            int rc = 0;
            for (int t = 0; d->envelope && t < nr && !rc; t++)
                if (!(x[t] >= 0))
                    rc = msyn_fail(err, len, MSYN_EINVAL, "negative envelope value %g at sample %d",
                                   x[t], t + 1);
            if (!rc && !d->envelope)
                rc = msyn_emg_envelope(&d->extract.emg, x, nr, tr[i].fs, x, err, len);
            double *dst = A + (size_t)c * total + off;
            if (!rc && d->extract.rate > 0)
                rc = msyn_emg_resample(x, nr, tr[i].fs, rate, dst);
            else if (!rc)
                memcpy(dst, x, sizeof(double) * (size_t)nr);
            if (rc) {
                r->failed_trial = i, r->failed_channel = c;
                free(x);
                return rc;
            }
        }
        free(x);
        off += (size_t)n_out;
    }
    return 0;
}

// Each channel divided by its MVC value or maximum, the divisors in r->scale.
static int normalise(double *A, int m, size_t total, const msyn_trials_def *d,
                     msyn_trials_result *r, char *err, size_t len)
{
    for (int c = 0; c < m; c++) {
        r->scale[c] = 1.0;
        if (d->normalise && msyn_emg_normalise(A + (size_t)c * total, (int)total,
                                               d->mvc ? d->mvc[c] : 0.0, &r->scale[c])) {
            r->failed_channel = c;
            return msyn_fail(err, len, MSYN_EINVAL, "the channel's envelope is zero throughout "
                             "(cannot normalise)");
        }
    }
    return 0;
}

// NMF with N given, or the smallest N reaching the VAF threshold.
static int factorise(const double *A, int m, int total, const msyn_trials_def *d,
                     msyn_trials_result *r, char *err, size_t len)
{
    msyn_nmf_def nd = d->extract.nmf;
    double t0 = now();
    int rc;
    r->reached = 1;
    if (d->extract.n_synergies > 0) {
        nd.n_synergies = d->extract.n_synergies;
        rc = msyn_nmf(A, m, total, &nd, &r->nmf, err, len);
    } else {
        rc = msyn_nmf_choose(A, m, total, &nd, d->extract.vaf, m, &r->nmf, r->vaf_by_n, &r->reached,
                             err, len);
    }
    r->nmf_seconds = now() - t0;
    return rc;
}

// r->all from the factorisation, and r->kept with the kept rows' own fit.
static int named_sets(const msyn_emg_trial *tr, int n_trials, int m, const char *const *channels,
                      const msyn_trials_def *d, const double *A, msyn_trials_result *r, char *err,
                      size_t len)
{
    size_t total = (size_t)r->n_samples;
    int k = r->nmf.k;
    if (msyn_synergy_set_init(&r->all, m, k, (int)total, channels))
        return msyn_fail(err, len, MSYN_ENOMEM, "extract: out of memory");
    memcpy(r->all.W, r->nmf.W, sizeof(double) * (size_t)m * (size_t)k);
    memcpy(r->all.C, r->nmf.C, sizeof(double) * (size_t)k * total);
    size_t off = 0;
    double t_off = 0.0;
    for (int i = 0; i < n_trials; i++) { // trials follow each other one sample apart
        int n_out = d->extract.rate > 0 ? msyn_emg_resample_count(tr[i].n, tr[i].fs, r->rate) : tr[i].n;
        for (int j = 0; j < n_out; j++)
            r->all.time[off + (size_t)j] = t_off + j / r->rate;
        off += (size_t)n_out;
        t_off += n_out / r->rate;
    }
    r->vaf_kept = r->nmf.vaf, r->r2_kept = r->nmf.r2;
    if (!d->n_keep)
        return 0;
    int rc = msyn_synergy_set_select(&r->all, d->keep, d->keep_as, d->n_keep, &r->kept, err, len);
    if (rc)
        return rc;
    double *Ak = malloc(sizeof(double) * (size_t)d->n_keep * total);
    int *idx = malloc(sizeof(int) * (size_t)d->n_keep);
    rc = Ak && idx ? msyn_name_map(channels, m, d->keep, d->n_keep, idx, err, len) : MSYN_ENOMEM;
    for (int i = 0; !rc && i < d->n_keep; i++)
        memcpy(Ak + (size_t)i * total, A + (size_t)idx[i] * total, sizeof(double) * total);
    if (!rc)
        rc = msyn_nmf_fit(Ak, r->kept.W, r->kept.C, d->n_keep, (int)total, k, &r->vaf_kept,
                          &r->r2_kept);
    free(Ak), free(idx);
    return rc == MSYN_ENOMEM ? msyn_fail(err, len, rc, "extract: out of memory") : rc;
}

int msyn_extract_trials(const msyn_emg_trial *tr, int n_trials, int m, const char *const *channels,
                        const msyn_trials_def *d, msyn_trials_result *r, char *err, size_t len)
{
    memset(r, 0, sizeof *r);
    r->failed_trial = r->failed_channel = -1;
    int total = 0, rc = check_trials(tr, n_trials, m, d, &total, err, len);
    if (!rc && d->n_keep && !channels)
        rc = msyn_fail(err, len, MSYN_EINVAL, "extract: rows kept by name need channel names");
    if (rc)
        return rc;
    r->rate = d->extract.rate > 0 ? d->extract.rate : tr[0].fs;
    r->n_samples = total;
    double *A = malloc(sizeof(double) * (size_t)m * (size_t)total);
    r->scale = malloc(sizeof(double) * (size_t)m);
    r->vaf_by_n = malloc(sizeof(double) * (size_t)m);
    if (!A || !r->scale || !r->vaf_by_n)
        rc = msyn_fail(err, len, MSYN_ENOMEM, "extract: out of memory");
    for (int j = 0; !rc && j < m; j++)
        r->vaf_by_n[j] = NAN;
    if (!rc)
        rc = envelopes(tr, n_trials, m, d, A, (size_t)total, r, err, len);
    if (!rc)
        rc = normalise(A, m, (size_t)total, d, r, err, len);
    if (!rc)
        rc = factorise(A, m, total, d, r, err, len);
    if (!rc && channels)
        rc = named_sets(tr, n_trials, m, channels, d, A, r, err, len);
    free(A);
    return rc;
}

int msyn_extract_synergies(const double *raw, int m, int n, double fs, const msyn_extract_def *d,
                           msyn_nmf_result *r, double *rate_out, char *err, size_t len)
{
    memset(r, 0, sizeof *r);
    if (m < 1 || n < 2 || !(fs > 0))
        return msyn_fail(err, len, MSYN_EINVAL, "extract: %d channels, %d samples at %g Hz", m, n, fs);
    msyn_trials_def td = msyn_default_trials_def();
    td.extract = *d;
    msyn_emg_trial tr = {.data = raw, .n = n, .fs = fs};
    msyn_trials_result res;
    int rc = msyn_extract_trials(&tr, 1, m, NULL, &td, &res, err, len);
    if (rc && res.failed_channel >= 0 && err && len) { // say which channel
        char why[256];
        snprintf(why, sizeof why, "%s", err);
        msyn_fail(err, len, rc, "extract: channel %d: %s", res.failed_channel + 1, why);
    }
    if (!rc) {
        *r = res.nmf; // the caller's from here
        memset(&res.nmf, 0, sizeof res.nmf);
        if (rate_out)
            *rate_out = res.rate;
    }
    msyn_trials_result_free(&res);
    return rc;
}
