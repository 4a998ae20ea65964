// Worker threads wait on one condition variable for a new generation of jobs,
// then take indices from a shared counter until it passes n; the last worker
// to finish a generation wakes the caller.
#include "pool.h"

#include <pthread.h>
#include <stdlib.h>
#include <unistd.h>

#include "errors.h"
#include "ode_world.h"

typedef struct worker_arg {
    struct msyn_pool *pool;
    int worker;
} worker_arg;

struct msyn_pool {
    int threads;
    worker_arg *arg; // one per worker thread, owned by the pool (never freed by a worker)
    pthread_t *tid;
    pthread_mutex_t lock;
    pthread_cond_t start, done;
    unsigned long generation; // bumped by every run (and by destroy)
    int quit;
    // the current run
    msyn_pool_job fn;
    void *ctx;
    size_t n, next;
    int busy; // workers (other than the caller) still inside this run
};


int msyn_pool_default_threads(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > 1024 ? 1024 : (int)n;
}

int msyn_pool_threads(const msyn_pool *pool) { return pool ? pool->threads : 1; }

// Take indices until none are left (lock held on entry and exit).
static void take_jobs(msyn_pool *p, int worker)
{
    while (p->next < p->n) {
        size_t i = p->next++;
        pthread_mutex_unlock(&p->lock);
        p->fn(i, worker, p->ctx);
        pthread_mutex_lock(&p->lock);
    }
}

static void *worker_main(void *arg)
{
    worker_arg a = *(const worker_arg *)arg;
    msyn_pool *p = a.pool;
    msyn_ode_thread_init();
    pthread_mutex_lock(&p->lock);
    unsigned long seen = 0; // the generation at creation: a run started before
                            // this thread got here is still seen as new
    for (;;) {
        while (p->generation == seen && !p->quit)
            pthread_cond_wait(&p->start, &p->lock);
        if (p->quit)
            break;
        seen = p->generation;
        take_jobs(p, a.worker);
        if (--p->busy == 0)
            pthread_cond_signal(&p->done);
    }
    pthread_mutex_unlock(&p->lock);
    return 0;
}

msyn_pool *msyn_pool_create(int threads, char *err, size_t n)
{
    if (threads <= 0)
        threads = msyn_pool_default_threads();
    msyn_pool *p = calloc(1, sizeof *p);
    if (!p ||
        (threads > 1 && (!(p->tid = calloc((size_t)threads - 1, sizeof *p->tid)) ||
                         !(p->arg = calloc((size_t)threads - 1, sizeof *p->arg)))) ||
        msyn_ode_init() != 0) {
        if (p)
            free(p->tid), free(p->arg);
        free(p);
        msyn_fail(err, n, MSYN_ENOMEM, "thread pool: out of memory");
        return 0;
    }
    p->threads = 1;
    pthread_mutex_init(&p->lock, 0);
    pthread_cond_init(&p->start, 0);
    pthread_cond_init(&p->done, 0);
    for (int w = 1; w < threads; w++) {
        worker_arg *a = &p->arg[w - 1];
        a->pool = p;
        a->worker = w;
        if (pthread_create(&p->tid[w - 1], 0, worker_main, a) != 0) {
            msyn_pool_destroy(p);
            msyn_fail(err, n, MSYN_ENOMEM, "thread pool: cannot start thread %d of %d", w + 1,
                      threads);
            return 0;
        }
        p->threads++;
    }
    return p;
}

void msyn_pool_destroy(msyn_pool *p)
{
    if (!p)
        return;
    pthread_mutex_lock(&p->lock);
    p->quit = 1;
    pthread_cond_broadcast(&p->start);
    pthread_mutex_unlock(&p->lock);
    for (int w = 1; w < p->threads; w++)
        pthread_join(p->tid[w - 1], 0);
    pthread_cond_destroy(&p->start);
    pthread_cond_destroy(&p->done);
    pthread_mutex_destroy(&p->lock);
    free(p->tid);
    free(p->arg);
    free(p);
    msyn_ode_close();
}

void msyn_pool_run(msyn_pool *p, size_t n, msyn_pool_job fn, void *ctx)
{
    if (!p || p->threads == 1) {
        for (size_t i = 0; i < n; i++)
            fn(i, 0, ctx);
        return;
    }
    pthread_mutex_lock(&p->lock);
    p->fn = fn;
    p->ctx = ctx;
    p->n = n;
    p->next = 0;
    p->busy = p->threads - 1;
    p->generation++;
    pthread_cond_broadcast(&p->start);
    take_jobs(p, 0);
    while (p->busy > 0)
        pthread_cond_wait(&p->done, &p->lock);
    p->fn = 0;
    pthread_mutex_unlock(&p->lock);
}
