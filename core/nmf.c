#include "nmf.h"
#include "errors.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef uint64_t mask_t;

// --- seeded PRNG (splitmix64): state in the caller, never global --------------
static uint64_t splitmix(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double uniform(uint64_t *s)
{
    return (double)(splitmix(s) >> 11) * 0x1.0p-53;
}

// --- NNLS by block principal pivoting -----------------------------------------
// Kim & Park's nnlsm_blockpivot: all right-hand sides at once, with columns that
// share a passive set solved together through one Cholesky factorisation.
typedef struct bpp_ws {
    int k, cap;
    mask_t *F;             // passive set per column
    mask_t *V;             // infeasible variables per column
    int *p, *t, *todo;     // Kim & Park's backup counters; columns still to fix
    int *order, *count;    // columns sorted by passive set
    mask_t *key;           // keys for the sort when k is large
    double *gx, *gb, *gy;  // gathered rows (cap x k)
} bpp_ws;

static void bpp_ws_free(bpp_ws *w)
{
    free(w->F), free(w->V), free(w->p), free(w->t), free(w->todo), free(w->order);
    free(w->count), free(w->key), free(w->gx), free(w->gb), free(w->gy);
    memset(w, 0, sizeof *w);
}

static int bpp_ws_init(bpp_ws *w, int k, int cap)
{
    memset(w, 0, sizeof *w);
    w->k = k, w->cap = cap;
    size_t c = (size_t)cap, ck = c * (size_t)k;
    w->F = calloc(c, sizeof(mask_t));
    w->V = calloc(c, sizeof(mask_t));
    w->p = malloc(c * sizeof(int));
    w->t = malloc(c * sizeof(int));
    w->todo = malloc(c * sizeof(int));
    w->order = malloc(c * sizeof(int));
    w->count = calloc(k <= 12 ? ((size_t)1 << k) + 1 : 1, sizeof(int));
    w->key = malloc(c * sizeof(mask_t));
    w->gx = malloc(ck * sizeof(double));
    w->gb = malloc(ck * sizeof(double));
    w->gy = malloc(ck * sizeof(double));
    if (!w->F || !w->V || !w->p || !w->t || !w->todo || !w->order || !w->count || !w->key ||
        !w->gx || !w->gb || !w->gy) {
        bpp_ws_free(w);
        return MSYN_ENOMEM;
    }
    return 0;
}

// qsort has no context argument, so each key travels with its column index.
typedef struct keyed {
    mask_t key;
    int col;
} keyed;

static int cmp_keyed(const void *a, const void *b)
{
    const keyed *x = a, *y = b;
    return x->key < y->key ? -1 : x->key > y->key ? 1 : x->col - y->col;
}

// Order the nc columns cols[] by passive set into w->order.
static int group_columns(bpp_ws *w, const int *cols, int nc)
{
    int k = w->k;
    if (k <= 12) { // counting sort: cheap for the few distinct sets of small k
        int nb = 1 << k, *cnt = w->count;
        memset(cnt, 0, sizeof(int) * (size_t)(nb + 1));
        for (int i = 0; i < nc; i++)
            cnt[w->F[cols[i]] + 1]++;
        for (int b = 0; b < nb; b++)
            cnt[b + 1] += cnt[b];
        for (int i = 0; i < nc; i++)
            w->order[cnt[w->F[cols[i]]]++] = cols[i];
        return 0;
    }
    keyed *kv = malloc(sizeof(keyed) * (size_t)nc);
    if (!kv)
        return MSYN_ENOMEM;
    for (int i = 0; i < nc; i++)
        kv[i] = (keyed){w->F[cols[i]], cols[i]};
    qsort(kv, (size_t)nc, sizeof(keyed), cmp_keyed);
    for (int i = 0; i < nc; i++)
        w->order[i] = kv[i].col;
    free(kv);
    return 0;
}

// Solve the unconstrained problem on each column's passive set; Y = X G - B there.
static int solve_passive(bpp_ws *w, const double *G, const double *Bt, double *X, double *Y,
                         const int *cols, int nc)
{
    int k = w->k, rc = group_columns(w, cols, nc);
    if (rc)
        return rc;
    double Gs[MSYN_NMF_MAX_K * MSYN_NMF_MAX_K];
    int idx[MSYN_NMF_MAX_K];
    for (int s = 0; s < nc;) {
        mask_t f = w->F[w->order[s]];
        int e = s;
        while (e < nc && w->F[w->order[e]] == f)
            e++;
        int np = 0;
        for (int i = 0; i < k; i++)
            if (f >> i & 1)
                idx[np++] = i;
        int g = e - s;
        for (int c = 0; c < g; c++) {
            double *x = X + (size_t)w->order[s + c] * (size_t)k;
            for (int i = 0; i < k; i++)
                x[i] = 0.0;
        }
        if (np > 0) {
            for (int a = 0; a < np; a++)
                for (int b = 0; b < np; b++)
                    Gs[a * np + b] = G[idx[a] * k + idx[b]];
            double *rhs = w->gb; // np x g, column-major: each right-hand side contiguous
            for (int c = 0; c < g; c++) {
                const double *b = Bt + (size_t)w->order[s + c] * (size_t)k;
                for (int a = 0; a < np; a++)
                    rhs[(size_t)c * (size_t)np + (size_t)a] = b[idx[a]];
            }
            if (LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'L', np, Gs, np) != 0) {
                // Rank-deficient passive set (e.g. a zero synergy): a tiny ridge keeps it solvable.
                double ridge = 0.0;
                for (int a = 0; a < np; a++)
                    ridge = fmax(ridge, G[idx[a] * k + idx[a]]);
                ridge = ridge > 0 ? 1e-12 * ridge : 1e-300;
                for (int a = 0; a < np; a++)
                    for (int b = 0; b < np; b++)
                        Gs[a * np + b] = G[idx[a] * k + idx[b]] + (a == b ? ridge : 0.0);
                if (LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'L', np, Gs, np) != 0)
                    for (int a = 0; a < np * np; a++) // give up on this set: zeros
                        Gs[a] = a % (np + 1) == 0 ? 1e300 : 0.0;
            }
            LAPACKE_dpotrs_work(LAPACK_COL_MAJOR, 'L', np, g, Gs, np, rhs, np);
            for (int c = 0; c < g; c++) {
                double *x = X + (size_t)w->order[s + c] * (size_t)k;
                for (int a = 0; a < np; a++)
                    x[idx[a]] = rhs[(size_t)c * (size_t)np + (size_t)a];
            }
        }
        s = e;
    }
    // Y = X G - B for the solved columns (gathered so one dgemm does them all).
    if (nc == w->cap) { // all of them, in order: no gathering
        memcpy(Y, Bt, sizeof(double) * (size_t)nc * (size_t)k);
        cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, nc, k, k, 1.0, X, k, G, k, -1.0, Y, k);
        return 0;
    }
    for (int c = 0; c < nc; c++) {
        memcpy(w->gx + (size_t)c * (size_t)k, X + (size_t)cols[c] * (size_t)k, sizeof(double) * (size_t)k);
        memcpy(w->gy + (size_t)c * (size_t)k, Bt + (size_t)cols[c] * (size_t)k, sizeof(double) * (size_t)k);
    }
    cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, nc, k, k, 1.0, w->gx, k, G, k, -1.0,
                w->gy, k);
    for (int c = 0; c < nc; c++)
        memcpy(Y + (size_t)cols[c] * (size_t)k, w->gy + (size_t)c * (size_t)k, sizeof(double) * (size_t)k);
    return 0;
}

// Infeasible variables of column c: negative passive x or negative active gradient.
static mask_t infeasible(const bpp_ws *w, const double *x, double *y, mask_t f, double tol_x,
                         double tol_y)
{
    mask_t v = 0;
    for (int i = 0; i < w->k; i++) {
        if (f >> i & 1) {
            y[i] = 0.0;
            if (x[i] < -tol_x)
                v |= (mask_t)1 << i;
        } else if (y[i] < -tol_y)
            v |= (mask_t)1 << i;
    }
    return v;
}

static int popcount(mask_t v)
{
    int c = 0;
    for (; v; v &= v - 1)
        c++;
    return c;
}

// X (ncol x k) and w->F hold a warm start on entry (zeros and empty sets for a cold one).
static int bpp_solve(bpp_ws *w, const double *G, const double *Bt, int ncol, double *X, double *Y)
{
    int k = w->k, rc;
    double bmax = 0.0, gmax = 0.0;
    for (size_t i = 0; i < (size_t)ncol * (size_t)k; i++) {
        double b = Bt[i] < 0 ? -Bt[i] : Bt[i];
        if (b > bmax)
            bmax = b;
    }
    for (int i = 0; i < k; i++)
        if (G[i * k + i] > gmax)
            gmax = G[i * k + i];
    // Rounding-level thresholds, relative to the problem's own scale.
    double tol_y = 1e-12 * fmax(bmax, 1e-300), tol_x = gmax > 0 ? tol_y / gmax : 1e-300;
    for (int c = 0; c < ncol; c++)
        w->todo[c] = c;
    if ((rc = solve_passive(w, G, Bt, X, Y, w->todo, ncol)))
        return rc;
    int nt = 0;
    for (int c = 0; c < ncol; c++) {
        w->V[c] = infeasible(w, X + (size_t)c * (size_t)k, Y + (size_t)c * (size_t)k, w->F[c], tol_x, tol_y);
        w->p[c] = 3, w->t[c] = k + 1;
        if (w->V[c])
            w->todo[nt++] = c;
    }
    // Kim & Park: exchange all infeasible variables while their count drops; after
    // p_bar = 3 rises, fall back to exchanging only the last one (finite termination).
    for (int it = 0; nt > 0 && it < 5 * k + 10; it++) {
        for (int i = 0; i < nt; i++) {
            int c = w->todo[i], nv = popcount(w->V[c]);
            if (nv < w->t[c]) {
                w->t[c] = nv, w->p[c] = 3;
                w->F[c] ^= w->V[c];
            } else if (w->p[c] >= 1) {
                w->p[c]--;
                w->F[c] ^= w->V[c];
            } else {
                int hi = 63;
                while (!(w->V[c] >> hi & 1))
                    hi--;
                w->F[c] ^= (mask_t)1 << hi;
            }
        }
        if ((rc = solve_passive(w, G, Bt, X, Y, w->todo, nt)))
            return rc;
        int nn = 0;
        for (int i = 0; i < nt; i++) {
            int c = w->todo[i];
            w->V[c] = infeasible(w, X + (size_t)c * (size_t)k, Y + (size_t)c * (size_t)k, w->F[c], tol_x, tol_y);
            if (w->V[c])
                w->todo[nn++] = c;
        }
        nt = nn;
    }
    // Whatever is left (only on a pathological, cycling problem) is projected.
    for (size_t i = 0; i < (size_t)ncol * (size_t)k; i++)
        if (X[i] < 0.0)
            X[i] = 0.0;
    return 0;
}

int msyn_nnls_bpp(const double *G, const double *Bt, int k, int ncol, double *X)
{
    if (k < 1 || k > MSYN_NMF_MAX_K || ncol < 1)
        return MSYN_EINVAL;
    bpp_ws w;
    double *Y = malloc(sizeof(double) * (size_t)ncol * (size_t)k);
    if (!Y || bpp_ws_init(&w, k, ncol)) {
        free(Y);
        return MSYN_ENOMEM;
    }
    memset(X, 0, sizeof(double) * (size_t)ncol * (size_t)k);
    int rc = bpp_solve(&w, G, Bt, ncol, X, Y);
    bpp_ws_free(&w);
    free(Y);
    return rc;
}

// --- NMF ----------------------------------------------------------------------
msyn_nmf_def msyn_default_nmf_def(void)
{
    return (msyn_nmf_def){.n_synergies = 5,
                          .max_iter = 500,
                          .tol = 1e-6,
                          .restarts = 5,
                          .probe_iter = 30,
                          .seed = 1,
                          .normalise = MSYN_NMF_UNIT_MAX};
}

void msyn_nmf_free(msyn_nmf_result *r)
{
    free(r->W);
    free(r->C);
    memset(r, 0, sizeof *r);
}

int msyn_nmf_fit(const double *A, const double *W, const double *C, int m, int n, int k,
                 double *vaf, double *r2)
{
    size_t mn = (size_t)m * (size_t)n;
    double *R = malloc(sizeof(double) * mn);
    if (!R)
        return MSYN_ENOMEM;
    memcpy(R, A, sizeof(double) * mn);
    cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, m, n, k, -1.0, W, k, C, n, 1.0, R, n);
    double sse = 0.0, ss = 0.0, mean = 0.0, sst = 0.0;
    for (size_t i = 0; i < mn; i++) {
        sse += R[i] * R[i];
        ss += A[i] * A[i];
        mean += A[i];
    }
    mean /= (double)mn;
    for (size_t i = 0; i < mn; i++)
        sst += (A[i] - mean) * (A[i] - mean);
    free(R);
    if (vaf)
        *vaf = ss > 0 ? 1.0 - sse / ss : (sse == 0 ? 1.0 : -INFINITY);
    if (r2)
        *r2 = sst > 0 ? 1.0 - sse / sst : (sse == 0 ? 1.0 : -INFINITY);
    return 0;
}

// Rescale W's columns (unit max or unit norm) and Ct's columns inversely.
static void normalise(double *W, int m, double *Ct, int n, int k, int how)
{
    for (int j = 0; j < k; j++) {
        double s = 0.0;
        for (int i = 0; i < m; i++)
            s = how == MSYN_NMF_UNIT_NORM ? s + W[i * k + j] * W[i * k + j] : fmax(s, W[i * k + j]);
        if (how == MSYN_NMF_UNIT_NORM)
            s = sqrt(s);
        if (!(s > 0))
            continue;
        for (int i = 0; i < m; i++)
            W[i * k + j] /= s;
        for (int t = 0; t < n; t++)
            Ct[(size_t)t * (size_t)k + (size_t)j] *= s;
    }
}

typedef struct nmf_ws {
    bpp_ws bc, bw;              // workspaces for the C step (n columns) and the W step (m)
    double *Ct, *Yc, *Bc;       // n x k
    double *W, *Yw, *Bw;        // m x k
    double G[MSYN_NMF_MAX_K * MSYN_NMF_MAX_K];
} nmf_ws;

static void nmf_ws_free(nmf_ws *s)
{
    bpp_ws_free(&s->bc), bpp_ws_free(&s->bw);
    free(s->Ct), free(s->Yc), free(s->Bc), free(s->W), free(s->Yw), free(s->Bw);
}

// A random start: W uniform in [0, 1), C and the passive sets empty.
static void nmf_seed(nmf_ws *s, int m, int n, int k, uint64_t *rng)
{
    for (int i = 0; i < m * k; i++)
        s->W[i] = uniform(rng);
    memset(s->Ct, 0, sizeof(double) * (size_t)n * (size_t)k);
    memset(s->bc.F, 0, sizeof(mask_t) * (size_t)n);
    for (int i = 0; i < m; i++) {
        s->bw.F[i] = 0;
        for (int j = 0; j < k; j++)
            if (s->W[i * k + j] > 0)
                s->bw.F[i] |= (mask_t)1 << j;
    }
}

// Up to max ANLS iterations from the state in s; *vaf is the VAF before (-inf at a
// start) and after. Returns 1 if the VAF gain fell below tol, 0 at the cap, < 0 on error.
static int nmf_iterate(nmf_ws *s, const double *A, int m, int n, int k, double ss, double tol,
                       int max, double *vaf, int *iters)
{
    int it;
    for (it = 1; it <= max; it++) {
        // C step: min ||A - W C||, C >= 0: G = W^T W, B^T = A^T W (n x k).
        cblas_dgemm(CblasRowMajor, CblasTrans, CblasNoTrans, k, k, m, 1.0, s->W, k, s->W, k, 0.0,
                    s->G, k);
        cblas_dgemm(CblasRowMajor, CblasTrans, CblasNoTrans, n, k, m, 1.0, A, n, s->W, k, 0.0,
                    s->Bc, k);
        int rc = bpp_solve(&s->bc, s->G, s->Bc, n, s->Ct, s->Yc);
        if (rc)
            return rc;
        // W step: min ||A^T - C^T W^T||: G = C C^T, B^T = A C^T (m x k).
        cblas_dgemm(CblasRowMajor, CblasTrans, CblasNoTrans, k, k, n, 1.0, s->Ct, k, s->Ct, k, 0.0,
                    s->G, k);
        cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, m, k, n, 1.0, A, n, s->Ct, k, 0.0,
                    s->Bw, k);
        if ((rc = bpp_solve(&s->bw, s->G, s->Bw, m, s->W, s->Yw)))
            return rc;
        // ||A - WC||^2 = ||A||^2 - 2 <W, A C^T> + <W^T W, C C^T>, from products at hand.
        double cross = 0.0, quad = 0.0, WtW[MSYN_NMF_MAX_K * MSYN_NMF_MAX_K];
        for (int i = 0; i < m * k; i++)
            cross += s->W[i] * s->Bw[i];
        cblas_dgemm(CblasRowMajor, CblasTrans, CblasNoTrans, k, k, m, 1.0, s->W, k, s->W, k, 0.0,
                    WtW, k);
        for (int i = 0; i < k * k; i++)
            quad += WtW[i] * s->G[i];
        double v = 1.0 - fmax(ss - 2.0 * cross + quad, 0.0) / ss;
        // Keep W and C balanced so the Gram matrices stay well scaled.
        normalise(s->W, m, s->Ct, n, k, MSYN_NMF_UNIT_MAX);
        int done = isfinite(*vaf) && v - *vaf < tol;
        *vaf = v;
        if (done) {
            *iters += it;
            return 1;
        }
    }
    *iters += max;
    return 0;
}

int msyn_nmf(const double *A, int m, int n, const msyn_nmf_def *d, msyn_nmf_result *r, char *err,
             size_t en)
{
    memset(r, 0, sizeof *r);
    int k = d->n_synergies;
    if (m < 1 || n < 1)
        return msyn_fail(err, en, MSYN_EINVAL, "nmf: empty matrix (%d x %d)", m, n);
    if (k < 1 || k > m || k > n || k > MSYN_NMF_MAX_K)
        return msyn_fail(err, en, MSYN_EINVAL,
                         "nmf: %d synergies for a %d x %d matrix (need 1 <= N <= min(rows, columns, %d))",
                         k, m, n, MSYN_NMF_MAX_K);
    if (d->max_iter < 1 || d->restarts < 1 || !(d->tol >= 0) ||
        (d->normalise != MSYN_NMF_UNIT_MAX && d->normalise != MSYN_NMF_UNIT_NORM))
        return msyn_fail(err, en, MSYN_EINVAL,
                         "nmf: max_iter %d, restarts %d must be >= 1, tol %g >= 0, normalise %d 0 or 1",
                         d->max_iter, d->restarts, d->tol, d->normalise);
    size_t mn = (size_t)m * (size_t)n, nk = (size_t)n * (size_t)k, mk = (size_t)m * (size_t)k;
    double ss = 0.0;
    for (size_t i = 0; i < mn; i++) {
        if (!(A[i] >= 0.0) || !isfinite(A[i]))
            return msyn_fail(err, en, MSYN_EINVAL, "nmf: A[%zu][%zu] = %g is not a finite value >= 0",
                             i / (size_t)n, i % (size_t)n, A[i]);
        ss += A[i] * A[i];
    }
    if (!(ss > 0))
        return msyn_fail(err, en, MSYN_EINVAL, "nmf: A is all zeros");

    nmf_ws s;
    memset(&s, 0, sizeof s);
    double *bestW = malloc(sizeof(double) * mk), *bestCt = malloc(sizeof(double) * nk);
    int rc = MSYN_ENOMEM;
    s.Ct = malloc(sizeof(double) * nk), s.Yc = malloc(sizeof(double) * nk);
    s.Bc = malloc(sizeof(double) * nk);
    s.W = malloc(sizeof(double) * mk), s.Yw = malloc(sizeof(double) * mk);
    s.Bw = malloc(sizeof(double) * mk);
    r->W = malloc(sizeof(double) * mk), r->C = malloc(sizeof(double) * nk);
    if (!bestW || !bestCt || !s.Ct || !s.Yc || !s.Bc || !s.W || !s.Yw || !s.Bw || !r->W || !r->C ||
        bpp_ws_init(&s.bc, k, n) || bpp_ws_init(&s.bw, k, m))
        goto done;

    // Every start runs a short probe; only the best one goes on to convergence,
    // which costs one full run instead of `restarts` of them.
    double best = -INFINITY;
    int probe = d->probe_iter > 0 && d->probe_iter < d->max_iter ? d->probe_iter : d->max_iter;
    int best_iters = 0, best_conv = 0;
    uint64_t rng = d->seed;
    rc = 0;
    for (int st = 0; st < d->restarts && !rc; st++) {
        int iters = 0;
        double v = -INFINITY;
        nmf_seed(&s, m, n, k, &rng);
        int conv = nmf_iterate(&s, A, m, n, k, ss, d->tol, probe, &v, &iters);
        if (conv < 0) {
            rc = conv;
            break;
        }
        r->total_iterations += iters;
        if (v > best) {
            best = v;
            memcpy(bestW, s.W, sizeof(double) * mk);
            memcpy(bestCt, s.Ct, sizeof(double) * nk);
            best_iters = iters, best_conv = conv, r->best_start = st;
        }
    }
    if (!rc && !best_conv && probe < d->max_iter) {
        // Resume the best start: W carries the state, the passive sets are warm starts.
        memcpy(s.W, bestW, sizeof(double) * mk);
        memcpy(s.Ct, bestCt, sizeof(double) * nk);
        for (int t = 0; t < n; t++) {
            s.bc.F[t] = 0;
            for (int j = 0; j < k; j++)
                if (bestCt[(size_t)t * (size_t)k + (size_t)j] > 0)
                    s.bc.F[t] |= (mask_t)1 << j;
        }
        for (int i = 0; i < m; i++) {
            s.bw.F[i] = 0;
            for (int j = 0; j < k; j++)
                if (bestW[i * k + j] > 0)
                    s.bw.F[i] |= (mask_t)1 << j;
        }
        int before = best_iters;
        double v = best;
        int conv = nmf_iterate(&s, A, m, n, k, ss, d->tol, d->max_iter - probe, &v, &best_iters);
        if (conv < 0)
            rc = conv;
        else {
            r->total_iterations += best_iters - before;
            best_conv = conv;
            memcpy(bestW, s.W, sizeof(double) * mk);
            memcpy(bestCt, s.Ct, sizeof(double) * nk);
        }
    }
    r->iterations = best_iters, r->converged = best_conv;
    if (rc)
        goto done;
    normalise(bestW, m, bestCt, n, k, d->normalise);
    memcpy(r->W, bestW, sizeof(double) * mk);
    for (int t = 0; t < n; t++)
        for (int j = 0; j < k; j++)
            r->C[(size_t)j * (size_t)n + (size_t)t] = bestCt[(size_t)t * (size_t)k + (size_t)j];
    r->m = m, r->n = n, r->k = k;
    rc = msyn_nmf_fit(A, r->W, r->C, m, n, k, &r->vaf, &r->r2);
done:
    nmf_ws_free(&s);
    free(bestW);
    free(bestCt);
    if (rc) {
        msyn_nmf_free(r);
        if (rc == MSYN_ENOMEM)
            msyn_fail(err, en, rc, "nmf: out of memory");
    }
    return rc;
}

int msyn_nmf_choose(const double *A, int m, int n, const msyn_nmf_def *d, double threshold,
                    int n_max, msyn_nmf_result *r, double *vaf_by_n, int *reached, char *err,
                    size_t en)
{
    memset(r, 0, sizeof *r);
    if (n_max < 1)
        return msyn_fail(err, en, MSYN_EINVAL, "nmf: n_max %d must be >= 1", n_max);
    if (!(threshold > 0 && threshold <= 1))
        return msyn_fail(err, en, MSYN_EINVAL, "nmf: VAF threshold %g must lie in (0, 1]", threshold);
    for (int i = 0; i < n_max; i++)
        vaf_by_n[i] = NAN;
    if (reached)
        *reached = 0;
    for (int k = 1; k <= n_max; k++) {
        msyn_nmf_def dk = *d;
        dk.n_synergies = k;
        msyn_nmf_result rk;
        int rc = msyn_nmf(A, m, n, &dk, &rk, err, en);
        if (rc) {
            msyn_nmf_free(r);
            return rc;
        }
        vaf_by_n[k - 1] = rk.vaf;
        msyn_nmf_free(r);
        *r = rk;
        if (rk.vaf >= threshold) {
            if (reached)
                *reached = 1;
            break;
        }
    }
    return 0;
}
