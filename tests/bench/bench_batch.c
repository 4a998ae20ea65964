// Batch figures: the same batch of eight twin jobs (seeds 1..8, one pass each)
// through msyn batch on 1 and 2 threads, alternately, three times each (side
// by side in one run, so other load on the machine hits both alike): the
// speedup is the ratio of the medians. One pipeline fit on 1 and 2 threads
// (the adaptation's Jacobian columns in parallel) likewise. With an MPI build
// (build/msyn-mpi present), the batch under mpirun with 1 and 2 worker ranks.
#include "bench.h"
#include "cli.h"
#include "pipeline_job.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

enum { JOBS = 8, REPS = 3 };
static const char *const root = "build/bench_batch";

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof v[0], cmp);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Twins of seeds 1..JOBS and a manifest over them; 0 or -1.
static int make_batch(void)
{
    char dir[512], seed[16];
    snprintf(dir, sizeof dir, "%s/data", root);
    if (msyn_cli_mkdir("bench", dir))
        return -1;
    FILE *fp = fopen("build/bench_batch/data/jobs.json", "w");
    if (!fp)
        return -1;
    fprintf(fp, "{\"defaults\": {\"passes\": 1}, \"jobs\": [\n");
    for (int s = 1; s <= JOBS; s++) {
        snprintf(dir, sizeof dir, "%s/data/twin%d", root, s);
        snprintf(seed, sizeof seed, "%d", s);
        char *argv[] = {"twin", "--seed", seed, "--out", dir, NULL};
        if (msyn_cmd_twin(5, argv))
            return fclose(fp), -1;
        fprintf(fp, "  {\"name\": \"seed%d\", \"target\": \"twin%d/target.csv\", \"emg\": "
                    "\"twin%d/emg.csv\", \"kinematics\": \"twin%d/kinematics.csv\"}%s\n",
                s, s, s, s, s < JOBS ? "," : "");
    }
    fprintf(fp, "]}\n");
    return fclose(fp) ? -1 : 0;
}

static double run_batch(const char *threads)
{
    char *argv[] = {"batch", "build/bench_batch/data/jobs.json", "--out", "build/bench_batch/out",
                    "--threads", (char *)threads, "--quiet", NULL};
    double t0 = bench_now();
    int rc = msyn_cmd_batch(7, argv);
    return rc ? -1 : bench_now() - t0;
}

static double run_mpi(int ranks)
{
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "mpirun --allow-run-as-root --oversubscribe -np %d build/msyn-mpi "
             "batch build/bench_batch/data/jobs.json --out build/bench_batch/mpi --quiet "
             "> /dev/null 2>&1", ranks);
    double t0 = bench_now();
    return system(cmd) == 0 ? bench_now() - t0 : -1;
}

static double run_pipeline(int threads)
{
    msyn_job job = msyn_default_job("bench");
    job.target = "models/data/twin/target.csv";
    job.emg = "models/data/twin/emg.csv";
    job.kinematics = "models/data/twin/kinematics.csv";
    job.out = "build/bench_batch/pipeline";
    job.quiet = 1;
    char err[256];
    msyn_pool *pool = msyn_pool_create(threads, err, sizeof err);
    job.options.pool = pool;
    double t0 = bench_now();
    int rc = pool ? msyn_job_run(&job) : -1;
    double t = bench_now() - t0;
    msyn_pool_destroy(pool);
    return rc ? -1 : t;
}

void bench_batch(void)
{
    if (make_batch()) {
        fprintf(stderr, "bench_batch: could not make the twins' batch\n");
        return;
    }
    double one[REPS], two[REPS], p1[REPS], p2[REPS];
    for (int r = 0; r < REPS; r++) {
        one[r] = run_batch("1"), two[r] = run_batch("2");
        p1[r] = run_pipeline(1), p2[r] = run_pipeline(2);
        if (one[r] < 0 || two[r] < 0 || p1[r] < 0 || p2[r] < 0) {
            fprintf(stderr, "bench_batch: a run failed\n");
            return;
        }
    }
    double s1 = median(one, REPS), s2 = median(two, REPS);
    bench_report("batch_seconds_per_job", s1 / JOBS, "s", "1 thread, one pass");
    bench_report("batch_speedup_2threads", s1 / s2, "x", ">= 1.8");
    bench_report("pipeline_speedup_2threads", median(p1, REPS) / median(p2, REPS), "x",
                 "one fit, Jacobian columns");
    if (access("build/msyn-mpi", X_OK) != 0) {
        printf("%-28s %14s        (make MPI=1 builds build/msyn-mpi)\n", "mpi_speedup_2ranks", "-");
        return;
    }
    double m1[2], m2[2];
    for (int r = 0; r < 2; r++)
        if ((m1[r] = run_mpi(2)) < 0 || (m2[r] = run_mpi(3)) < 0) {
            fprintf(stderr, "bench_batch: mpirun failed\n");
            return;
        }
    bench_report("mpi_speedup_2ranks", median(m1, 2) / median(m2, 2), "x",
                 ">= 1.7 (2 vs 1 worker ranks)");
}
