#include "emg.h"
#include "errors.h"

#include <complex.h>
#include <lapacke.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

// glibc defines CMPLX only for GCC >= 4.7 by version number, which clang does not claim.
#if !defined(CMPLX) && defined(__clang__)
#define CMPLX(x, y) __builtin_complex((double)(x), (double)(y))
#endif

// The design follows scipy.signal.iirfilter step by step (buttap, prewarp,
// lp2{lp,hp,bp}_zpk, bilinear_zpk, zpk2tf) so that the coefficients agree to
// rounding with the fixtures made by scipy; the same roots in the same order
// go through the same polynomial expansion.

// Complex division as numpy does it (Smith's method), not C's __divdc3.
static double complex cdiv(double complex a, double complex b)
{
    double ar = creal(a), ai = cimag(a), br = creal(b), bi = cimag(b);
    if (fabs(br) >= fabs(bi)) {
        double rat = bi / br, scl = 1.0 / (br + bi * rat);
        return CMPLX((ar + ai * rat) * scl, (ai - ar * rat) * scl);
    }
    double rat = br / bi, scl = 1.0 / (bi + br * rat);
    return CMPLX((ar * rat + ai) * scl, (ai * rat - ar) * scl);
}

// poly(): coefficients of prod (x - r_i), highest power first, as numpy.poly.
// numpy convolves through a complex dot product that sums the real and the
// imaginary cross terms separately (re = sum ar*br - sum ai*bi); doing the
// same keeps the last bit of the 8th-order band-pass denominators identical.
static void poly(const double complex *r, int n, double complex *c)
{
    double complex t[MSYN_IIR_MAX_ORDER + 1];
    c[0] = 1.0;
    for (int i = 0; i < n; i++) {
        double nr = -creal(r[i]), ni = -cimag(r[i]);
        for (int j = 0; j <= i + 1; j++) {
            double rr = 0, ii = 0, ri = 0, ir = 0;
            if (j <= i) { // c[j] * 1
                rr += creal(c[j]);
                ii += cimag(c[j]) * 0.0;
                ri += creal(c[j]) * 0.0;
                ir += cimag(c[j]);
            }
            if (j >= 1) { // c[j-1] * (-r)
                rr += creal(c[j - 1]) * nr;
                ii += cimag(c[j - 1]) * ni;
                ri += creal(c[j - 1]) * ni;
                ir += cimag(c[j - 1]) * nr;
            }
            t[j] = CMPLX(rr - ii, ri + ir);
        }
        for (int j = 0; j <= i + 1; j++)
            c[j] = t[j];
    }
}

int msyn_butter(int order, int type, double f1, double f2, double fs, msyn_iir *f, char *err,
                size_t n)
{
    memset(f, 0, sizeof *f);
    int band = type == MSYN_BUTTER_BANDPASS;
    if (type < MSYN_BUTTER_LOWPASS || type > MSYN_BUTTER_BANDPASS)
        return msyn_fail(err, n, MSYN_EINVAL, "butter: unknown filter type %d", type);
    if (order < 1 || (band ? 2 * order : order) > MSYN_IIR_MAX_ORDER)
        return msyn_fail(err, n, MSYN_EINVAL, "butter: order %d out of [1, %d]", order,
                         band ? MSYN_IIR_MAX_ORDER / 2 : MSYN_IIR_MAX_ORDER);
    if (!(fs > 0) || !isfinite(fs))
        return msyn_fail(err, n, MSYN_EINVAL, "butter: sampling rate %g must be > 0", fs);
    double nyq = fs / 2;
    if (!(f1 > 0 && f1 < nyq) || (band && !(f2 > f1 && f2 < nyq)))
        return msyn_fail(err, n, MSYN_EINVAL,
                         "butter: cut-off %g%s%g Hz must lie in (0, %g) Hz (Nyquist) and increase",
                         f1, band ? "-" : "", band ? f2 : 0.0, nyq);

    // Analog prototype: poles on the unit circle in the left half-plane.
    double complex p[MSYN_IIR_MAX_ORDER], z[MSYN_IIR_MAX_ORDER];
    int np = order, nz = 0;
    for (int i = 0; i < order; i++)
    {
        // numpy divides by 2N through a reciprocal (complex / real goes through Smith).
        double th = M_PI * (double)(-order + 1 + 2 * i) * (1.0 / (2.0 * order));
        p[i] = CMPLX(-cos(th), -sin(th));
    }
    double k = 1.0;

    // Prewarp with fs = 2 after normalising to Nyquist, as iirfilter does.
    double w1 = 2.0 * 2.0 * tan(M_PI * (2.0 * f1 / fs) / 2.0);
    double w2 = band ? 2.0 * 2.0 * tan(M_PI * (2.0 * f2 / fs) / 2.0) : 0.0;
    if (type == MSYN_BUTTER_LOWPASS) {
        for (int i = 0; i < np; i++)
            p[i] *= w1;
        k *= pow(w1, np - nz);
    } else if (type == MSYN_BUTTER_HIGHPASS) {
        double complex pz = 1.0, pp = 1.0;
        for (int i = 0; i < np; i++)
            pp *= -p[i];
        for (int i = 0; i < np; i++)
            p[i] = cdiv(w1, p[i]);
        for (int i = nz; i < np; i++)
            z[i] = 0.0;
        k *= creal(cdiv(pz, pp));
        nz = np;
    } else {
        double bw = w2 - w1, wo = sqrt(w1 * w2);
        double complex pb[MSYN_IIR_MAX_ORDER];
        for (int i = 0; i < np; i++) {
            double complex pl = p[i] * bw / 2.0, s = csqrt(pl * pl - wo * wo);
            pb[i] = pl + s;
            pb[i + np] = pl - s;
        }
        for (int i = 0; i < np; i++)
            z[i] = 0.0;
        k *= pow(bw, np - nz);
        nz = np;
        np *= 2;
        memcpy(p, pb, sizeof(double complex) * (size_t)np);
    }

    // Bilinear transform at fs = 2; zeros at infinity map to z = -1.
    const double fs2 = 4.0;
    double complex num = 1.0, den = 1.0;
    for (int i = 0; i < nz; i++)
        num *= fs2 - z[i];
    for (int i = 0; i < np; i++)
        den *= fs2 - p[i];
    for (int i = 0; i < nz; i++)
        z[i] = cdiv(fs2 + z[i], fs2 - z[i]);
    for (int i = 0; i < np; i++)
        p[i] = cdiv(fs2 + p[i], fs2 - p[i]);
    for (int i = nz; i < np; i++)
        z[i] = -1.0;
    k *= creal(cdiv(num, den));

    double complex cb[MSYN_IIR_MAX_ORDER + 1], ca[MSYN_IIR_MAX_ORDER + 1];
    poly(z, np, cb);
    poly(p, np, ca);
    f->order = np;
    for (int i = 0; i <= np; i++) {
        f->b[i] = k * creal(cb[i]);
        f->a[i] = creal(ca[i]);
    }
    return 0;
}

int msyn_lfilter_zi(const msyn_iir *f, double *zi)
{
    int m = f->order;
    if (m < 1)
        return 0;
    // (I - companion(a)^T) zi = b[1:] - a[1:] b[0]; companion's first row is -a[1:].
    double M[MSYN_IIR_MAX_ORDER * MSYN_IIR_MAX_ORDER];
    lapack_int piv[MSYN_IIR_MAX_ORDER];
    for (int r = 0; r < m; r++)
        for (int c = 0; c < m; c++) {
            double comp_t = c == 0 ? -f->a[r + 1] : (r == c - 1 ? 1.0 : 0.0); // companion^T[r][c]
            M[r * m + c] = (r == c ? 1.0 : 0.0) - comp_t;
        }
    for (int r = 0; r < m; r++)
        zi[r] = f->b[r + 1] - f->a[r + 1] * f->b[0];
    return LAPACKE_dgesv(LAPACK_ROW_MAJOR, m, 1, M, m, piv, zi, 1) == 0 ? 0 : MSYN_EINVAL;
}

void msyn_lfilter(const msyn_iir *f, const double *x, int n, double *y, double *z)
{
    int m = f->order;
    const double *b = f->b, *a = f->a;
    for (int i = 0; i < n; i++) {
        double xi = x[i], yi = z[0] + b[0] * xi;
        for (int j = 0; j + 1 < m; j++)
            z[j] = z[j + 1] + xi * b[j + 1] - yi * a[j + 1];
        z[m - 1] = xi * b[m] - yi * a[m];
        y[i] = yi;
    }
}

int msyn_filtfilt_padlen(const msyn_iir *f)
{
    return 3 * (f->order + 1);
}

int msyn_filtfilt(const msyn_iir *f, const double *x, int n, double *y, char *err, size_t en)
{
    int pad = msyn_filtfilt_padlen(f), m = f->order;
    if (m < 1)
        return msyn_fail(err, en, MSYN_EINVAL, "filtfilt: filter has order 0");
    if (n <= pad)
        return msyn_fail(err, en, MSYN_EINVAL,
                         "filtfilt: %d samples, more than %d (the padding) needed", n, pad);
    int len = n + 2 * pad;
    double *e = malloc(sizeof(double) * (size_t)len);
    if (!e)
        return msyn_fail(err, en, MSYN_ENOMEM, "filtfilt: out of memory");
    // Odd extension: reflect about the end points so the padding continues the slope.
    for (int i = 0; i < pad; i++) {
        e[i] = 2.0 * x[0] - x[pad - i];
        e[pad + n + i] = 2.0 * x[n - 1] - x[n - 2 - i];
    }
    memcpy(e + pad, x, sizeof(double) * (size_t)n);
    double zi[MSYN_IIR_MAX_ORDER], z[MSYN_IIR_MAX_ORDER];
    if (msyn_lfilter_zi(f, zi)) {
        free(e);
        return msyn_fail(err, en, MSYN_EINVAL, "filtfilt: singular steady-state system");
    }
    // Start each pass in the steady state of its first sample: no start-up transient.
    for (int j = 0; j < m; j++)
        z[j] = zi[j] * e[0];
    msyn_lfilter(f, e, len, e, z);
    for (int i = 0, j = len - 1; i < j; i++, j--) {
        double t = e[i];
        e[i] = e[j], e[j] = t;
    }
    for (int j = 0; j < m; j++)
        z[j] = zi[j] * e[0];
    msyn_lfilter(f, e, len, e, z);
    for (int i = 0; i < n; i++)
        y[i] = e[len - 1 - pad - i];
    free(e);
    return 0;
}

msyn_emg_def msyn_default_emg_def(void)
{
    return (msyn_emg_def){.band_low_hz = 10.0,
                          .band_high_hz = 450.0,
                          .band_order = 4,
                          .envelope_hz = 6.0,
                          .envelope_order = 4};
}

void msyn_rectify(double *x, int n)
{
    for (int i = 0; i < n; i++)
        x[i] = fabs(x[i]);
}

int msyn_emg_envelope(const msyn_emg_def *d, const double *x, int n, double fs, double *env,
                      char *err, size_t en)
{
    if (!(fs >= 1000.0))
        return msyn_fail(err, en, MSYN_EINVAL,
                         "EMG sampled at %g Hz; the 10-450 Hz band-pass needs at least 1000 Hz", fs);
    msyn_iir bp, lp;
    int rc = msyn_butter(d->band_order, MSYN_BUTTER_BANDPASS, d->band_low_hz, d->band_high_hz, fs,
                         &bp, err, en);
    if (!rc)
        rc = msyn_butter(d->envelope_order, MSYN_BUTTER_LOWPASS, d->envelope_hz, 0.0, fs, &lp, err,
                         en);
    if (!rc)
        rc = msyn_filtfilt(&bp, x, n, env, err, en);
    if (rc)
        return rc;
    msyn_rectify(env, n);
    if ((rc = msyn_filtfilt(&lp, env, n, env, err, en)))
        return rc;
    // The low-pass rings slightly below zero after quiet stretches; an envelope is >= 0.
    for (int i = 0; i < n; i++) {
        if (!isfinite(env[i])) // finite input near DBL_MAX can overflow in the filters
            return msyn_fail(err, en, MSYN_EINVAL,
                             "the envelope overflows at sample %d (amplitudes too large)", i + 1);
        if (env[i] < 0.0)
            env[i] = 0.0;
    }
    return 0;
}

int msyn_emg_normalise(double *x, int n, double mvc, double *scale)
{
    double s = mvc;
    if (!(mvc > 0)) {
        s = 0.0;
        for (int i = 0; i < n; i++)
            s = fmax(s, x[i]);
    }
    if (scale)
        *scale = s;
    if (!(s > 0) || !isfinite(s))
        return MSYN_EINVAL;
    for (int i = 0; i < n; i++)
        x[i] /= s;
    return 0;
}

int msyn_emg_resample_count(int n, double fs_in, double fs_out)
{
    if (n < 1 || !(fs_in > 0) || !(fs_out > 0))
        return 0;
    // A hair of slack so exact ratios (2000 -> 100 Hz) keep their last sample.
    double m = floor((n - 1) * (fs_out / fs_in) + 1e-9) + 1;
    return m < INT_MAX ? (int)m : 0; // 0 also for a count an int cannot hold (or NaN)
}

int msyn_emg_resample(const double *x, int n, double fs_in, double fs_out, double *y)
{
    int m = msyn_emg_resample_count(n, fs_in, fs_out);
    if (m < 1)
        return MSYN_EINVAL;
    for (int j = 0; j < m; j++) {
        double pos = j * (fs_in / fs_out);
        int i = (int)floor(pos);
        if (i >= n - 1) {
            y[j] = x[n - 1];
            continue;
        }
        double w = pos - i;
        y[j] = (1.0 - w) * x[i] + w * x[i + 1];
    }
    return 0;
}

void msyn_emg_concat(const double *const *trials, const int *n_t, int n_trials, int m, double *out)
{
    size_t total = 0, off = 0;
    for (int t = 0; t < n_trials; t++)
        total += (size_t)n_t[t];
    for (int t = 0; t < n_trials; t++) {
        for (int r = 0; r < m; r++)
            memcpy(out + (size_t)r * total + off, trials[t] + (size_t)r * (size_t)n_t[t],
                   sizeof(double) * (size_t)n_t[t]);
        off += (size_t)n_t[t];
    }
}
