#include "synergy_extract.h"
#include "errors.h"

#include <stdlib.h>
#include <string.h>

msyn_extract_def msyn_default_extract_def(void)
{
    return (msyn_extract_def){.emg = msyn_default_emg_def(), .nmf = msyn_default_nmf_def(),
                              .rate = 100.0, .n_synergies = 0, .vaf = 0.90};
}

int msyn_extract_synergies(const double *raw, int m, int n, double fs, const msyn_extract_def *d,
                           msyn_nmf_result *r, double *rate_out, char *err, size_t len)
{
    memset(r, 0, sizeof *r);
    if (m < 1 || n < 2 || !(fs > 0))
        return msyn_fail(err, len, MSYN_EINVAL, "extract: %d channels, %d samples at %g Hz", m, n, fs);
    double rate = d->rate > 0 ? d->rate : fs;
    int n_out = d->rate > 0 ? msyn_emg_resample_count(n, fs, rate) : n;
    double *A = malloc(sizeof(double) * (size_t)m * (size_t)n_out);
    double *x = malloc(sizeof(double) * (size_t)n);
    int rc = !A || !x ? msyn_fail(err, len, MSYN_ENOMEM, "extract: out of memory") : 0;
    for (int c = 0; c < m && !rc; c++) {
        rc = msyn_emg_envelope(&d->emg, raw + (size_t)c * (size_t)n, n, fs, x, err, len);
        double *dst = A + (size_t)c * (size_t)n_out;
        if (!rc && d->rate > 0)
            rc = msyn_emg_resample(x, n, fs, rate, dst);
        else if (!rc)
            memcpy(dst, x, sizeof(double) * (size_t)n);
        double scale;
        if (!rc && msyn_emg_normalise(dst, n_out, 0.0, &scale))
            rc = msyn_fail(err, len, MSYN_EINVAL, "extract: channel %d is zero throughout", c + 1);
    }
    free(x);
    if (!rc) {
        msyn_nmf_def nd = d->nmf;
        if (d->n_synergies > 0) {
            nd.n_synergies = d->n_synergies;
            rc = msyn_nmf(A, m, n_out, &nd, r, err, len);
        } else {
            double vaf_by_n[MSYN_NMF_MAX_K];
            int reached;
            rc = msyn_nmf_choose(A, m, n_out, &nd, d->vaf, m, r, vaf_by_n, &reached, err, len);
        }
    }
    free(A);
    if (!rc && rate_out)
        *rate_out = rate;
    return rc;
}
