#include "farm.h"

#include <pthread.h>
#include <stdlib.h>

typedef struct local {
    const size_t *todo;
    const msyn_farm *farm;
    pthread_mutex_t lock; // one commit at a time
    int stop;
} local;

static void run_one(size_t k, int worker, void *ctx)
{
    local *l = ctx;
    pthread_mutex_lock(&l->lock);
    int stop = l->stop;
    pthread_mutex_unlock(&l->lock);
    if (stop)
        return;
    size_t i = l->todo[k], len = 0;
    unsigned char *bytes = NULL;
    if (l->farm->run(i, worker, l->farm->ctx, &bytes, &len)) {
        free(bytes);
        bytes = NULL, len = 0;
    }
    pthread_mutex_lock(&l->lock);
    if (!l->stop) {
        int rc = l->farm->commit(i, bytes, len, bytes ? NULL : "the job made no result",
                                 l->farm->ctx);
        if (rc)
            l->stop = rc;
    }
    pthread_mutex_unlock(&l->lock);
    free(bytes);
}

int msyn_farm_local(msyn_pool *pool, const size_t *todo, size_t n, const msyn_farm *farm)
{
    local l = {.todo = todo, .farm = farm};
    pthread_mutex_init(&l.lock, NULL);
    msyn_pool_run(pool, n, run_one, &l);
    pthread_mutex_destroy(&l.lock);
    return l.stop;
}
