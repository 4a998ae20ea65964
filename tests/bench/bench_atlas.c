// The throw atlas: one cell's fit (d 4 m, h 0.5 m, from the recorded throw),
// a plan from the bundled atlas without simulation, and its refinement
// (50 ms budget), each the median of several runs after a warm-up; and a
// reduced atlas (d 3..6.5 m, h 0..1 m, 24 cells, 60 rollouts per cell, 60 per burst fallback) built
// on 1 and 2 threads alternately, the speedup the ratio of the medians.
#include "bench.h"
#include "data_path.h"
#include "throw_atlas.h"
#include "twin_throw.h"

#include <stdio.h>

enum { ATLAS_REPS = 3 };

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

static int make_twin(void *ctx, msyn_skel_throw *s, char *err, size_t n)
{
    (void)ctx;
    return msyn_skel_throw_init_twin(s, err, n);
}

// The reduced atlas on `threads` (-1 on failure); its cells' shapes and
// errors into *sum (FNV-1a 64: a check that both thread counts did the same work).
static double build_seconds(int threads, unsigned long long *sum)
{
    msyn_atlas_options o = msyn_default_atlas_options();
    o.d0 = 3.0, o.d1 = 6.5, o.h0 = 0.0, o.h1 = 1.0, o.evals = 60, o.threads = threads;
    o.burst_evals = 60, o.burst_global_evals = 0; // bursts as cheap as the smooth fits
    msyn_throw_atlas a;
    char err[256];
    if (msyn_throw_atlas_build(make_twin, NULL, &o, &a, err, sizeof err)) {
        fprintf(stderr, "bench_atlas: %s\n", err);
        return -1;
    }
    double t = a.build_seconds;
    *sum = 14695981039346656037ull;
    for (int i = 0; i < a.nd * a.nh; i++) {
        const unsigned char *p = (const unsigned char *)&a.cell[i].shape;
        for (size_t k = 0; k < sizeof a.cell[i].shape; k++)
            *sum = (*sum ^ p[k]) * 1099511628211ull;
        p = (const unsigned char *)&a.cell[i].error;
        for (size_t k = 0; k < sizeof a.cell[i].error; k++)
            *sum = (*sum ^ p[k]) * 1099511628211ull;
    }
    msyn_throw_atlas_free(&a);
    return t;
}

static double median3(double *v)
{
    double a = v[0], b = v[1], c = v[2];
    return a > b ? (b > c ? b : a > c ? c : a) : (a > c ? a : b > c ? c : b);
}

// 1 vs 2 threads, alternately, in one run (the same cells: checked).
static void atlas_speedup(void)
{
    double one[ATLAS_REPS], two[ATLAS_REPS];
    unsigned long long c1, c2;
    for (int r = 0; r < ATLAS_REPS; r++) {
        one[r] = build_seconds(1, &c1), two[r] = build_seconds(2, &c2);
        if (one[r] < 0 || two[r] < 0)
            return;
        if (c1 != c2) {
            fprintf(stderr, "bench_atlas: 1 and 2 threads fitted different cells\n");
            return;
        }
    }
    bench_report("atlas_build_seconds_1thread", median3(one), "s", "24 cells, 60 rollouts each");
    bench_report("atlas_speedup_2threads", median3(one) / median3(two), "x", ">= 1.8");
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
    atlas_speedup();
}
