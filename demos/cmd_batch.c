// msyn batch: many pipeline runs from a manifest, in parallel, with a summary.
#include "batch_job.h"
#include "cli.h"

#include <getopt.h>
#include <stdio.h>
#include <string.h>

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: msyn batch MANIFEST.json --out DIR [--threads N] [--resume] [--quiet]\n\n"
            "Run every job of the manifest (msyn pipeline runs), several at once, each into\n"
            "DIR/NAME/ (the files of msyn pipeline --out, and status.json), then write\n"
            "DIR/summary.csv, DIR/summary.json (per job: status, r2 per DOF per stage,\n"
            "c_correlation, seconds, message) and DIR/summary.png (r2 per job and stage).\n"
            "Manifest: {\"defaults\": {...}, \"jobs\": [{\"name\": \"s1\", \"target\": \"T.csv\",\n"
            "\"emg\": \"E.csv\", ...}, ...]}; a job's keys: target, emg, channels, synergies,\n"
            "coeffs, kinematics, bvh, params, truth (paths relative to the manifest), from, to,\n"
            "dt, synergy_count, passes, hold_arm, emg_aligned, mode, adapt, dof_weights (as\n"
            "msyn pipeline's options), load: {\"mass\": KG, \"window\": [T0, T1], \"bounds\":\n"
            "[LO, HI], \"body\": B} (--load ..., bounds and body optional). Unknown keys, missing files or a name used twice stop it before any job\n"
            "runs (exit 2). A failed job is recorded with its message and the others go on;\n"
            "the exit status is 1 if any failed.\n"
            "  --threads N  jobs at once (default: the number of cores); the outputs are the\n"
            "               same bytes for any N, timings aside\n"
            "  --resume     run only the jobs without DIR/NAME/status.json (each job's\n"
            "               results are written as it finishes, so a killed batch goes on)\n"
            "  --quiet      no progress lines\n");
}

// The jobs on a thread pool of `threads` (0: the number of cores).
static int run_local(msyn_batch_ctx *ctx, int threads)
{
    char err[256];
    msyn_pool *pool = msyn_pool_create(threads, err, sizeof err);
    if (!pool) {
        fprintf(stderr, "msyn batch: %s\n", err);
        return MSYN_EXIT_INTERNAL;
    }
    msyn_farm farm = msyn_batch_farm(ctx);
    int rc = msyn_farm_local(pool, ctx->todo, ctx->n_todo, &farm);
    msyn_pool_destroy(pool);
    return rc ? MSYN_EXIT_INTERNAL : 0;
}

int msyn_batch_main(int argc, char **argv, msyn_batch_runner run, int writer)
{
    static const struct option opts[] = {{"out", required_argument, 0, 'o'},
                                         {"threads", required_argument, 0, 'j'},
                                         {"resume", no_argument, 0, 'r'},
                                         {"quiet", no_argument, 0, 'q'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    const char *out = NULL;
    long threads = 0;
    int resume = 0, quiet = 0;
    optind = 1;
    for (int c; (c = getopt_long(argc, argv, "h", opts, NULL)) != -1;) {
        if (c == 'o')
            out = optarg;
        else if (c == 'j' && msyn_cli_int("batch", "threads", optarg, 1, 1024, &threads))
            return MSYN_EXIT_BAD_INPUT;
        else if (c == 'r')
            resume = 1;
        else if (c == 'q')
            quiet = 1;
        else if (c == 'h')
            return writer ? (help(stdout), MSYN_EXIT_OK) : MSYN_EXIT_OK;
        else if (c != 'j')
            return writer ? (help(stderr), MSYN_EXIT_BAD_INPUT) : MSYN_EXIT_BAD_INPUT;
    }
    if (optind + 1 != argc || !out) {
        if (writer)
            fprintf(stderr, "msyn batch: give one MANIFEST.json and --out DIR\n");
        return MSYN_EXIT_BAD_INPUT;
    }
    msyn_batch_ctx ctx;
    int status = msyn_batch_prepare(&ctx, argv[optind], out, resume, writer);
    ctx.quiet = quiet;
    if (!status) { // the summary of what finished, even if the run stopped early
        status = run(&ctx, (int)threads);
        int summary = writer ? msyn_batch_summarise(&ctx) : 0;
        status = status ? status : summary;
    }
    msyn_batch_ctx_free(&ctx);
    return status;
}

int msyn_cmd_batch(int argc, char **argv)
{
    return msyn_batch_main(argc, argv, run_local, 1);
}
