// The thread pool: every index runs exactly once, on a worker in range, for
// any thread count; a run with more jobs than threads, with none, and many
// runs in a row on one pool; results written per index are the same bytes
// for 1, 2 and 8 threads.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdatomic.h>
#include <string.h>

#include "pool.h"

enum { JOBS = 1000 };

typedef struct count_ctx {
    atomic_int calls[JOBS];
    atomic_int bad_worker;
    int threads;
    double out[JOBS];
} count_ctx;

// Work whose result depends only on i: a short chaotic iteration.
static void job(size_t i, int worker, void *vctx)
{
    count_ctx *c = vctx;
    atomic_fetch_add(&c->calls[i], 1);
    if (worker < 0 || worker >= c->threads)
        atomic_fetch_add(&c->bad_worker, 1);
    double x = 0.1 + 0.8 * (double)i / JOBS;
    for (int k = 0; k < 2000; k++)
        x = 3.9 * x * (1.0 - x) + 1e-3 * sin((double)k);
    c->out[i] = x;
}

static void run_with(int threads, double *out, size_t n)
{
    static count_ctx c; // large: off the stack; each call resets it
    memset(&c, 0, sizeof c);
    char err[128];
    msyn_pool *p = msyn_pool_create(threads, err, sizeof err);
    assert_non_null(p);
    c.threads = msyn_pool_threads(p);
    assert_int_equal(c.threads, threads);
    for (int rep = 0; rep < 3; rep++) {
        for (size_t i = 0; i < JOBS; i++)
            atomic_store(&c.calls[i], 0);
        msyn_pool_run(p, n, job, &c);
        for (size_t i = 0; i < JOBS; i++)
            assert_int_equal(atomic_load(&c.calls[i]), i < n ? 1 : 0);
    }
    msyn_pool_run(p, 0, job, &c); // no jobs: returns at once
    assert_int_equal(atomic_load(&c.bad_worker), 0);
    msyn_pool_destroy(p);
    memcpy(out, c.out, sizeof c.out);
}

static void test_every_index_once_same_bytes(void **state)
{
    (void)state;
    static double one[JOBS], two[JOBS], eight[JOBS];
    run_with(1, one, JOBS);
    run_with(2, two, JOBS);
    run_with(8, eight, JOBS);
    assert_memory_equal(one, two, sizeof one);
    assert_memory_equal(one, eight, sizeof one);
}

static void test_fewer_jobs_than_threads(void **state)
{
    (void)state;
    static double out[JOBS];
    run_with(8, out, 3);
}

static void test_null_pool_runs_inline(void **state)
{
    (void)state;
    static count_ctx c;
    memset(&c, 0, sizeof c);
    c.threads = 1;
    msyn_pool_run(0, 10, job, &c);
    for (int i = 0; i < 10; i++)
        assert_int_equal(atomic_load(&c.calls[i]), 1);
    assert_int_equal(msyn_pool_threads(0), 1);
    assert_true(msyn_pool_default_threads() >= 1);
    msyn_pool_destroy(0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_index_once_same_bytes),
        cmocka_unit_test(test_fewer_jobs_than_threads),
        cmocka_unit_test(test_null_pool_runs_inline),
    };
    return cmocka_run_group_tests(tests, 0, 0);
}
