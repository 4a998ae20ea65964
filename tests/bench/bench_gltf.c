// glTF export of a throw: the twin's recorded throw captured at 100 Hz (every
// body, the ball), cut to its first 1.5 s and written as a run folder; then
// what `msyn export` does (read bodies.json + bodies.csv, encode, write the
// .glb), median of 5 after a warm-up, and the file's size.
#include "bench.h"
#include "throw_bodies.h"
#include "twin_throw.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct job {
    char dir[64], glb[96];
} job;

static double one_export(void *arg)
{
    job *j = arg;
    char err[512];
    double t0 = bench_now();
    run_bodies rb;
    int rc = run_bodies_read(&rb, j->dir, err, sizeof err);
    msyn_gltf_motion m = run_bodies_motion(&rb);
    if (!rc)
        rc = msyn_gltf_write(&m, j->glb, err, sizeof err);
    run_bodies_free(&rb);
    if (rc) {
        fprintf(stderr, "bench_gltf: %s\n", err);
        return -1;
    }
    return 1e3 * (bench_now() - t0);
}

void bench_gltf(void)
{
    static msyn_skel_throw s;
    static throw_bodies tb;
    static msyn_skel_throw_result r;
    char err[512];
    job j;
    memset(&tb, 0, sizeof tb);
    snprintf(j.dir, sizeof j.dir, "/tmp/msyn_bench_gltf_XXXXXX");
    if (msyn_skel_throw_init_twin(&s, err, sizeof err) || !mkdtemp(j.dir)) {
        fprintf(stderr, "bench_gltf: %s\n", err);
        return;
    }
    snprintf(j.glb, sizeof j.glb, "%s/throw.glb", j.dir);
    s.on_sample = throw_bodies_capture;
    s.sample_ctx = &tb;
    int rc = msyn_skel_throw_eval(&s, NULL, -1, 0.0, &r);
    double t_end = tb.rb.n_samples ? tb.rb.time[0] + 1.5 + 1e-9 : 0;
    while (tb.rb.n_samples > 0 && tb.rb.time[tb.rb.n_samples - 1] > t_end)
        tb.rb.n_samples--; // the first 1.5 s: 151 samples
    if (rc || tb.failed || run_bodies_write(&tb.rb, j.dir, err, sizeof err)) {
        fprintf(stderr, "bench_gltf: the throw or its run folder failed\n");
    } else {
        char text[96];
        snprintf(text, sizeof text, "<= 100 (1.5 s throw, %d samples, %d bodies)", tb.rb.n_samples,
                 tb.rb.n_bodies);
        bench_report("gltf_export_ms", bench_median(one_export, &j, 5), "ms", text);
        struct stat st;
        bench_report("gltf_throw_glb_kb", stat(j.glb, &st) ? -1 : st.st_size / 1024.0, "KiB", "<= 2048");
    }
    char path[160];
    const char *files[3] = {"bodies.json", "bodies.csv", "throw.glb"};
    for (int i = 0; i < 3; i++)
        snprintf(path, sizeof path, "%s/%s", j.dir, files[i]), unlink(path);
    rmdir(j.dir);
    run_bodies_free(&tb.rb);
    msyn_skel_throw_free(&s);
}
