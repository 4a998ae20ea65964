// msyn-mpi: the commands that farm jobs out over MPI ranks (`make MPI=1`),
// run under mpirun -np K. Rank 0 reads the manifest, hands out jobs, writes
// every output; ranks 1..K-1 run jobs (plugin/mpi/farm_mpi.h). The outputs
// are those of the same command of msyn, byte for byte (timings aside).
#include "batch_job.h"
#include "cli.h"
#include "farm_mpi.h"

#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int rank, dead_workers; // this process's rank; workers lost (on a worker: 1 if any)

// Every rank runs this; rank 0's report lines on stderr.
static int run_mpi(msyn_batch_ctx *ctx, int threads)
{
    (void)threads; // one job at a time per rank
    msyn_farm farm = msyn_batch_farm(ctx);
    const char *dead = getenv("MSYN_MPI_DEAD_AFTER");
    msyn_farm_mpi_options opt = {.dead_after_s = dead ? atof(dead) : 30.0, .quiet = ctx->quiet};
    if (!(opt.dead_after_s > 0))
        opt.dead_after_s = 30.0;
    msyn_farm_mpi_report rep;
    int rc = msyn_farm_mpi(ctx->todo, ctx->n_todo, &farm, &opt, &rep);
    dead_workers = rep.dead_workers;
    if (rank == 0 && !ctx->quiet)
        fprintf(stderr, "msyn-mpi batch: %d ranks (%d workers), %d died, %d jobs re-issued\n",
                rep.ranks, rep.ranks > 1 ? rep.ranks - 1 : 0, rep.dead_workers, rep.reissued);
    return rc ? MSYN_EXIT_INTERNAL : 0;
}

static void usage(FILE *fp)
{
    fprintf(fp, "usage: mpirun -np K msyn-mpi batch MANIFEST.json --out DIR [--resume] [--quiet]\n\n"
                "msyn batch over MPI: rank 0 hands the jobs out one at a time to ranks 1..K-1\n"
                "(K = 1: runs them itself) and writes every output, the same bytes as msyn\n"
                "batch (timings aside). A worker silent for MSYN_MPI_DEAD_AFTER seconds (30)\n"
                "while running a job is reported dead (rank, job); its job is re-issued once,\n"
                "then marked failed; for the other ranks to live on, mpirun needs\n"
                "--enable-recovery (which also makes its exit status 0 whatever happened: read\n"
                "DIR/summary.json's n_failed). See msyn batch --help for the manifest.\n");
}

int main(int argc, char **argv)
{
    int provided;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    int status;
    // another farmed command (the throw atlas) adds its branch here: its
    // main with a runner that calls msyn_farm_mpi, like run_mpi
    if (argc >= 2 && !strcmp(argv[1], "batch")) {
        status = msyn_batch_main(argc - 1, argv + 1, run_mpi, rank == 0);
    } else {
        if (rank == 0)
            usage(argc >= 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) ? stdout
                                                                                       : stderr);
        status = argc >= 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))
                     ? MSYN_EXIT_OK : MSYN_EXIT_BAD_INPUT;
    }
    fflush(stdout), fflush(stderr);
    // MPI_Finalize waits for every rank, a dead one too: after a death, with
    // everything written, every rank leaves without it (under
    // --enable-recovery, mpirun's own status is 0 whatever the ranks return;
    // summary.json's n_failed tells)
    if (dead_workers)
        _exit(rank == 0 ? status : 0);
    MPI_Finalize();
    return rank == 0 ? status : 0;
}
