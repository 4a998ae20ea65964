// Throw synthesis: adapting the twin's C(t) (W fixed) and the release time so
// the ball lands 4 m ahead, one whole fit per sample (median of 5 after a warm-up).
#include "bench.h"
#include "twin_throw.h"

#include <stdio.h>
#include <stdlib.h>

static double one_fit(void *arg)
{
    msyn_skel_throw *s = arg;
    static msyn_skel_throw_result r;
    char err[256];
    double t0 = bench_now();
    if (msyn_skel_throw_fit(s, 4.0, NULL, &r, err, sizeof err)) {
        fprintf(stderr, "bench_throw: %s\n", err);
        return -1;
    }
    return bench_now() - t0;
}

void bench_throw(void)
{
    static msyn_skel_throw s;
    char err[256];
    if (msyn_skel_throw_init_twin(&s, err, sizeof err)) {
        fprintf(stderr, "bench_throw: %s\n", err);
        return;
    }
    bench_report("throw_synthesis_seconds", bench_median(one_fit, &s, 5), "s",
                 "one target (4 m), W fixed");
    msyn_skel_throw_free(&s);
}
