// 10 000 rollouts from one model (an optimizer's inner loop): snapshot the bench
// arm once, then restore, step 100 steps, restore again, and check that resident
// memory (/proc/self/statm, resident less file-backed) and, without the sanitizer, the heap in use do not grow.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "arm_muscles.h"
#include "bench_arm.h"
#include "muscle_layer.h"
#include "snapshot.h"

#if defined(__SANITIZE_ADDRESS__)
#define UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define UNDER_ASAN 1
#endif
#endif
#ifndef UNDER_ASAN
#define UNDER_ASAN 0
#endif

// ASan keeps freed blocks in quarantine, which grows RSS by itself; keep it out of the figure.
const char *__asan_default_options(void);
const char *__asan_default_options(void)
{
    return "quarantine_size_mb=0";
}

enum { ROLLOUTS = 10000, STEPS = 100, WARMUP = 200 };

// Resident memory not backed by files (statm: resident - shared), in kB: the
// heap, stacks and other anonymous pages; code pages touched late do not count.
static long resident_kb(void)
{
    FILE *fp = fopen("/proc/self/statm", "r");
    long size = 0, resident = 0, shared = 0;
    if (!fp)
        return -1;
    if (fscanf(fp, "%ld %ld %ld", &size, &resident, &shared) != 3)
        resident = -1;
    fclose(fp);
    return resident < 0 ? -1 : (resident - shared) * (sysconf(_SC_PAGESIZE) / 1024);
}

static size_t heap_in_use(void)
{
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
    return mallinfo2().uordblks;
#else
    return 0;
#endif
}

typedef struct rig {
    msyn_bench_arm arm;
    msyn_model *model;
    msyn_state *state;
    msyn_snapshot *snap;
} rig;

// One rollout: restore, STEPS steps under excitations that vary with the rollout.
static double rollout(rig *r, int k)
{
    msyn_snapshot_restore(r->snap, r->state);
    double u[MSYN_ARM_MUSCLES];
    for (int s = 0; s < STEPS; s++) {
        for (int i = 0; i < MSYN_ARM_MUSCLES; i++)
            u[i] = 0.5 + 0.5 * sin(0.05 * s + 0.7 * i + 1e-3 * k);
        msyn_set_excitations(r->state, u);
        if (msyn_apply(r->model, r->state, 0.001))
            return NAN;
        dWorldStep(r->arm.world, 0.001);
    }
    return dJointGetHingeAngle(r->arm.joint[1]);
}

static void rollouts_do_not_grow_memory(void **s)
{
    (void)s;
    rig r;
    assert_int_equal(msyn_bench_arm_create(&r.arm), 0);
    char err[256];
    r.model = msyn_arm_model_create(r.arm.joint, err, sizeof err);
    assert_non_null(r.model);
    r.state = msyn_state_create(r.model);
    assert_non_null(r.state);
    const double q[3] = {0.3, 0.6, 0.1};
    msyn_bench_arm_set_pose(&r.arm, q, NULL);
    r.snap = msyn_snapshot_create(r.arm.body, MSYN_BENCH_LINKS, r.model);
    assert_non_null(r.snap);
    msyn_snapshot_save(r.snap, r.state);

    // Warm up: ODE sizes its step arena and the allocator its pools on the first steps.
    double first = rollout(&r, 0);
    for (int k = 1; k < WARMUP; k++)
        rollout(&r, k);
    long rss0 = resident_kb();
    size_t heap0 = heap_in_use();
    assert_true(rss0 > 0);
    for (int k = 0; k < ROLLOUTS; k++)
        assert_false(isnan(rollout(&r, k == 0 ? 0 : WARMUP + k)));
    long rss1 = resident_kb();
    size_t heap1 = heap_in_use();
    // Restoring the snapshot really restarts the motion: rollout 0 again gives bit for bit the same.
    assert_true(rollout(&r, 0) == first);
    printf("rollout memory: %d rollouts x %d steps, anonymous resident %ld -> %ld kB (%+ld kB), heap in use "
           "%zu -> %zu B\n",
           ROLLOUTS, STEPS, rss0, rss1, rss1 - rss0, heap0, heap1);
    assert_true(rss1 - rss0 <= 256); // a few pages of slack (stdio, lazily touched stack)
    if (!UNDER_ASAN)
        assert_true(heap1 <= heap0 + 1024);

    msyn_snapshot_destroy(r.snap);
    msyn_state_destroy(r.state);
    msyn_model_destroy(r.model);
    msyn_bench_arm_destroy(&r.arm);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(rollouts_do_not_grow_memory)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
