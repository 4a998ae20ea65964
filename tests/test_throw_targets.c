// 200 seeded random targets inside the bundled atlas's reachable region
// (models/data/throw_atlas.json, the twin's throw): each planned from the atlas
// without and with refinement (50 ms wall-clock budget), each plan thrown by a
// character in a world of its own with a platform at the target's height.
// Prints the fraction within 10 cm and the distribution (median, 95th
// percentile, worst) of the landing error and of the plan and refinement
// times; asserts the landing fractions (no timed assertion: the times are
// make bench's throw_plan_us and throw_refine_ms). Under the sanitizers
// (MSYN_SANITIZED set by make SANITIZE=1 / TSAN=1 test), whose slowdown would
// eat a wall-clock budget, the first 20 targets only, each refinement held to
// its rollout budget alone so the run is the same whatever the speed.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "character.h"
#include "data_path.h"
#include "ode_world.h"
#include "throw_atlas.h"
#include "twin_throw.h"

enum { TARGETS = 200, SANITIZED_TARGETS = 20 };

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

// Median, 95th percentile and worst of v (sorted in place).
static void spread(const char *what, double *v, int n, double scale, const char *unit)
{
    qsort(v, (size_t)n, sizeof *v, cmp);
    print_message("%-34s median %8.3f, 95th %8.3f, worst %8.3f %s\n", what, scale * v[n / 2],
                  scale * v[(int)floor(0.95 * (n - 1))], scale * v[n - 1], unit);
}

// A uniform number in [0, 1) from a 64-bit LCG (the same on every machine).
static double uniform(uint64_t *s)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(*s >> 11) / 9007199254740992.0;
}

static double dist(const double *a, const double *b)
{
    return sqrt(pow(a[0] - b[0], 2) + pow(a[1] - b[1], 2) + pow(a[2] - b[2], 2));
}

static void random_targets(void **st)
{
    (void)st;
    char err[512], path[4096];
    msyn_throw_atlas a;
    assert_int_equal(msyn_data_path("throw_atlas.json", path, sizeof path, err, sizeof err), 0);
    assert_int_equal(msyn_throw_atlas_read(path, &a, err, sizeof err), 0);
    msyn_skel_throw s;
    assert_int_equal(msyn_skel_throw_init_twin(&s, err, sizeof err), 0);
    assert_int_equal(msyn_throw_atlas_check(&a, &s, path, err, sizeof err), 0);
    msyn_character_def def = msyn_default_character_def();
    msyn_character_def_set_throw(&def, &s);
    static double e0[TARGETS], e1[TARGETS], off[TARGETS], us[TARGETS], ms[TARGETS];
    int hit0 = 0, hit1 = 0, close = 0, n = 0, rollouts = 0, misses_low = 0;
    uint64_t seed = 15;
    const int sanitized = getenv("MSYN_SANITIZED") != NULL,
              targets = sanitized ? SANITIZED_TARGETS : TARGETS;
    double d1 = a.d0 + (a.nd - 1) * a.dstep, h1 = a.h0 + (a.nh - 1) * a.hstep;
    while (n < targets) {
        double d = a.d0 + (d1 - a.d0) * uniform(&seed), h = a.h0 + (h1 - a.h0) * uniform(&seed);
        double b = 2 * M_PI * uniform(&seed), psi, e;
        msyn_throw_shape sh;
        int reach;
        if (msyn_throw_atlas_interpolate(&a, d, h, &sh, &psi, &e, &reach) || !reach)
            continue; // outside the reachable region
        def.position[0] = 10 * uniform(&seed) - 5, def.position[1] = 10 * uniform(&seed) - 5;
        msyn_thrower_place pl = msyn_character_place(&def);
        double T[3] = {def.position[0] + d * cos(b), def.position[1] + d * sin(b), h}, L[3];
        msyn_planned_throw p;
        msyn_plan_options po = msyn_default_plan_options();
        assert_int_equal(msyn_throw_plan(&a, &pl, T, &po, &p, err, sizeof err), 0);
        msyn_ball_report rep;
        int rc = msyn_character_throw_plan(&def, &a, &p, T, L, &rep, err, sizeof err);
        if (rc == MSYN_EDIVERGED) { // it never came down to the target's height: a miss
            memcpy(L, rep.landing_point_world, sizeof L);
            misses_low++;
        } else
            assert_int_equal(rc, 0);
        us[n] = p.plan_us, e0[n] = dist(L, T), hit0 += e0[n] <= 0.1;
        po.sim = &s, po.refine_ms = sanitized ? 1e9 : 50;
        assert_int_equal(msyn_throw_plan(&a, &pl, T, &po, &p, err, sizeof err), 0);
        rc = msyn_character_throw_plan(&def, &a, &p, T, L, &rep, err, sizeof err);
        if (rc == MSYN_EDIVERGED) { // never came down to the target's height: a miss
            memcpy(L, rep.landing_point_world, sizeof L);
            print_message("refined plan %d (d %.2f m, h %.2f m, refined %d): %s\n", n, d, h,
                          p.refined, err);
        } else
            assert_int_equal(rc, 0);
        ms[n] = p.refine_ms, e1[n] = dist(L, T), hit1 += e1[n] <= 0.1, rollouts += p.rollouts;
        off[n] = rc ? INFINITY : dist(L, p.predicted_landing), close += off[n] <= 0.01;
        n++;
    }
    print_message("%d targets in the reachable region (seed 15): %.1f%% within 10 cm without "
                  "refinement, %.1f%% with (%s, %.2f rollouts on average); %.1f%% of the "
                  "refined throws land within 1 cm of the plan's prediction\n", n, 100.0 * hit0 / n,
                  100.0 * hit1 / n, sanitized ? "rollout budget only" : "50 ms",
                  (double)rollouts / n, 100.0 * close / n);
    print_message("%d unrefined throws never came down to their target's height (their error: "
                  "from where the ball landed)\n", misses_low);
    spread("landing error, no refinement", e0, n, 100, "cm");
    spread("landing error, refined", e1, n, 100, "cm");
    spread("refined: landing - prediction", off, n, 100, "cm");
    spread("plan time (no simulation)", us, n, 1, "us");
    spread("refinement time", ms, n, 1, "ms");
    assert_true(hit1 >= 0.98 * n);
    assert_true(close >= 0.98 * n);
    assert_true(hit0 >= 0.80 * n);
    msyn_skel_throw_free(&s);
    msyn_throw_atlas_free(&a);
}

int main(void)
{
    msyn_ode_init();
    const struct CMUnitTest tests[] = {cmocka_unit_test(random_targets)};
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    msyn_ode_close();
    return rc;
}
