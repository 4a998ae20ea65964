#include "motion_window.h"
#include "errors.h"

#include <math.h>
#include <stdlib.h>

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

// The median speed of frame f over the markers seen at f - 1 and f + 1, or NaN.
static double frame_speed(const double *const *xyz, int n_markers, int f, double rate, double *v)
{
    int k = 0;
    for (int m = 0; m < n_markers; m++) {
        const double *a = xyz[m] + 3 * (f - 1), *b = xyz[m] + 3 * (f + 1);
        double d = hypot(hypot(b[0] - a[0], b[1] - a[1]), b[2] - a[2]);
        if (isfinite(d))
            v[k++] = d * rate / 2;
    }
    if (!k)
        return NAN;
    qsort(v, (size_t)k, sizeof *v, cmp);
    return k % 2 ? v[k / 2] : 0.5 * (v[k / 2 - 1] + v[k / 2]);
}

int msyn_motion_window(const double *const *xyz, int n_markers, int n_frames, double rate,
                       double speed_threshold, double bridge_s, double *t_on, double *t_off,
                       char *err, size_t n)
{
    if (n_frames < 3 || n_markers < 1)
        return msyn_fail(err, n, MSYN_EINVAL, "motion window: %d frames of %d markers (at least "
                         "3 frames of 1 marker)", n_frames, n_markers);
    if (!(rate > 0) || !(speed_threshold > 0) || !(bridge_s >= 0) || !isfinite(rate))
        return msyn_fail(err, n, MSYN_EINVAL, "motion window: rate %g, threshold %g and bridge "
                         "%g s must be > 0 (the bridge >= 0)", rate, speed_threshold, bridge_s);
    double *v = malloc(sizeof *v * (size_t)n_markers);
    char *moving = calloc((size_t)n_frames, 1);
    if (!v || !moving) {
        free(v), free(moving);
        return msyn_fail(err, n, MSYN_ENOMEM, "motion window: out of memory");
    }
    int seen = 0;
    for (int f = 1; f + 1 < n_frames; f++) {
        double s = frame_speed(xyz, n_markers, f, rate, v);
        seen += isfinite(s);
        moving[f] = s > speed_threshold;
    }
    free(v);
    // bridge still spells of up to bridge frames between moving ones
    int bridge = (int)floor(bridge_s * rate + 1e-9), last = -1;
    for (int f = 0; f < n_frames; f++)
        if (moving[f]) {
            if (last >= 0 && f - last - 1 <= bridge)
                for (int g = last + 1; g < f; g++)
                    moving[g] = 1;
            last = f;
        }
    int best = -1, best_len = 0;
    for (int f = 0; f < n_frames;) {
        int g = f;
        while (g < n_frames && moving[g])
            g++;
        if (g - f > best_len)
            best = f, best_len = g - f;
        f = g > f ? g : f + 1;
    }
    free(moving);
    if (!seen)
        return msyn_fail(err, n, MSYN_EINVAL, "motion window: no marker is seen in two frames "
                         "one apart");
    if (best < 0)
        return msyn_fail(err, n, MSYN_EINVAL, "motion window: no frame moves faster than %g per s",
                         speed_threshold);
    *t_on = best / rate;
    *t_off = (best + best_len) / rate;
    return 0;
}
