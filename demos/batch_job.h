// `msyn batch` as farm callbacks (plugin/farm.h), shared by the threaded
// command and the MPI one: a job runs `msyn pipeline` into a private
// temporary folder and returns that folder's files and its status.json as one
// bundle (plugin/file_bundle.h); the commit writes them into OUT/NAME/, each
// file atomically and status.json last (the checkpoint). The summary
// (summary.csv, summary.json, summary.png) is written once every job is done.
#ifndef MSYN_BATCH_JOB_H
#define MSYN_BATCH_JOB_H

#include <stddef.h>

#include "batch.h"
#include "farm.h"

/// A batch being run.
typedef struct msyn_batch_ctx {
    msyn_batch batch;
    const char *out;
    int quiet;       ///< no progress lines
    size_t *todo;    ///< jobs still to run (all, or the unfinished with resume)
    size_t n_todo, n_done;
} msyn_batch_ctx;

/// Read and check the manifest; if writer (the process that writes the
/// outputs), make OUT and list the jobs to run (with resume: those without a
/// status.json). 0 or an exit status, with the message printed (by the writer).
int msyn_batch_prepare(msyn_batch_ctx *ctx, const char *manifest, const char *out, int resume,
                       int writer);
/// The farm that runs and commits the jobs of ctx.
msyn_farm msyn_batch_farm(msyn_batch_ctx *ctx);
/// The summary files from every job's folder; the exit status: 0 every job ok,
/// 1 some failed or unfinished (or the summary could not be written).
int msyn_batch_summarise(msyn_batch_ctx *ctx);
/// Free ctx.
void msyn_batch_ctx_free(msyn_batch_ctx *ctx);

/// Runs the jobs ctx->todo (threads: --threads, 0 if not given); 0 or an exit status.
typedef int (*msyn_batch_runner)(msyn_batch_ctx *ctx, int threads);
/// `batch MANIFEST --out DIR [--threads N] [--resume] [--quiet]` with the given
/// runner; writer: this process writes the outputs and prints (MPI: rank 0).
int msyn_batch_main(int argc, char **argv, msyn_batch_runner run, int writer);

#endif
