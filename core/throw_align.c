#include "throw_align.h"
#include "errors.h"

#include <stdlib.h>

int msyn_segment_throws(const double *C, int n_ch, int n, const msyn_segment_def *d, int *start,
                        int *end, int max)
{
    if (n_ch < 1 || n < 2 || !(d->threshold > 0.0 && d->threshold < 1.0) || d->smooth < 1)
        return MSYN_EINVAL;
    double *s = malloc(sizeof(double) * (size_t)n), *m = malloc(sizeof(double) * (size_t)n);
    if (!s || !m) {
        free(s), free(m);
        return MSYN_ENOMEM;
    }
    for (int t = 0; t < n; t++) {
        s[t] = 0.0;
        for (int j = 0; j < n_ch; j++)
            s[t] += C[(size_t)j * (size_t)n + (size_t)t];
    }
    // centred moving average by a running sum
    double acc = 0.0, top = 0.0;
    int h = d->smooth / 2;
    for (int t = 0; t < n + h; t++) {
        if (t < n)
            acc += s[t];
        if (t - d->smooth >= 0)
            acc -= s[t - d->smooth];
        int c = t - h;
        if (c >= 0 && c < n) {
            int lo = t - d->smooth + 1 < 0 ? 0 : t - d->smooth + 1, hi = t < n ? t : n - 1;
            m[c] = acc / (hi - lo + 1);
            if (m[c] > top)
                top = m[c];
        }
    }
    free(s);
    // active stretches, short gaps bridged, short stretches dropped
    double thr = d->threshold * top;
    int k = 0, t = 0;
    int *a = malloc(sizeof(int) * (size_t)(n / 2 + 1)), *b = malloc(sizeof(int) * (size_t)(n / 2 + 1));
    if (!a || !b) {
        free(m), free(a), free(b);
        return MSYN_ENOMEM;
    }
    while (t < n) {
        while (t < n && !(m[t] > thr))
            t++;
        if (t == n)
            break;
        int t0 = t;
        while (t < n && m[t] > thr)
            t++;
        if (k > 0 && t0 - b[k - 1] < d->min_gap)
            b[k - 1] = t;
        else
            a[k] = t0, b[k] = t, k++;
    }
    free(m);
    int out = 0;
    for (int i = 0; i < k; i++) {
        if (b[i] - a[i] < d->min_length)
            continue;
        if (out == max) {
            out = MSYN_EINVAL;
            break;
        }
        start[out] = a[i], end[out] = b[i], out++;
    }
    // cut in the middle of each quiet gap; the ends take half a typical gap
    if (out > 0) {
        int gap = 0;
        for (int i = 1; i < out; i++)
            gap += start[i] - end[i - 1];
        gap = out > 1 ? gap / (out - 1) : 0;
        int *s0 = malloc(sizeof(int) * (size_t)out), *e0 = malloc(sizeof(int) * (size_t)out);
        if (!s0 || !e0) {
            free(s0), free(e0), free(a), free(b);
            return MSYN_ENOMEM;
        }
        for (int i = 0; i < out; i++)
            s0[i] = start[i], e0[i] = end[i];
        for (int i = 0; i < out; i++) {
            start[i] = i ? (e0[i - 1] + s0[i]) / 2 : (s0[i] - gap / 2 > 0 ? s0[i] - gap / 2 : 0);
            end[i] = i + 1 < out ? (e0[i] + s0[i + 1]) / 2 : (e0[i] + gap / 2 < n ? e0[i] + gap / 2 : n);
        }
        free(s0), free(e0);
    }
    free(a), free(b);
    return out;
}

int msyn_average_segments(const double *C, int n_ch, int n, const int *start, const int *end,
                          int n_seg, int m, double *out)
{
    if (n_seg < 1 || m < 2)
        return MSYN_EINVAL;
    for (int i = 0; i < m * n_ch; i++)
        out[i] = 0.0;
    for (int s = 0; s < n_seg; s++) {
        if (start[s] < 0 || end[s] > n || end[s] - start[s] < 2)
            return MSYN_EINVAL;
        double len = end[s] - 1 - start[s];
        for (int k = 0; k < m; k++) {
            double x = start[s] + len * k / (m - 1);
            int i = (int)x;
            if (i >= end[s] - 1)
                i = end[s] - 2;
            double w = x - i;
            for (int j = 0; j < n_ch; j++) {
                const double *row = C + (size_t)j * (size_t)n;
                out[k * n_ch + j] += ((1.0 - w) * row[i] + w * row[i + 1]) / n_seg;
            }
        }
    }
    return 0;
}
