#include "farm_mpi.h"

#include <mpi.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

enum { TAG_JOB = 1, TAG_BEAT = 2, TAG_RESULT = 3, TAG_BYE = 4, TAG_VERDICT = 5 };

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// --- worker --------------------------------------------------------------

typedef struct running {
    const msyn_farm *farm;
    size_t job;
    unsigned char *bytes;
    size_t len;
    int rc;
    pthread_mutex_t lock;
    int done;
} running;

static void *run_thread(void *arg)
{
    running *r = arg;
    r->rc = r->farm->run(r->job, 0, r->farm->ctx, &r->bytes, &r->len);
    pthread_mutex_lock(&r->lock);
    r->done = 1;
    pthread_mutex_unlock(&r->lock);
    return NULL;
}

// Result message: job index (8 bytes), ok flag (8 bytes), the bytes.
static void send_result(size_t job, int ok, const unsigned char *bytes, size_t len)
{
    unsigned char *msg = malloc(16 + len);
    int64_t head[2] = {(int64_t)job, ok && msg};
    if (!msg)
        len = 0, msg = (unsigned char *)head;
    else {
        memcpy(msg, head, 16);
        if (len)
            memcpy(msg + 16, bytes, len);
    }
    MPI_Send(msg, (int)(16 + len), MPI_BYTE, 0, TAG_RESULT, MPI_COMM_WORLD);
    if (msg != (unsigned char *)head)
        free(msg);
}

// Runs jobs until told to stop (a negative job), says goodbye and waits for
// rank 0's verdict: 1 if some rank died (the caller must not wait in
// MPI_Finalize then), else 0.
static int worker(const msyn_farm *farm)
{
    for (;;) {
        int64_t job;
        MPI_Recv(&job, 1, MPI_INT64_T, 0, TAG_JOB, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (job < 0) {
            char bye = 0;
            MPI_Send(&bye, 1, MPI_BYTE, 0, TAG_BYE, MPI_COMM_WORLD);
            int64_t orphaned;
            MPI_Recv(&orphaned, 1, MPI_INT64_T, 0, TAG_VERDICT, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            return orphaned != 0;
        }
        running r = {.farm = farm, .job = (size_t)job};
        pthread_mutex_init(&r.lock, NULL);
        pthread_t th;
        int threaded = pthread_create(&th, NULL, run_thread, &r) == 0;
        if (!threaded)
            run_thread(&r);
        double last_beat = now();
        for (int done = !threaded; !done;) {
            usleep(20000);
            pthread_mutex_lock(&r.lock);
            done = r.done;
            pthread_mutex_unlock(&r.lock);
            if (!done && now() - last_beat >= 1.0) {
                char beat = 0;
                MPI_Send(&beat, 1, MPI_BYTE, 0, TAG_BEAT, MPI_COMM_WORLD);
                last_beat = now();
            }
        }
        if (threaded)
            pthread_join(th, NULL);
        pthread_mutex_destroy(&r.lock);
        send_result(r.job, r.rc == 0 && r.bytes, r.bytes, r.rc == 0 ? r.len : 0);
        free(r.bytes);
    }
}

// --- rank 0 --------------------------------------------------------------

typedef struct root {
    const msyn_farm *farm;
    const msyn_farm_mpi_options *opt;
    msyn_farm_mpi_report *report;
    int ranks;
    size_t *queue, q_head, q_tail; // positions into todo still to hand out
    const size_t *todo;
    int *losses;                   // per position: workers lost while running it
    long *busy;                    // per rank: position it runs, or -1
    double *heard;                 // per rank: last message
    int *alive;
    size_t done, n;
    int rc;
} root;

static void commit(root *s, size_t pos, const unsigned char *bytes, size_t len, const char *why)
{
    if (!s->rc)
        s->rc = s->farm->commit(s->todo[pos], bytes, len, why, s->farm->ctx);
    s->done++;
}

static void hand_out(root *s, int w)
{
    if (s->rc || s->q_head == s->q_tail)
        return;
    size_t pos = s->queue[s->q_head++];
    int64_t job = (int64_t)s->todo[pos];
    MPI_Send(&job, 1, MPI_INT64_T, w, TAG_JOB, MPI_COMM_WORLD);
    s->busy[w] = (long)pos;
    s->heard[w] = now();
}

// One message from a worker: a heartbeat, or a result to commit (then the next job).
static void receive(root *s, MPI_Status *st)
{
    int w = st->MPI_SOURCE, count;
    MPI_Get_count(st, MPI_BYTE, &count);
    unsigned char *msg = malloc(count > 0 ? (size_t)count : 1);
    MPI_Recv(msg, count, MPI_BYTE, w, st->MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    s->heard[w] = now();
    if (st->MPI_TAG == TAG_RESULT && s->alive[w] && s->busy[w] >= 0 && count >= 16) {
        int64_t head[2];
        memcpy(head, msg, 16);
        size_t pos = (size_t)s->busy[w];
        s->busy[w] = -1;
        if (head[0] == (int64_t)s->todo[pos])
            commit(s, pos, head[1] ? msg + 16 : NULL, head[1] ? (size_t)count - 16 : 0,
                   head[1] ? NULL : "the job made no result");
        hand_out(s, w);
    }
    free(msg);
}

// Workers silent too long with a job: dead. Their job goes back in the queue
// once; after a second loss it is committed as failed.
static void watch(root *s)
{
    for (int w = 1; w < s->ranks; w++) {
        if (!s->alive[w] || s->busy[w] < 0 || now() - s->heard[w] < s->opt->dead_after_s)
            continue;
        size_t pos = (size_t)s->busy[w];
        s->alive[w] = 0, s->busy[w] = -1;
        s->report->dead_workers++;
        char why[256];
        snprintf(why, sizeof why, "MPI rank %d died (silent for %.0f s) running job %zu", w,
                 s->opt->dead_after_s, s->todo[pos]);
        if (!s->opt->quiet)
            fprintf(stderr, "msyn-mpi: %s; %s\n", why,
                    s->losses[pos] ? "marked failed" : "re-issued");
        if (s->losses[pos]++) {
            commit(s, pos, NULL, 0, why);
        } else {
            s->queue[s->q_tail++] = pos;
            s->report->reissued++;
            for (int v = 1; v < s->ranks; v++) // an idle live worker takes it now
                if (s->alive[v] && s->busy[v] < 0) {
                    hand_out(s, v);
                    break;
                }
        }
    }
}

static int live_workers(const root *s)
{
    int k = 0;
    for (int w = 1; w < s->ranks; w++)
        k += s->alive[w];
    return k;
}

// No worker left: rank 0 runs the rest itself.
static void run_rest(root *s)
{
    while (!s->rc && s->q_head < s->q_tail) {
        size_t pos = s->queue[s->q_head++], len = 0;
        unsigned char *bytes = NULL;
        if (s->farm->run(s->todo[pos], 0, s->farm->ctx, &bytes, &len))
            free(bytes), bytes = NULL, len = 0;
        commit(s, pos, bytes, len, bytes ? NULL : "the job made no result");
        free(bytes);
    }
}

static int lead(root *s)
{
    for (int w = 1; w < s->ranks; w++)
        hand_out(s, w);
    while (s->done < s->n && !s->rc) {
        int flag;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (flag) {
            receive(s, &st);
            continue;
        }
        watch(s);
        if (!live_workers(s))
            run_rest(s);
        usleep(5000);
    }
    // stop every live worker and wait for its goodbye: one that does not say
    // it within dead_after_s (it died idle) is counted dead too
    int64_t stop = -1;
    int waiting = 0;
    for (int w = 1; w < s->ranks; w++)
        if (s->alive[w]) {
            MPI_Send(&stop, 1, MPI_INT64_T, w, TAG_JOB, MPI_COMM_WORLD);
            s->alive[w] = 2, waiting++;
        }
    for (double t0 = now(); waiting && now() - t0 < s->opt->dead_after_s;) {
        int flag;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (!flag) {
            usleep(5000);
            continue;
        }
        char buf[16];
        int count;
        MPI_Get_count(&st, MPI_BYTE, &count);
        unsigned char *msg = count > 16 ? malloc((size_t)count) : (unsigned char *)buf;
        MPI_Recv(msg, count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (msg != (unsigned char *)buf)
            free(msg);
        if (st.MPI_TAG == TAG_BYE && s->alive[st.MPI_SOURCE] == 2)
            s->alive[st.MPI_SOURCE] = 1, waiting--;
    }
    for (int w = 1; w < s->ranks; w++)
        if (s->alive[w] == 2) {
            s->report->dead_workers++;
            if (!s->opt->quiet)
                fprintf(stderr, "msyn-mpi: MPI rank %d died (no goodbye within %.0f s), idle\n", w,
                        s->opt->dead_after_s);
        }
    // the verdict to those that said goodbye: after a death nobody may wait
    // in MPI_Finalize (it would wait for the dead rank for ever)
    int64_t orphaned = s->report->dead_workers > 0;
    for (int w = 1; w < s->ranks; w++)
        if (s->alive[w] == 1)
            MPI_Send(&orphaned, 1, MPI_INT64_T, w, TAG_VERDICT, MPI_COMM_WORLD);
    return s->rc;
}

int msyn_farm_mpi(const size_t *todo, size_t n, const msyn_farm *farm,
                  const msyn_farm_mpi_options *opt, msyn_farm_mpi_report *report)
{
    int rank, ranks;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    memset(report, 0, sizeof *report);
    report->ranks = ranks;
    if (rank != 0) {
        report->dead_workers = worker(farm); // 1: some rank died (which, rank 0 knows)
        return 0;
    }
    if (ranks == 1)
        return msyn_farm_local(NULL, todo, n, farm);
    root s = {.farm = farm, .opt = opt, .report = report, .ranks = ranks, .todo = todo, .n = n,
              .queue = malloc(sizeof(size_t) * (2 * n + 1)), .losses = calloc(n + 1, sizeof(int)),
              .busy = malloc(sizeof(long) * (size_t)ranks),
              .heard = calloc((size_t)ranks, sizeof(double)),
              .alive = malloc(sizeof(int) * (size_t)ranks)};
    int rc = -1;
    if (s.queue && s.losses && s.busy && s.heard && s.alive) {
        for (size_t k = 0; k < n; k++)
            s.queue[s.q_tail++] = k;
        for (int w = 0; w < ranks; w++)
            s.busy[w] = -1, s.alive[w] = w > 0;
        rc = lead(&s);
    }
    free(s.queue), free(s.losses), free(s.busy), free(s.heard), free(s.alive);
    return rc;
}
