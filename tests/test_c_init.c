// EMG -> synergies -> C_init (core/c_init.h): given synergies stretched onto
// the target at hand-computed points and their model rows picked; the bundled
// twin's raw EMG gives its 22 throws and the model muscles' channel rows of W,
// or, time-aligned, C(t) itself at given times; bad arguments named.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "c_init.h"
#include "csv_table.h"
#include "errors.h"
#include "synergy_extract.h"

// W 3 x 2, C(t) at t = 0, 1, 2 s onto 5 target samples: t = 0, 0.5, 1, 1.5, 2.
static void given_set_stretched(void **state)
{
    (void)state;
    const char *names[3] = {"a", "b", "c"};
    msyn_synergy_set s;
    assert_int_equal(msyn_synergy_set_init(&s, 3, 2, 3, names), 0);
    const double W[6] = {1, 2, 3, 4, 5, 6}, t[3] = {0, 1, 2}, C[6] = {0, 2, 4, 1, 1, 3};
    memcpy(s.W, W, sizeof W), memcpy(s.time, t, sizeof t), memcpy(s.C, C, sizeof C);
    int rows[2] = {2, 0};
    msyn_c_init ci;
    char err[256];
    assert_int_equal(msyn_c_init_from_set(&s, rows, 2, 5, &ci, err, sizeof err), 0);
    assert_int_equal(ci.n_synergies, 2);
    const double c0[5] = {0, 1, 2, 3, 4}, c1[5] = {1, 1, 1, 2, 3};
    for (int k = 0; k < 5; k++) {
        assert_float_equal(ci.C_init[2 * k], c0[k], 1e-12);
        assert_float_equal(ci.C_init[2 * k + 1], c1[k], 1e-12);
    }
    const double Wm[4] = {5, 6, 1, 2}; // rows c, a
    for (int i = 0; i < 4; i++)
        assert_float_equal(ci.W[i], Wm[i], 0);
    for (int i = 0; i < 6; i++)
        assert_float_equal(ci.W_all[i], W[i], 0);
    assert_int_equal(ci.throws_found, 0);
    msyn_c_init_free(&ci);
    rows[0] = 3; // no such row
    assert_int_equal(msyn_c_init_from_set(&s, rows, 2, 5, &ci, err, sizeof err), MSYN_EINVAL);
    assert_non_null(strstr(err, "row 3"));
    rows[0] = 1;
    assert_int_equal(msyn_c_init_from_set(&s, rows, 2, 1, &ci, err, sizeof err), MSYN_EINVAL);
    assert_non_null(strstr(err, "target samples"));
    msyn_synergy_set_free(&s);
}

// The twin's raw EMG (models/data/twin/emg.csv: 22 concatenated throws, 10
// channels at 1 kHz) with N = 5: every throw found, W's model rows the chosen channels'.
static void twin_emg(void **state)
{
    (void)state;
    msyn_table t;
    char err[256];
    assert_int_equal(msyn_table_read("models/data/twin/emg.csv", 0, &t, err, sizeof err), 0);
    int m = t.n_cols - 1, n = t.n_rows;
    double *raw = malloc(sizeof(double) * (size_t)m * (size_t)n);
    for (int c = 0; c < m; c++)
        for (int r = 0; r < n; r++)
            raw[(size_t)c * n + r] = t.data[(size_t)r * t.n_cols + c + 1];
    double fs = 1.0 / (t.data[t.n_cols] - t.data[0]);
    msyn_c_init_options o = msyn_default_c_init_options();
    o.extract.n_synergies = 5;
    int ch[3] = {1, 6, 9}, n_target = 151;
    msyn_c_init ci;
    assert_int_equal(msyn_c_init_from_emg(raw, m, n, fs, ch, 3, n_target, &o, &ci, err, sizeof err), 0);
    assert_int_equal(ci.throws_found, 22);
    assert_int_equal(ci.n_synergies, 5);
    assert_int_equal(ci.n_channels, m);
    assert_true(ci.vaf > 0.9 && ci.vaf <= 1.0);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 5; j++)
            assert_float_equal(ci.W[i * 5 + j], ci.W_all[ch[i] * 5 + j], 0);
    double peak = 0;
    for (int i = 0; i < n_target * 5; i++) {
        assert_true(ci.C_init[i] >= 0);
        peak = fmax(peak, ci.C_init[i]);
    }
    assert_true(peak > 0);
    // time-aligned: C(t) itself at given times, against msyn_extract_synergies'
    // C interpolated here by hand (at a sample, between two, before the start)
    double at[4] = {0.5, 2.0 + 0.5 / ci.rate, -1.0, 3.25};
    msyn_c_init_options oa = o;
    oa.times = at;
    msyn_c_init cj;
    assert_int_equal(msyn_c_init_from_emg(raw, m, n, fs, ch, 3, 4, &oa, &cj, err, sizeof err), 0);
    msyn_nmf_result nmf;
    double rate;
    assert_int_equal(msyn_extract_synergies(raw, m, n, fs, &o.extract, &nmf, &rate, err, sizeof err), 0);
    assert_true(rate == ci.rate && nmf.k == 5 && cj.throws_found == 0);
    for (int k = 0; k < 4; k++) {
        double x = fmax(0.0, at[k] * rate);
        int i = (int)floor(x);
        double w = x - i;
        for (int j = 0; j < 5; j++) {
            const double *c = nmf.C + (size_t)j * (size_t)nmf.n;
            assert_float_equal(cj.C_init[k * 5 + j], (1 - w) * c[i] + w * c[i + 1], 1e-12);
        }
    }
    for (int i = 0; i < 15; i++)
        assert_float_equal(cj.W[i], ci.W[i], 0);
    msyn_nmf_free(&nmf);
    msyn_c_init_free(&cj);
    msyn_c_init_free(&ci);
    ch[2] = m; // past the last channel
    assert_int_equal(msyn_c_init_from_emg(raw, m, n, fs, ch, 3, n_target, &o, &ci, err, sizeof err),
                     MSYN_EINVAL);
    assert_non_null(strstr(err, "channel"));
    ch[2] = 0;
    o.threshold = 1.5;
    assert_int_equal(msyn_c_init_from_emg(raw, m, n, fs, ch, 3, n_target, &o, &ci, err, sizeof err),
                     MSYN_EINVAL);
    assert_non_null(strstr(err, "threshold"));
    free(raw);
    msyn_table_free(&t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(given_set_stretched), cmocka_unit_test(twin_emg)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
