// NMF by ANLS-BPP: the NNLS solver's optimality conditions, recovery of a
// planted factorisation, the musclesyneRgies reference R^2 on 15 real trials,
// seeded determinism, normalisation, choice of N by VAF, bad input.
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
#include "errors.h"
#include "nmf.h"

#define REF "models/data/musclesyneRgies/"

static uint64_t rng_state = 12345;
static double urand(void)
{
    rng_state ^= rng_state << 13, rng_state ^= rng_state >> 7, rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * 0x1.0p-53;
}

// A planted m x k W and k x n C of repeating bursts. Both are separable: muscle j
// (j < k) belongs to synergy j alone, and each burst has compact support with
// stretches where it is alone; that makes the factorisation unique up to
// permutation and scale (Gaussian bursts overlapping everywhere are not).
static void planted(int m, int n, int k, double noise, double *W, double *C, double *A)
{
    for (int i = 0; i < m * k; i++)
        W[i] = i / k < k ? (i / k == i % k ? 0.5 + urand() : 0.0) : urand() < 0.3 ? 0.0 : 0.1 + urand();
    for (int j = 0; j < k; j++)
        for (int t = 0; t < n; t++) {
            double ph = fmod(t / 400.0, 1.0), amp = 0.4 + 0.3 * ((t / 400 + j) % 3);
            double u = (ph - (0.1 + 0.8 * j / k)) / 0.1, c = u * u < 1 ? amp * (1 - u * u) * (1 - u * u) : 0;
            C[(size_t)j * (size_t)n + (size_t)t] = c;
        }
    for (int i = 0; i < m; i++)
        for (int t = 0; t < n; t++) {
            double a = 0.0;
            for (int j = 0; j < k; j++)
                a += W[i * k + j] * C[(size_t)j * (size_t)n + (size_t)t];
            A[(size_t)i * (size_t)n + (size_t)t] = a + noise * urand();
        }
}

static double cosine(const double *x, int sx, const double *y, int sy, int len)
{
    double d = 0, a = 0, b = 0;
    for (int i = 0; i < len; i++) {
        d += x[(size_t)i * (size_t)sx] * y[(size_t)i * (size_t)sy];
        a += x[(size_t)i * (size_t)sx] * x[(size_t)i * (size_t)sx];
        b += y[(size_t)i * (size_t)sy] * y[(size_t)i * (size_t)sy];
    }
    return d / sqrt(a * b);
}

// Best matching of found synergies to planted ones over all permutations (k <= 6):
// the smallest per-synergy cosine of W columns, and of C rows, for that matching.
static void match(const double *W0, const double *C0, const msyn_nmf_result *r, double *wmin,
                  double *cmin)
{
    int k = r->k, perm[8], best[8];
    for (int i = 0; i < k; i++)
        perm[i] = i;
    double best_score = -1;
    for (;;) {
        double s = 1e9;
        for (int j = 0; j < k; j++)
            s = fmin(s, cosine(W0 + j, k, r->W + perm[j], k, r->m));
        if (s > best_score)
            best_score = s, memcpy(best, perm, sizeof perm);
        // next permutation
        int i = k - 2;
        while (i >= 0 && perm[i] > perm[i + 1])
            i--;
        if (i < 0)
            break;
        int j = k - 1;
        while (perm[j] < perm[i])
            j--;
        int t = perm[i];
        perm[i] = perm[j], perm[j] = t;
        for (int a = i + 1, b = k - 1; a < b; a++, b--)
            t = perm[a], perm[a] = perm[b], perm[b] = t;
    }
    *wmin = *cmin = 1e9;
    for (int j = 0; j < k; j++) {
        *wmin = fmin(*wmin, cosine(W0 + j, k, r->W + best[j], k, r->m));
        *cmin = fmin(*cmin, cosine(C0 + (size_t)j * (size_t)r->n, 1,
                                   r->C + (size_t)best[j] * (size_t)r->n, 1, r->n));
    }
}

static void nnls_kkt(void **s)
{
    (void)s;
    // Random well- and ill-conditioned problems: x >= 0, gradient >= 0, complementarity.
    for (int trial = 0; trial < 20; trial++) {
        enum { R = 12, K = 6, NC = 40 };
        double M[R * K], B[R * NC], G[K * K], Bt[NC * K], X[NC * K];
        for (int i = 0; i < R * K; i++)
            M[i] = urand() - (trial % 2 ? 0.2 : 0.5);
        if (trial % 5 == 4) // two nearly parallel columns
            for (int i = 0; i < R; i++)
                M[i * K + 1] = M[i * K] * (1 + 1e-6 * urand());
        for (int i = 0; i < R * NC; i++)
            B[i] = urand() - 0.3;
        for (int a = 0; a < K; a++)
            for (int b = 0; b < K; b++) {
                G[a * K + b] = 0;
                for (int i = 0; i < R; i++)
                    G[a * K + b] += M[i * K + a] * M[i * K + b];
            }
        for (int c = 0; c < NC; c++)
            for (int a = 0; a < K; a++) {
                Bt[c * K + a] = 0;
                for (int i = 0; i < R; i++)
                    Bt[c * K + a] += M[i * K + a] * B[i * NC + c];
            }
        assert_int_equal(msyn_nnls_bpp(G, Bt, K, NC, X), 0);
        for (int c = 0; c < NC; c++)
            for (int a = 0; a < K; a++) {
                double y = -Bt[c * K + a];
                for (int b = 0; b < K; b++)
                    y += G[a * K + b] * X[c * K + b];
                double x = X[c * K + a], scale = 1e-8 * (1 + fabs(Bt[c * K + a]));
                assert_true(x >= 0.0);
                assert_true(y >= -scale * (trial % 5 == 4 ? 1e3 : 1));
                assert_true(fabs(x * y) <= scale * (1 + x) * (trial % 5 == 4 ? 1e3 : 1));
            }
    }
    double G[1] = {1}, Bt[1] = {1}, X[1];
    assert_int_equal(msyn_nnls_bpp(G, Bt, 0, 1, X), MSYN_EINVAL);
}

static void planted_recovery(void **s)
{
    (void)s;
    enum { M = 10, N = 2400, K = 5 };
    static double W[M * K], C[K * N], A[M * N];
    char err[256];
    for (int noisy = 0; noisy < 2; noisy++) {
        planted(M, N, K, noisy ? 0.1 : 0.0, W, C, A);
        msyn_nmf_def d = msyn_default_nmf_def();
        d.n_synergies = K;
        if (!noisy)
            d.tol = 1e-9; // exact data: run until the fit is essentially perfect
        msyn_nmf_result r;
        assert_int_equal(msyn_nmf(A, M, N, &d, &r, err, sizeof err), 0);
        double wmin, cmin;
        match(W, C, &r, &wmin, &cmin);
        printf("planted %s: VAF %.6f, R2 %.6f, min cosine W %.5f, C %.5f, %d iterations\n",
               noisy ? "with U(0, 0.1) noise" : "noise-free", r.vaf, r.r2, wmin, cmin, r.iterations);
        if (!noisy) {
            assert_true(r.vaf > 0.9999);
            assert_true(wmin >= 0.99);
            assert_true(cmin >= 0.99);
        } else {
            assert_true(wmin >= 0.95);
            assert_true(cmin >= 0.95);
        }
        // W columns have unit max, everything is non-negative
        for (int j = 0; j < K; j++) {
            double mx = 0;
            for (int i = 0; i < M; i++) {
                assert_true(r.W[i * K + j] >= 0);
                mx = fmax(mx, r.W[i * K + j]);
            }
            assert_true(fabs(mx - 1.0) < 1e-12);
        }
        for (int i = 0; i < K * N; i++)
            assert_true(r.C[i] >= 0);
        msyn_nmf_free(&r);
    }
}

static void reference_trials(void **s)
{
    (void)s;
    msyn_table sum;
    char err[512], path[512];
    assert_int_equal(msyn_table_read(REF "summary.csv", 1, &sum, err, sizeof err), 0);
    assert_int_equal(sum.n_rows, 15);
    int ck = msyn_table_column(&sum, "k"), cr = msyn_table_column(&sum, "R2");
    assert_true(ck >= 0 && cr >= 0);
    double min_margin = INFINITY;
    for (int i = 0; i < sum.n_rows; i++) {
        const char *trial = sum.row_label[i];
        int k = (int)sum.data[i * sum.n_cols + ck];
        double theirs = sum.data[i * sum.n_cols + cr];
        msyn_table V, Mt, Pt;
        snprintf(path, sizeof path, REF "%s_V.csv", trial);
        assert_int_equal(msyn_table_read(path, 1, &V, err, sizeof err), 0);
        snprintf(path, sizeof path, REF "%s_M.csv", trial);
        assert_int_equal(msyn_table_read(path, 1, &Mt, err, sizeof err), 0);
        snprintf(path, sizeof path, REF "%s_P.csv", trial);
        assert_int_equal(msyn_table_read(path, 0, &Pt, err, sizeof err), 0);
        assert_int_equal(V.n_rows, 13);
        assert_int_equal(V.n_cols, 200);
        assert_int_equal(Mt.n_cols, k);
        assert_int_equal(Pt.n_rows, 200);

        // Our R2 formula on their factors reproduces their stored R2.
        double *C = malloc(sizeof(double) * (size_t)k * 200);
        assert_non_null(C);
        for (int j = 0; j < k; j++)
            for (int t = 0; t < 200; t++)
                C[j * 200 + t] = Pt.data[t * Pt.n_cols + 1 + j]; // column 0 is 'time'
        double vaf, r2;
        assert_int_equal(msyn_nmf_fit(V.data, Mt.data, C, 13, 200, k, &vaf, &r2), 0);
        assert_true(fabs(r2 - theirs) < 1e-12);

        msyn_nmf_def d = msyn_default_nmf_def();
        d.n_synergies = k;
        msyn_nmf_result r;
        assert_int_equal(msyn_nmf(V.data, 13, 200, &d, &r, err, sizeof err), 0);
        printf("%s k=%d: R2 %.6f, musclesyneRgies %.6f, margin %+.5f (VAF %.4f, %d it)\n", trial,
               k, r.r2, theirs, r.r2 - theirs, r.vaf, r.iterations);
        min_margin = fmin(min_margin, r.r2 - theirs);
        assert_true(r.r2 >= theirs - 0.002);
        free(C);
        msyn_nmf_free(&r);
        msyn_table_free(&V), msyn_table_free(&Mt), msyn_table_free(&Pt);
    }
    printf("smallest margin over 15 trials: %+.5f (must be >= -0.002)\n", min_margin);
    msyn_table_free(&sum);
}

static void seeded_and_normalised(void **s)
{
    (void)s;
    enum { M = 8, N = 600, K = 3 };
    static double W[M * K], C[K * N], A[M * N];
    char err[256];
    planted(M, N, K, 0.01, W, C, A);
    msyn_nmf_def d = msyn_default_nmf_def();
    d.n_synergies = K;
    msyn_nmf_result a, b, c;
    assert_int_equal(msyn_nmf(A, M, N, &d, &a, err, sizeof err), 0);
    assert_int_equal(msyn_nmf(A, M, N, &d, &b, err, sizeof err), 0);
    assert_memory_equal(a.W, b.W, sizeof(double) * M * K);
    assert_memory_equal(a.C, b.C, sizeof(double) * K * N);
    assert_int_equal(a.iterations, b.iterations);
    // unit-norm columns give the same product
    d.normalise = MSYN_NMF_UNIT_NORM;
    assert_int_equal(msyn_nmf(A, M, N, &d, &c, err, sizeof err), 0);
    for (int j = 0; j < K; j++) {
        double n2 = 0;
        for (int i = 0; i < M; i++)
            n2 += c.W[i * K + j] * c.W[i * K + j];
        assert_true(fabs(n2 - 1.0) < 1e-12);
    }
    assert_true(fabs(c.vaf - a.vaf) < 1e-12);
    // every start run to convergence is no better than the probed default by much
    msyn_nmf_result e;
    d.normalise = MSYN_NMF_UNIT_MAX;
    d.probe_iter = 0;
    assert_int_equal(msyn_nmf(A, M, N, &d, &e, err, sizeof err), 0);
    assert_true(a.vaf >= e.vaf - 1e-4);
    msyn_nmf_free(&a), msyn_nmf_free(&b), msyn_nmf_free(&c), msyn_nmf_free(&e);
}

static void choose_by_vaf(void **s)
{
    (void)s;
    enum { M = 8, N = 800, K = 3 };
    static double W[M * K], C[K * N], A[M * N];
    char err[256];
    planted(M, N, K, 0.002, W, C, A);
    msyn_nmf_def d = msyn_default_nmf_def();
    msyn_nmf_result r;
    double vafs[M];
    int reached;
    assert_int_equal(msyn_nmf_choose(A, M, N, &d, 0.99, M, &r, vafs, &reached, err, sizeof err), 0);
    printf("VAF by N: %.4f %.4f %.4f; chosen N = %d\n", vafs[0], vafs[1], vafs[2], r.k);
    assert_true(reached);
    assert_int_equal(r.k, K);
    assert_true(vafs[1] < 0.99 && vafs[2] >= 0.99);
    assert_true(isnan(vafs[3]));
    msyn_nmf_free(&r);
    // a threshold no N reaches: the largest N tried, not reached
    assert_int_equal(msyn_nmf_choose(A, M, N, &d, 1.0, 2, &r, vafs, &reached, err, sizeof err), 0);
    assert_false(reached);
    assert_int_equal(r.k, 2);
    msyn_nmf_free(&r);
}

static void bad_input(void **s)
{
    (void)s;
    double A[6] = {1, 2, 3, 4, 5, 6};
    char err[256];
    msyn_nmf_result r;
    msyn_nmf_def d = msyn_default_nmf_def();
    d.n_synergies = 3;
    assert_int_equal(msyn_nmf(A, 2, 3, &d, &r, err, sizeof err), MSYN_EINVAL); // N > rows
    assert_non_null(strstr(err, "3 synergies"));
    d.n_synergies = 1;
    A[4] = -1;
    assert_int_equal(msyn_nmf(A, 2, 3, &d, &r, err, sizeof err), MSYN_EINVAL);
    assert_non_null(strstr(err, "A[1][1]"));
    A[4] = NAN;
    assert_int_equal(msyn_nmf(A, 2, 3, &d, &r, err, sizeof err), MSYN_EINVAL);
    memset(A, 0, sizeof A);
    assert_int_equal(msyn_nmf(A, 2, 3, &d, &r, err, sizeof err), MSYN_EINVAL);
    A[0] = 1;
    d.restarts = 0;
    assert_int_equal(msyn_nmf(A, 2, 3, &d, &r, err, sizeof err), MSYN_EINVAL);
    d = msyn_default_nmf_def();
    d.n_synergies = 1;
    assert_int_equal(msyn_nmf(A, 2, 3, &d, &r, err, sizeof err), 0); // rank one: exact
    assert_true(fabs(r.vaf - 1.0) < 1e-12);
    msyn_nmf_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(nnls_kkt),        cmocka_unit_test(planted_recovery),
        cmocka_unit_test(reference_trials), cmocka_unit_test(seeded_and_normalised),
        cmocka_unit_test(choose_by_vaf),   cmocka_unit_test(bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
