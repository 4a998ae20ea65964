// Non-negative matrix factorisation A ~ W C (paper eq. 2) by alternating
// non-negative least squares with block principal pivoting (Kim & Park 2008,
// 2011), seeded random restarts, VAF and R^2, and the choice of N by VAF.
// Re-entrant: no global state; the PRNG lives in each call.
#ifndef MSYN_NMF_H
#define MSYN_NMF_H

#include <stddef.h>
#include <stdint.h>

#include "export.h"

MSYN_BEGIN_DECLS

/// Largest number of synergies (passive sets are 64-bit masks).
enum { MSYN_NMF_MAX_K = 64 };

/// How W's columns are scaled (C gets the inverse scale, so W C is unchanged).
enum { MSYN_NMF_UNIT_MAX = 0, MSYN_NMF_UNIT_NORM = 1 };

/// Settings of one factorisation.
typedef struct msyn_nmf_def {
    int n_synergies; ///< N, 1 <= N <= min(rows, columns of A)
    int max_iter;    ///< cap on ANLS iterations per start (default 500)
    double tol;      ///< stop when VAF gains less than tol in one iteration (default 1e-6)
    int restarts;    ///< seeded random starts; the best VAF is kept (default 5)
    int probe_iter;  ///< iterations of each start before the best goes on alone (30; 0: all run fully)
    uint64_t seed;   ///< seed of the starts (default 1); same seed, same result
    int normalise;   ///< MSYN_NMF_UNIT_MAX (default: the paper's fig. 7) or MSYN_NMF_UNIT_NORM
} msyn_nmf_def;

/// Outcome of msyn_nmf; W and C are owned (free with msyn_nmf_free).
typedef struct msyn_nmf_result {
    int m, n, k;          ///< A is m x n (muscles x samples), N = k
    double *W;            ///< m x k, row-major
    double *C;            ///< k x n, row-major
    double vaf;           ///< 1 - ||A - WC||^2 / ||A||^2
    double r2;            ///< 1 - SSE / sum (A - mean(A))^2, about the grand mean
    int iterations;       ///< ANLS iterations of the kept start
    int total_iterations; ///< over all starts
    int best_start;       ///< index of the kept start
    int converged;        ///< the kept start met tol before max_iter
} msyn_nmf_result;

/// Defaults: N = 5, 500 iterations, tol 1e-6, 5 starts probed 30 iterations each, seed 1, unit max.
msyn_nmf_def msyn_default_nmf_def(void);
/// Factorise the non-negative m x n row-major A; 0, MSYN_EINVAL or MSYN_ENOMEM (message in err).
int msyn_nmf(const double *A, int m, int n, const msyn_nmf_def *d, msyn_nmf_result *r, char *err,
             size_t err_len);
/// Free a result's arrays and zero it.
void msyn_nmf_free(msyn_nmf_result *r);
/// VAF and R^2 (about the grand mean) of W (m x k) C (k x n) against A; 0 or MSYN_ENOMEM.
int msyn_nmf_fit(const double *A, const double *W, const double *C, int m, int n, int k,
                 double *vaf, double *r2);
/// Smallest N in 1..n_max whose VAF >= threshold (n_max if none); vaf_by_n[N-1] for each N tried
/// (the rest NaN); *reached says whether the threshold was met.
int msyn_nmf_choose(const double *A, int m, int n, const msyn_nmf_def *d, double threshold,
                    int n_max, msyn_nmf_result *r, double *vaf_by_n, int *reached, char *err,
                    size_t err_len);
/// min ||M X - B|| over X >= 0 for ncol right-hand sides, given G = M^T M (k x k) and
/// Bt = (M^T B)^T (ncol x k, one row per right-hand side); X is ncol x k. 0 or MSYN_ENOMEM.
int msyn_nnls_bpp(const double *G, const double *Bt, int k, int ncol, double *X);

MSYN_END_DECLS

#endif
