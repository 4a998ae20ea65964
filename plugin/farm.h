// Farm out indexed jobs and get their results back as bytes: the batch's
// pipeline jobs (and any other list of independent jobs). run(i) makes job
// i's result bytes wherever a worker is free; commit(i, bytes) takes them on
// the one process that writes the outputs, one commit at a time, as each job
// finishes (so a job's results are on disk before the next commit: the
// checkpoint). msyn_farm_local runs the jobs on a thread pool;
// msyn_farm_mpi (plugin/farm_mpi.h, `make MPI=1` only) on MPI ranks, with
// the same callbacks, so both give the same bytes.
#ifndef MSYN_FARM_H
#define MSYN_FARM_H

#include <stddef.h>

#include "export.h"
#include "pool.h"

MSYN_BEGIN_DECLS

/// Run job i (worker: the pool's thread index, 0 under MPI); set *out (malloc'd,
/// freed by the farm) and *len. A job that fails reports it inside its bytes;
/// non-zero only if no bytes could be made at all (then commit sees none).
typedef int (*msyn_farm_run_fn)(size_t i, int worker, void *ctx, unsigned char **out,
                                size_t *len);
/// Persist job i's bytes (bytes NULL, len 0: run failed without bytes; or,
/// under MPI, the worker running it died and message says which). Called on
/// one thread at a time. Non-zero stops handing out further jobs.
typedef int (*msyn_farm_commit_fn)(size_t i, const unsigned char *bytes, size_t len,
                                   const char *message, void *ctx);

/// What a farm runs.
typedef struct msyn_farm {
    msyn_farm_run_fn run;
    msyn_farm_commit_fn commit;
    void *ctx;
} msyn_farm;

/// Run the jobs todo[0..n-1] on pool (NULL: on the caller, in order), each
/// committed as soon as it has run. 0, or the first commit's non-zero value.
int msyn_farm_local(msyn_pool *pool, const size_t *todo, size_t n, const msyn_farm *farm);

MSYN_END_DECLS

#endif
