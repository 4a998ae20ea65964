// Synergy-extraction figures: NMF of a 10 x 33 000 envelope matrix (22 throws of
// 1.5 s at 1 kHz, the paper's setting) with N = 5, and the EMG chain on 10 raw
// channels of 33 000 samples. OpenBLAS runs on one thread so the figure is one core's.
#include "bench.h"
#include "emg.h"
#include "nmf.h"

#include <cblas.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

enum { M = 10, K = 5, THROWS = 22, PER_THROW = 1500, N = THROWS * PER_THROW };

typedef struct data {
    double *A;   // M x N envelopes
    double *raw; // M x N raw EMG
    double *tmp; // one channel
} data;

static uint64_t next(uint64_t *s)
{
    *s ^= *s << 13, *s ^= *s >> 7, *s ^= *s << 17;
    return *s;
}

static double uni(uint64_t *s) { return (double)(next(s) >> 11) * 0x1.0p-53; }

// Planted W and throw-shaped C with throw-to-throw jitter, plus 2% noise; raw EMG is
// Gaussian-ish noise whose amplitude follows the same envelopes.
static void make(data *d)
{
    uint64_t s = 20151116;
    double W[M * K];
    for (int i = 0; i < M * K; i++)
        W[i] = uni(&s) < 0.3 ? 0.0 : uni(&s);
    for (int t = 0; t < N; t++) {
        int throw_ = t / PER_THROW;
        double ph = (double)(t % PER_THROW) / PER_THROW, c[K];
        for (int j = 0; j < K; j++) {
            double centre = 0.15 + 0.17 * j + 0.02 * sin(throw_ + j), width = 0.06;
            c[j] = (0.7 + 0.3 * sin(1.7 * throw_ + j)) * exp(-0.5 * pow((ph - centre) / width, 2));
        }
        for (int i = 0; i < M; i++) {
            double a = 0.0;
            for (int j = 0; j < K; j++)
                a += W[i * K + j] * c[j];
            d->A[(size_t)i * N + (size_t)t] = a + 0.02 * uni(&s);
            double g = uni(&s) + uni(&s) + uni(&s) - 1.5;
            d->raw[(size_t)i * N + (size_t)t] = 1e-4 * (0.05 + a) * g;
        }
    }
}

static double nmf_run(void *arg)
{
    data *d = arg;
    msyn_nmf_def def = msyn_default_nmf_def(); // N = 5, seed 1, tol 1e-6, 5 starts
    msyn_nmf_result r;
    char err[256];
    double t0 = bench_now();
    int rc = msyn_nmf(d->A, M, N, &def, &r, err, sizeof err);
    double dt = bench_now() - t0;
    if (rc)
        fprintf(stderr, "bench nmf: %s\n", err);
    msyn_nmf_free(&r);
    return rc ? NAN : dt;
}

static double chain_run(void *arg)
{
    data *d = arg;
    msyn_emg_def def = msyn_default_emg_def();
    char err[256];
    double t0 = bench_now();
    for (int i = 0; i < M; i++) {
        if (msyn_emg_envelope(&def, d->raw + (size_t)i * N, N, 1000.0, d->tmp, err, sizeof err)) {
            fprintf(stderr, "bench emg: %s\n", err);
            return NAN;
        }
        msyn_emg_normalise(d->tmp, N, 0.0, NULL);
    }
    return bench_now() - t0;
}

void bench_synergy(void)
{
    openblas_set_num_threads(1);
    data d = {malloc(sizeof(double) * M * N), malloc(sizeof(double) * M * N),
              malloc(sizeof(double) * N)};
    if (!d.A || !d.raw || !d.tmp) {
        fprintf(stderr, "bench synergy: out of memory\n");
        free(d.A), free(d.raw), free(d.tmp);
        return;
    }
    make(&d);
    bench_report("nmf_seconds", bench_median(nmf_run, &d, 5), "s", "<= 1 s (10 x 33000, N = 5)");
    bench_report("emg_chain_seconds", bench_median(chain_run, &d, 5), "s", "10 ch x 33000 samples");
    free(d.A), free(d.raw), free(d.tmp);
}
