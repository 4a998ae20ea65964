// The throw atlas: one cell's fit (d 4 m, h 0.5 m, from the recorded throw),
// a plan from the bundled atlas without simulation, and its refinement
// (50 ms budget), each the median of several runs after a warm-up.
#include "bench.h"
#include "data_path.h"
#include "throw_atlas.h"
#include "twin_throw.h"

#include <stdio.h>

typedef struct atlas_bench {
    msyn_throw_atlas a;
    msyn_skel_throw s;
    msyn_atlas_options o;
    double refine_ms;
    int k;
} atlas_bench;

static double one_cell(void *arg)
{
    atlas_bench *b = arg;
    msyn_atlas_cell c;
    char err[256];
    if (msyn_throw_atlas_fit_cell(&b->s, &b->a, 4.0, 0.5, NULL, &b->o, &c, err, sizeof err)) {
        fprintf(stderr, "bench_atlas: %s\n", err);
        return -1;
    }
    return c.seconds;
}

// One plan to a target that moves along the reachable region each call.
static double one_plan(void *arg)
{
    atlas_bench *b = arg;
    msyn_thrower_place pl = {{0, 0, 0}, {0, 0, 1}};
    double T[3] = {2.2 + 0.03 * (b->k % 80), 0.5 + 0.01 * (b->k % 50), 0.2 + 0.01 * (b->k % 60)};
    b->k++;
    msyn_plan_options po = msyn_default_plan_options();
    if (b->refine_ms > 0)
        po.sim = &b->s, po.refine_ms = b->refine_ms;
    msyn_planned_throw p;
    char err[256];
    if (msyn_throw_plan(&b->a, &pl, T, &po, &p, err, sizeof err)) {
        fprintf(stderr, "bench_atlas: %s\n", err);
        return -1;
    }
    return b->refine_ms > 0 ? p.refine_ms : p.plan_us;
}

void bench_atlas(void)
{
    static atlas_bench b;
    char err[256], path[4096];
    if (msyn_skel_throw_init_twin(&b.s, err, sizeof err) ||
        msyn_data_path("throw_atlas.json", path, sizeof path, err, sizeof err) ||
        msyn_throw_atlas_read(path, &b.a, err, sizeof err)) {
        fprintf(stderr, "bench_atlas: %s\n", err);
        return;
    }
    b.o = msyn_default_atlas_options();
    bench_report("atlas_cell_seconds", bench_median(one_cell, &b, 5), "s",
                 "one cell's fit (4 m, 0.5 m high) <= 5 s");
    bench_report("throw_plan_us", bench_median(one_plan, &b, 101), "us",
                 "plan from the atlas, no simulation, <= 1000 us");
    b.refine_ms = 50;
    bench_report("throw_refine_ms", bench_median(one_plan, &b, 21), "ms",
                 "refinement within a 50 ms budget");
    msyn_skel_throw_free(&b.s);
    msyn_throw_atlas_free(&b.a);
}
