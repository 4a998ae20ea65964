// A small pool of worker threads for independent jobs: the cells of an atlas,
// the jobs of a batch, the rollouts of a finite-difference Jacobian.
//
// msyn_pool_run(pool, n, fn, ctx) calls fn(i, worker, ctx) once for every
// i in 0..n-1 and returns when all have returned. Jobs are handed out in index
// order to whichever worker is free (the calling thread is worker 0), so which
// worker runs a job varies between runs: a job must write its result only to
// a slot of its own (indexed by i) and use per-worker scratch (indexed by
// worker, 0..msyn_pool_threads()-1) for nothing that changes its result. Done
// so, results are bitwise identical for any thread count; any reduction over
// jobs is then done by the caller, in index order, after the run.
//
// A pool holds one msyn_ode_init reference while it lives, and each worker
// thread has ODE's per-thread data (msyn_ode_thread_init); a job
// that steps ODE must use a world of its own (msyn_world_create). A pool of
// one thread makes no thread: jobs run on the caller, in order. One
// msyn_pool_run at a time per pool; fn must not call msyn_pool_run on the
// same pool.
#ifndef MSYN_POOL_H
#define MSYN_POOL_H

#include <stddef.h>

#include "export.h"

MSYN_BEGIN_DECLS

typedef struct msyn_pool msyn_pool;

/// One job: index i in 0..n-1, worker in 0..threads-1.
typedef void (*msyn_pool_job)(size_t i, int worker, void *ctx);

/// The number of online processors (at least 1): the default thread count.
int msyn_pool_default_threads(void);

/// A pool of `threads` workers (the caller counts as one; threads <= 0 means
/// msyn_pool_default_threads()). 0 on failure (message in err).
msyn_pool *msyn_pool_create(int threads, char *err, size_t n);
/// Join the workers and free the pool. Null: no-op.
void msyn_pool_destroy(msyn_pool *pool);
/// Threads the pool runs jobs on (including the caller).
int msyn_pool_threads(const msyn_pool *pool);
/// Run fn for every index 0..n-1 and wait for all of them. A null pool runs
/// the jobs on the caller, in order.
void msyn_pool_run(msyn_pool *pool, size_t n, msyn_pool_job fn, void *ctx);

MSYN_END_DECLS

#endif
