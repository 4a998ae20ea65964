// EMG processing: Butterworth coefficients and zero-phase outputs against
// scipy fixtures (tests/fixtures/make_emg_scipy.py), steady-state initial
// conditions, rectification, normalisation, resampling, concatenation.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv_table.h"
#include "emg.h"
#include "errors.h"

#define FIX "tests/fixtures/"

// Largest |got - want| over the largest |want|: per-sample ratios blow up at zero crossings.
static double rel_err(const double *got, const double *want, int n, int stride)
{
    double e = 0.0, s = 0.0;
    for (int i = 0; i < n; i++) {
        e = fmax(e, fabs(got[i] - want[(size_t)i * (size_t)stride]));
        s = fmax(s, fabs(want[(size_t)i * (size_t)stride]));
    }
    return e / s;
}

static double worst_fixture_err; // printed at the end for the report

static void coefficients_match_scipy(void **s)
{
    (void)s;
    msyn_table t;
    char err[512];
    assert_int_equal(msyn_table_read(FIX "emg_scipy_coef.csv", 1, &t, err, sizeof err), 0);
    const double rates[] = {1000.0, 2000.0};
    for (int r = 0; r < 2; r++) {
        msyn_iir f[3];
        assert_int_equal(msyn_butter(4, MSYN_BUTTER_BANDPASS, 10, 450, rates[r], &f[0], err, sizeof err), 0);
        assert_int_equal(msyn_butter(4, MSYN_BUTTER_LOWPASS, 6, 0, rates[r], &f[1], err, sizeof err), 0);
        assert_int_equal(msyn_butter(2, MSYN_BUTTER_HIGHPASS, 20, 0, rates[r], &f[2], err, sizeof err), 0);
        const char *names[] = {"bp", "lp", "hp"};
        for (int k = 0; k < 3; k++) {
            char bn[64], an[64];
            snprintf(bn, sizeof bn, "%s_fs%d_b", names[k], (int)rates[r]);
            snprintf(an, sizeof an, "%s_fs%d_a", names[k], (int)rates[r]);
            int rb = -1, ra = -1;
            for (int i = 0; i < t.n_rows; i++) {
                if (!strcmp(t.row_label[i], bn))
                    rb = i;
                if (!strcmp(t.row_label[i], an))
                    ra = i;
            }
            assert_true(rb >= 0 && ra >= 0);
            const double *b = t.data + (size_t)rb * (size_t)t.n_cols, *a = t.data + (size_t)ra * (size_t)t.n_cols;
            assert_int_equal(f[k].order, k == 0 ? 8 : k == 1 ? 4 : 2);
            double eb = rel_err(f[k].b, b, f[k].order + 1, 1), ea = rel_err(f[k].a, a, f[k].order + 1, 1);
            assert_true(eb < 1e-12);
            assert_true(ea < 1e-12);
            for (int i = f[k].order + 1; i < t.n_cols; i++)
                assert_true(b[i] == 0.0 && a[i] == 0.0);
        }
    }
    msyn_table_free(&t);
}

static void filtfilt_matches_scipy(void **s)
{
    (void)s;
    const char *files[] = {FIX "emg_scipy_fs1000.csv", FIX "emg_scipy_fs2000.csv"};
    const double rates[] = {1000.0, 2000.0};
    for (int r = 0; r < 2; r++) {
        msyn_table t;
        char err[512];
        assert_int_equal(msyn_table_read(files[r], 0, &t, err, sizeof err), 0);
        int n = t.n_rows, w = t.n_cols;
        assert_int_equal(w, 5);
        double *x = malloc(sizeof(double) * (size_t)n), *y = malloc(sizeof(double) * (size_t)n);
        assert_non_null(x);
        assert_non_null(y);
        for (int i = 0; i < n; i++)
            x[i] = t.data[(size_t)i * (size_t)w + 1];
        msyn_iir bp, lp, hp;
        assert_int_equal(msyn_butter(4, MSYN_BUTTER_BANDPASS, 10, 450, rates[r], &bp, err, sizeof err), 0);
        assert_int_equal(msyn_butter(4, MSYN_BUTTER_LOWPASS, 6, 0, rates[r], &lp, err, sizeof err), 0);
        assert_int_equal(msyn_butter(2, MSYN_BUTTER_HIGHPASS, 20, 0, rates[r], &hp, err, sizeof err), 0);

        assert_int_equal(msyn_filtfilt(&bp, x, n, y, err, sizeof err), 0);
        double e1 = rel_err(y, t.data + 2, n, w);
        msyn_rectify(y, n);
        assert_int_equal(msyn_filtfilt(&lp, y, n, y, err, sizeof err), 0); // in place
        double e2 = rel_err(y, t.data + 3, n, w);
        assert_int_equal(msyn_filtfilt(&hp, x, n, y, err, sizeof err), 0);
        double e3 = rel_err(y, t.data + 4, n, w);
        printf("fs %g Hz: max relative error band-pass %.2e, envelope %.2e, high-pass %.2e\n",
               rates[r], e1, e2, e3);
        worst_fixture_err = fmax(worst_fixture_err, fmax(e1, fmax(e2, e3)));
        assert_true(e1 < 1e-9);
        assert_true(e2 < 1e-9);
        assert_true(e3 < 1e-9);

        // The library chain is the same thing plus clipping at zero.
        msyn_emg_def d = msyn_default_emg_def();
        assert_int_equal(msyn_emg_envelope(&d, x, n, rates[r], y, err, sizeof err), 0);
        for (int i = 0; i < n; i++) {
            double want = fmax(t.data[(size_t)i * (size_t)w + 3], 0.0);
            assert_true(y[i] >= 0.0);
            assert_true(fabs(y[i] - want) <= 1e-9 * 1e-3);
        }
        free(x);
        free(y);
        msyn_table_free(&t);
    }
    printf("worst fixture relative error %.2e (limit 1e-9)\n", worst_fixture_err);
}

static void steady_state_and_constants(void **s)
{
    (void)s;
    char err[256];
    msyn_iir f;
    assert_int_equal(msyn_butter(3, MSYN_BUTTER_LOWPASS, 50, 0, 1000, &f, err, sizeof err), 0);
    // A unit step started in zi stays at the DC gain (1 for a low-pass).
    double zi[MSYN_IIR_MAX_ORDER], x[200], y[200];
    assert_int_equal(msyn_lfilter_zi(&f, zi), 0);
    for (int i = 0; i < 200; i++)
        x[i] = 1.0;
    msyn_lfilter(&f, x, 200, y, zi);
    for (int i = 0; i < 200; i++)
        assert_true(fabs(y[i] - 1.0) < 1e-12);
    // filtfilt keeps a constant exactly (both passes start in steady state).
    for (int i = 0; i < 200; i++)
        x[i] = 0.5;
    assert_int_equal(msyn_filtfilt(&f, x, 200, y, err, sizeof err), 0);
    for (int i = 0; i < 200; i++)
        assert_true(fabs(y[i] - x[i]) < 1e-9);
    // a band-pass removes a constant entirely
    assert_int_equal(msyn_butter(2, MSYN_BUTTER_BANDPASS, 10, 450, 1000, &f, err, sizeof err), 0);
    for (int i = 0; i < 200; i++)
        x[i] = 3.0;
    assert_int_equal(msyn_filtfilt(&f, x, 200, y, err, sizeof err), 0);
    for (int i = 0; i < 200; i++)
        assert_true(fabs(y[i]) < 1e-9);
}

static void bad_arguments(void **s)
{
    (void)s;
    char err[256];
    msyn_iir f;
    assert_int_equal(msyn_butter(0, MSYN_BUTTER_LOWPASS, 6, 0, 1000, &f, err, sizeof err), MSYN_EINVAL);
    assert_int_equal(msyn_butter(9, MSYN_BUTTER_BANDPASS, 10, 450, 1000, &f, err, sizeof err), MSYN_EINVAL);
    assert_int_equal(msyn_butter(4, MSYN_BUTTER_BANDPASS, 10, 450, 800, &f, err, sizeof err), MSYN_EINVAL);
    assert_non_null(strstr(err, "Nyquist"));
    assert_int_equal(msyn_butter(4, MSYN_BUTTER_BANDPASS, 450, 10, 2000, &f, err, sizeof err), MSYN_EINVAL);
    assert_int_equal(msyn_butter(4, 7, 6, 0, 1000, &f, err, sizeof err), MSYN_EINVAL);
    assert_int_equal(msyn_butter(4, MSYN_BUTTER_LOWPASS, NAN, 0, 1000, &f, err, sizeof err), MSYN_EINVAL);
    double x[64] = {0}, y[64];
    assert_int_equal(msyn_butter(4, MSYN_BUTTER_BANDPASS, 10, 450, 1000, &f, err, sizeof err), 0);
    assert_int_equal(msyn_filtfilt_padlen(&f), 27);
    assert_int_equal(msyn_filtfilt(&f, x, 27, y, err, sizeof err), MSYN_EINVAL);
    assert_int_equal(msyn_filtfilt(&f, x, 28, y, err, sizeof err), 0);
    msyn_emg_def d = msyn_default_emg_def();
    assert_int_equal(msyn_emg_envelope(&d, x, 64, 500.0, y, err, sizeof err), MSYN_EINVAL);
    assert_non_null(strstr(err, "1000 Hz"));
    // finite but huge amplitudes overflow the filters: refused, not a NaN envelope
    for (int i = 0; i < 64; i++)
        x[i] = i % 2 ? 1e308 : -1e308;
    assert_int_equal(msyn_emg_envelope(&d, x, 64, 2000.0, y, err, sizeof err), MSYN_EINVAL);
    assert_non_null(strstr(err, "envelope overflows"));
}

static void normalise_resample_concat(void **s)
{
    (void)s;
    double x[5] = {0.0, 1.0, 4.0, 2.0, 0.5}, sc;
    assert_int_equal(msyn_emg_normalise(x, 5, 0.0, &sc), 0);
    assert_true(sc == 4.0 && x[2] == 1.0 && x[1] == 0.25);
    assert_int_equal(msyn_emg_normalise(x, 5, 2.0, &sc), 0);
    assert_true(sc == 2.0 && x[2] == 0.5);
    double z[3] = {0, 0, 0};
    assert_int_equal(msyn_emg_normalise(z, 3, 0.0, &sc), MSYN_EINVAL);

    // 2000 Hz -> 100 Hz: 2001 samples span 1 s, so 101 samples.
    enum { N = 2001 };
    static double r[N], o[N];
    for (int i = 0; i < N; i++)
        r[i] = 3.0 + 2.0 * i / 2000.0; // linear: interpolation is exact
    assert_int_equal(msyn_emg_resample_count(N, 2000, 100), 101);
    assert_int_equal(msyn_emg_resample(r, N, 2000, 100, o), 0);
    for (int j = 0; j < 101; j++)
        assert_true(fabs(o[j] - (3.0 + 2.0 * j / 100.0)) < 1e-12);
    // found by fuzzing: a near-zero input rate once overflowed the int count (UB)
    assert_int_equal(msyn_emg_resample_count(3, 1e-110, 100), 0);
    assert_int_equal(msyn_emg_resample(r, 3, 1e-110, 100, o), MSYN_EINVAL);
    // upsampling 1000 -> 1500 Hz
    assert_int_equal(msyn_emg_resample_count(3, 1000, 1500), 4);
    assert_int_equal(msyn_emg_resample(r, 3, 1000, 1500, o), 0);
    assert_true(fabs(o[3] - r[2]) < 1e-12 && fabs(o[1] - (r[0] + (r[1] - r[0]) * 2.0 / 3.0)) < 1e-12);

    // two trials of 2 channels, 3 and 2 samples
    const double t1[] = {1, 2, 3, 10, 20, 30}, t2[] = {4, 5, 40, 50};
    const double *tr[] = {t1, t2};
    const int nt[] = {3, 2};
    double out[10];
    msyn_emg_concat(tr, nt, 2, 2, out);
    const double want[] = {1, 2, 3, 4, 5, 10, 20, 30, 40, 50};
    for (int i = 0; i < 10; i++)
        assert_true(out[i] == want[i]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(coefficients_match_scipy), cmocka_unit_test(filtfilt_matches_scipy),
        cmocka_unit_test(steady_state_and_constants), cmocka_unit_test(bad_arguments),
        cmocka_unit_test(normalise_resample_concat),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
