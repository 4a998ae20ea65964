#include "resample.h"
#include "errors.h"

#include <stdlib.h>

int msyn_spline_init(const double *t, const double *y, int n, double *m2)
{
    if (n < 2)
        return MSYN_EINVAL;
    for (int i = 1; i < n; i++)
        if (!(t[i] > t[i - 1]))
            return MSYN_EINVAL;
    double *c = malloc(sizeof(double) * (size_t)n);
    if (!c)
        return MSYN_ENOMEM;
    // Tridiagonal system (Thomas algorithm), natural ends m2[0] = m2[n-1] = 0.
    m2[0] = 0, c[0] = 0;
    for (int i = 1; i < n - 1; i++) {
        double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
        double r = 6 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
        double b = 2 * (h0 + h1) - h0 * c[i - 1];
        c[i] = h1 / b;
        m2[i] = (r - h0 * m2[i - 1]) / b;
    }
    m2[n - 1] = 0;
    for (int i = n - 2; i > 0; i--)
        m2[i] -= c[i] * m2[i + 1];
    free(c);
    return 0;
}

double msyn_spline_eval(const double *t, const double *y, const double *m2, int n, double x,
                        double *dy)
{
    if (x < t[0] || x > t[n - 1]) {
        if (dy)
            *dy = 0;
        return x < t[0] ? y[0] : y[n - 1];
    }
    int lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (t[mid] > x)
            hi = mid;
        else
            lo = mid;
    }
    double h = t[hi] - t[lo], a = (t[hi] - x) / h, b = (x - t[lo]) / h;
    if (dy)
        *dy = (y[hi] - y[lo]) / h - (3 * a * a - 1) / 6 * h * m2[lo] + (3 * b * b - 1) / 6 * h * m2[hi];
    return a * y[lo] + b * y[hi] + ((a * a * a - a) * m2[lo] + (b * b * b - b) * m2[hi]) * h * h / 6;
}

int msyn_resample_cubic(const double *t, const double *y, int n_in, const double *t_out, int n_out,
                        double *y_out, double *dy_out)
{
    if (n_in < 2)
        return MSYN_EINVAL;
    double *m2 = malloc(sizeof(double) * (size_t)n_in);
    if (!m2)
        return MSYN_ENOMEM;
    int rc = msyn_spline_init(t, y, n_in, m2);
    for (int i = 0; !rc && i < n_out; i++)
        y_out[i] = msyn_spline_eval(t, y, m2, n_in, t_out[i], dy_out ? dy_out + i : NULL);
    free(m2);
    return rc;
}

double msyn_start_rate(const double *y, int stride, int n, double h, int window)
{
    int m = n < window ? n : window;
    if (m < 3)
        return (y[stride] - y[0]) / h;
    // normal equations of y ~ a + b x + c x^2 at x = 0, 1, ..., m-1 (x in samples)
    double S[5] = {0}, r[3] = {0};
    for (int i = 0; i < m; i++) {
        double p = 1.0, v = y[(size_t)i * (size_t)stride];
        for (int k = 0; k < 5; k++, p *= i) {
            S[k] += p;
            if (k < 3)
                r[k] += p * v;
        }
    }
    double A[3][4] = {{S[0], S[1], S[2], r[0]}, {S[1], S[2], S[3], r[1]}, {S[2], S[3], S[4], r[2]}};
    for (int c = 0; c < 3; c++) // Gaussian elimination; A is symmetric positive definite
        for (int i = 0; i < 3; i++)
            if (i != c) {
                double f = A[i][c] / A[c][c];
                for (int k = c; k < 4; k++)
                    A[i][k] -= f * A[c][k];
            }
    return A[1][3] / A[1][1] / h;
}
