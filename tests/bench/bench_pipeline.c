// Pipeline figures: the demo's stages on the bundled twin, one whole run per
// sample (median of 5 after a warm-up): calibration, adaptation, the total.
#include "bench.h"
#include "pipeline_job.h"

#include <json.h>
#include <stdio.h>
#include <stdlib.h>

typedef struct figures {
    double calibrate, adapt, total;
} figures;

static double stage_seconds(json_object *r, int i)
{
    json_object *st, *s, *v;
    if (!json_object_object_get_ex(r, "stages", &st) || !(s = json_object_array_get_idx(st, (size_t)i)) ||
        !json_object_object_get_ex(s, "seconds", &v))
        return -1;
    return json_object_get_double(v);
}

static int one_run(figures *f)
{
    msyn_job job = msyn_default_job("bench");
    job.target = "models/data/twin/target.csv";
    job.emg = "models/data/twin/emg.csv";
    job.kinematics = "models/data/twin/kinematics.csv";
    job.out = "build/bench_pipeline";
    job.quiet = 1;
    if (msyn_job_run(&job) != 0)
        return -1;
    json_object *r = json_object_from_file("build/bench_pipeline/report.json"), *v;
    if (!r)
        return -1;
    f->calibrate = stage_seconds(r, 1);
    f->adapt = stage_seconds(r, 2);
    f->total = json_object_object_get_ex(r, "total_seconds", &v) ? json_object_get_double(v) : -1;
    json_object_put(r);
    return 0;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median5(double *v)
{
    qsort(v, 5, sizeof v[0], cmp);
    return v[2];
}

void bench_pipeline(void)
{
    figures f;
    double c[5], a[5], t[5];
    for (int i = -1; i < 5; i++) { // one warm-up, then five whole runs
        if (one_run(&f)) {
            fprintf(stderr, "bench_pipeline: the pipeline failed\n");
            return;
        }
        if (i >= 0)
            c[i] = f.calibrate, a[i] = f.adapt, t[i] = f.total;
    }
    bench_report("calibrate_seconds", median5(c), "s", "");
    bench_report("adapt_seconds", median5(a), "s", "");
    bench_report("pipeline_seconds", median5(t), "s", "<= 5 (demo <= 60)");
}
