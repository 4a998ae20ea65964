#include "metrics.h"

#include <math.h>

double msyn_r2(const double *ref, int rs, const double *y, int ys, int n)
{
    double mean = 0.0;
    for (int i = 0; i < n; i++)
        mean += ref[i * rs];
    mean /= n;
    double ss_res = 0.0, ss_tot = 0.0;
    for (int i = 0; i < n; i++) {
        double r = ref[i * rs] - y[i * ys], d = ref[i * rs] - mean;
        ss_res += r * r;
        ss_tot += d * d;
    }
    return ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : NAN;
}

double msyn_rmse(const double *ref, int rs, const double *y, int ys, int n)
{
    double ss = 0.0;
    for (int i = 0; i < n; i++) {
        double r = ref[i * rs] - y[i * ys];
        ss += r * r;
    }
    return n > 0 ? sqrt(ss / n) : NAN;
}

double msyn_variance(const double *x, int xs, int n)
{
    if (n < 1)
        return NAN;
    double mean = 0.0, v = 0.0;
    for (int i = 0; i < n; i++)
        mean += x[i * xs] / n;
    for (int i = 0; i < n; i++)
        v += (x[i * xs] - mean) * (x[i * xs] - mean) / n;
    return v;
}

double msyn_correlation(const double *x, int xs, const double *y, int ys, int n)
{
    double mx = 0.0, my = 0.0;
    for (int i = 0; i < n; i++)
        mx += x[i * xs], my += y[i * ys];
    mx /= n, my /= n;
    double sxy = 0.0, sxx = 0.0, syy = 0.0;
    for (int i = 0; i < n; i++) {
        double a = x[i * xs] - mx, b = y[i * ys] - my;
        sxy += a * b, sxx += a * a, syy += b * b;
    }
    return sxx > 0.0 && syy > 0.0 ? sxy / sqrt(sxx * syy) : NAN;
}
