#include "batch_job.h"
#include "cli.h"
#include "file_bundle.h"
#include "pipeline_job.h"
#include "plot.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int msyn_batch_prepare(msyn_batch_ctx *ctx, const char *manifest, const char *out, int resume,
                       int writer)
{
    memset(ctx, 0, sizeof *ctx);
    char err[1024];
    if (msyn_batch_read(manifest, &ctx->batch, err, sizeof err)) {
        if (writer)
            fprintf(stderr, "msyn batch: %s\n", err);
        return MSYN_EXIT_BAD_INPUT;
    }
    ctx->out = out;
    ctx->todo = calloc((size_t)ctx->batch.n_jobs, sizeof *ctx->todo);
    if (!ctx->todo) {
        fprintf(stderr, "msyn batch: out of memory\n");
        return MSYN_EXIT_INTERNAL;
    }
    if (!writer)
        return 0;
    if (msyn_cli_mkdir("batch", out))
        return MSYN_EXIT_BAD_INPUT;
    for (int i = 0; i < ctx->batch.n_jobs; i++)
        if (!resume || !msyn_batch_job_finished(out, &ctx->batch.jobs[i]))
            ctx->todo[ctx->n_todo++] = (size_t)i;
    return 0;
}

// The manifest's job as a pipeline job writing into dir.
static int to_pipeline_job(const msyn_batch_job *b, const char *dir, msyn_job *j)
{
    *j = msyn_default_job("batch");
    j->target = b->target, j->emg = b->emg, j->channels = b->channels;
    j->synergies = b->synergies, j->coeffs = b->coeffs;
    j->kinematics = b->kinematics, j->bvh = b->bvh, j->params = b->params, j->truth = b->truth;
    j->from = b->from, j->to = b->to, j->hold_arm = b->hold_arm, j->out = dir, j->quiet = 1;
    j->emg_aligned = b->emg_aligned, j->load_mass = b->load_mass;
    memcpy(j->load_window, b->load_window, sizeof j->load_window);
    memcpy(j->load_bounds, b->load_bounds, sizeof j->load_bounds);
    j->load_body = b->load_body[0] ? b->load_body : NULL;
    if (b->dt > 0)
        j->dt = b->dt;
    if (b->synergy_count > 0)
        j->n_synergies = b->synergy_count;
    if (b->mode[0])
        j->options.calibrate.mode = strcmp(b->mode, "joint") ? MSYN_CALIBRATE_PER_DOF
                                                             : MSYN_CALIBRATE_JOINT;
    if (b->adapt[0] && msyn_job_set_adapt(j, b->adapt))
        return -1;
    if (b->dof_weights[0]) // after adapt, as on the command line
        j->options.balance_dofs = !strcmp(b->dof_weights, "balanced");
    if (b->passes > 0)
        j->options.passes = b->passes;
    return 0;
}

// Remove a job's temporary folder (its files are plain, directly in it).
static void remove_dir(const char *dir)
{
    DIR *d = opendir(dir);
    for (struct dirent *e; d && (e = readdir(d));) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        char path[4400];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        remove(path);
    }
    if (d)
        closedir(d);
    rmdir(dir);
}

static int run_job(size_t i, int worker, void *data, unsigned char **out, size_t *len)
{
    (void)worker;
    msyn_batch_ctx *ctx = data;
    const msyn_batch_job *b = &ctx->batch.jobs[i];
    const char *tmpdir = getenv("TMPDIR");
    char dir[4096], message[1024] = "", err[512];
    snprintf(dir, sizeof dir, "%s/msyn-batch-XXXXXX", tmpdir && tmpdir[0] ? tmpdir : "/tmp");
    double t0 = now();
    int status = MSYN_EXIT_INTERNAL;
    msyn_bytes bundle = {0};
    if (!mkdtemp(dir)) {
        snprintf(message, sizeof message, "cannot make a temporary folder in %s",
                 tmpdir && tmpdir[0] ? tmpdir : "/tmp");
    } else {
        msyn_job job;
        if (to_pipeline_job(b, dir, &job))
            snprintf(message, sizeof message, "adapt: '%s' is unknown", b->adapt);
        else {
            job.error = message, job.error_len = sizeof message;
            status = msyn_job_run(&job);
        }
        if (status == MSYN_EXIT_OK && msyn_bundle_add_dir(&bundle, dir, err, sizeof err)) {
            status = MSYN_EXIT_INTERNAL;
            snprintf(message, sizeof message, "%s", err);
        }
        if (status != MSYN_EXIT_OK)
            msyn_bytes_free(&bundle); // a failed job leaves only its status
        remove_dir(dir);
    }
    if (status != MSYN_EXIT_OK && !message[0])
        snprintf(message, sizeof message, "the pipeline stopped with exit status %d", status);
    char *st = msyn_batch_status_json(b, status == MSYN_EXIT_OK, message, now() - t0);
    int rc = !st || msyn_bundle_add(&bundle, "status.json", st, strlen(st));
    free(st);
    if (rc) {
        msyn_bytes_free(&bundle);
        return MSYN_ENOMEM;
    }
    *out = bundle.data, *len = bundle.len;
    return 0;
}

static int commit_job(size_t i, const unsigned char *bytes, size_t len, const char *why, void *data)
{
    msyn_batch_ctx *ctx = data;
    const msyn_batch_job *b = &ctx->batch.jobs[i];
    char dir[4200], err[1024];
    msyn_batch_job_dir(dir, sizeof dir, ctx->out, b);
    char *st = NULL;
    msyn_bytes one = {0};
    if (!bytes) { // no bundle: the job failed without one (a worker died, out of memory)
        st = msyn_batch_status_json(b, 0, why ? why : "no result", 0.0);
        if (st && msyn_bundle_add(&one, "status.json", st, strlen(st)) == 0)
            bytes = one.data, len = one.len;
    }
    int rc = msyn_bundle_write(bytes, len, dir, "status.json", err, sizeof err);
    free(st);
    msyn_bytes_free(&one);
    if (rc) {
        fprintf(stderr, "msyn batch: %s: %s\n", b->name, err);
        return rc;
    }
    ctx->n_done++;
    if (!ctx->quiet) {
        msyn_batch_row row;
        int ok = msyn_batch_read_row(ctx->out, b, &row, err, sizeof err) == 0 && row.ok;
        fprintf(stderr, "msyn batch: [%zu/%zu] %s %s%s%s\n", ctx->n_done, ctx->n_todo, b->name,
                ok ? "ok" : "failed", ok ? "" : ": ", ok ? "" : row.message);
    }
    return 0;
}

msyn_farm msyn_batch_farm(msyn_batch_ctx *ctx)
{
    return (msyn_farm){.run = run_job, .commit = commit_job, .ctx = ctx};
}

// summary.png: per stage, every job's r2 per DOF (below 0 drawn as 0).
static int figure(const msyn_batch_ctx *ctx, const msyn_batch_row *rows, char *err, size_t n)
{
    static const char *const dof[3] = {"sh", "el", "wr"};
    static const char *const titles[3] = {"raw r2", "calibrated r2", "adapted r2"};
    int nj = ctx->batch.n_jobs, nb = 3 * nj;
    char (*labels)[MSYN_BATCH_NAME + 4] = calloc((size_t)nb, sizeof *labels);
    const char **lp = calloc((size_t)nb, sizeof *lp);
    double *v = calloc(3 * (size_t)nb, sizeof *v);
    int rc = MSYN_ENOMEM;
    if (labels && lp && v) {
        const double *vp[3] = {v, v + nb, v + 2 * nb};
        for (int i = 0; i < nj; i++)
            for (int j = 0; j < 3; j++) {
                snprintf(labels[3 * i + j], sizeof labels[0], "%s:%s", ctx->batch.jobs[i].name, dof[j]);
                lp[3 * i + j] = labels[3 * i + j];
                for (int s = 0; s < 3; s++) {
                    double r2 = s < rows[i].n_stages ? rows[i].r2[s][j] : NAN;
                    v[s * nb + 3 * i + j] = isfinite(r2) && r2 > 0 ? r2 : 0.0;
                }
            }
        char path[4200];
        int width = 120 + 80 * nb;
        rc = msyn_plot_bars(msyn_cli_path(path, sizeof path, ctx->out, "summary.png"),
                            width < 900 ? 900 : width > 4000 ? 4000 : width, 900,
                            "r2 per job and DOF (below 0 drawn as 0):", lp, nb, vp, titles, 3, err, n);
    } else {
        snprintf(err, n, "out of memory");
    }
    free(labels), free(lp), free(v);
    return rc;
}

int msyn_batch_summarise(msyn_batch_ctx *ctx)
{
    int nj = ctx->batch.n_jobs, failed = 0;
    msyn_batch_row *rows = calloc((size_t)nj, sizeof *rows);
    char err[1024];
    if (!rows) {
        fprintf(stderr, "msyn batch: out of memory\n");
        return MSYN_EXIT_INTERNAL;
    }
    for (int i = 0; i < nj; i++) {
        if (msyn_batch_job_finished(ctx->out, &ctx->batch.jobs[i]) &&
            msyn_batch_read_row(ctx->out, &ctx->batch.jobs[i], &rows[i], err, sizeof err)) {
            rows[i].finished = 1, rows[i].ok = 0;
            snprintf(rows[i].message, sizeof rows[i].message, "%.500s", err);
        }
        failed += !rows[i].ok;
    }
    int rc = msyn_batch_write_summary(ctx->out, &ctx->batch, rows, err, sizeof err);
    if (!rc)
        rc = figure(ctx, rows, err, sizeof err);
    if (rc)
        fprintf(stderr, "msyn batch: %s\n", err);
    else if (!ctx->quiet)
        printf("msyn batch: %d jobs, %d failed; wrote %s/ (summary.csv, summary.json, "
               "summary.png, one folder per job)\n", nj, failed, ctx->out);
    free(rows);
    return rc || failed ? MSYN_EXIT_INTERNAL : MSYN_EXIT_OK;
}

void msyn_batch_ctx_free(msyn_batch_ctx *ctx)
{
    msyn_batch_free(&ctx->batch);
    free(ctx->todo);
    memset(ctx, 0, sizeof *ctx);
}
