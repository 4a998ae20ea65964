// libFuzzer: EMG CSV files as msyn extract loads them (a time_s table, evenly
// sampled) and the envelope chain on what loads: the envelope must be finite and >= 0.
#include "csv_table.h"
#include "emg.h"
#include "errors.h"
#include "fuzz.h"

#include <math.h>

// The sampling rate as msyn extract takes it: every step within 1% of the first.
static double rate(const msyn_table *t)
{
    int n = t->n_rows, w = t->n_cols;
    double first = t->data[(size_t)w] - t->data[0];
    for (int r = 2; r < n; r++) {
        double step = t->data[(size_t)r * (size_t)w] - t->data[(size_t)(r - 1) * (size_t)w];
        if (fabs(step - first) > 0.01 * first)
            return 0.0;
    }
    return (n - 1) / (t->data[(size_t)(n - 1) * (size_t)w] - t->data[0]);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *p = fuzz_file(0, ".csv", data, size);
    char err[512];
    msyn_table t;
    int rc = msyn_table_read(p, 0, &t, err, sizeof err);
    remove(p);
    if (rc)
        return 0;
    if (msyn_table_check_time(&t, p, 2, err, sizeof err) || t.n_cols < 2) {
        msyn_table_free(&t);
        return 0;
    }
    double fs = rate(&t);
    int n = t.n_rows;
    double *x = malloc(sizeof(double) * (size_t)n), *env = malloc(sizeof(double) * (size_t)n);
    FUZZ_CHECK(x && env);
    msyn_emg_def d = msyn_default_emg_def();
    for (int c = 1; c < t.n_cols && c <= 4; c++) {
        for (int r = 0; r < n; r++)
            x[r] = t.data[(size_t)r * (size_t)t.n_cols + (size_t)c];
        if (msyn_emg_envelope(&d, x, n, fs, env, err, sizeof err) == 0) {
            for (int r = 0; r < n; r++)
                FUZZ_CHECK(isfinite(env[r]) && env[r] >= 0.0);
            double scale;
            if (msyn_emg_normalise(env, n, 0.0, &scale) == 0)
                for (int r = 0; r < n; r++)
                    FUZZ_CHECK(env[r] >= 0.0 && env[r] <= 1.0);
        }
        if (fs > 0 && isfinite(fs)) {
            int m = msyn_emg_resample_count(n, fs, 100.0);
            if (m > 0 && m <= 4 * n + 16) {
                double *y = malloc(sizeof(double) * (size_t)m);
                FUZZ_CHECK(y && msyn_emg_resample(x, n, fs, 100.0, y) == 0);
                free(y);
            }
        }
    }
    free(x);
    free(env);
    msyn_table_free(&t);
    return 0;
}
