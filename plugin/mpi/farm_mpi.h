// The farm (plugin/farm.h) on MPI ranks (`make MPI=1`): rank 0 hands out the
// jobs one at a time to whichever worker rank asks (slow jobs do not hold up
// the rest), receives each job's result bytes and commits them itself, so
// only rank 0 writes; workers only run jobs. With one rank, rank 0 runs every
// job itself. Workers send a heartbeat every second while a job runs (the job
// runs on a thread of its own); a worker silent for dead_after_s is taken as
// dead: rank 0 reports which rank and which job, re-issues the job once to
// another worker (a second loss marks it failed), and runs what is left itself
// if no worker is left, so it never waits on a dead rank. At the end each
// live worker is stopped and says goodbye; one that does not within
// dead_after_s is counted dead. After a death MPI_Finalize would wait for the
// dead rank for ever: every rank's report then has dead_workers > 0 (on a
// worker: 1) and the caller must leave without MPI_Finalize (_exit once its
// outputs are written); mpirun needs --enable-recovery to let the other ranks
// live on after one died. Call between
// MPI_Init_thread (MPI_THREAD_FUNNELED at least) and MPI_Finalize, on every rank.
#ifndef MSYN_FARM_MPI_H
#define MSYN_FARM_MPI_H

#include <stddef.h>

#include "farm.h"

/// How the MPI farm watches its workers.
typedef struct msyn_farm_mpi_options {
    double dead_after_s; ///< a worker silent this long (while it has a job) is dead (30 s)
    int quiet;           ///< no report lines on stderr
} msyn_farm_mpi_options;

/// What an MPI farm run saw (rank 0).
typedef struct msyn_farm_mpi_report {
    int ranks;          ///< MPI_COMM_WORLD's size
    int dead_workers;   ///< workers taken as dead (on a worker: 1 if any was, else 0)
    int reissued;       ///< jobs handed out again
} msyn_farm_mpi_report;

/// Run todo[0..n-1] (the list matters on rank 0 only) as described above.
/// On rank 0: 0 or the first commit's non-zero value; on workers: 0.
int msyn_farm_mpi(const size_t *todo, size_t n, const msyn_farm *farm,
                  const msyn_farm_mpi_options *opt, msyn_farm_mpi_report *report);

#endif
