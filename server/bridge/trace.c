#include "trace.h"

#include <errno.h>
#include <string.h>
#include <time.h>

static void write_row(FILE *f, const ptb_trace_row *r)
{
    /* %.17g: a row read back (replay, tests) holds the very doubles the servo used. */
    fprintf(f, "%.6f,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%u,%.17g,%u,%u,%.6f,%d\n", r->t, r->device,
            r->pos[0], r->pos[1], r->pos[2], r->vel[0], r->vel[1], r->vel[2], r->force[0], r->force[1], r->force[2],
            r->gain, r->latch, r->energy, r->buttons, r->model_seq, r->age, r->pc);
}

static void drain(ptb_trace *t)
{
    for (int d = 0; d < PTB_MAX_DEVICES; d++) {
        ptb_trace_ring *g = &t->ring[d];
        uint64_t tail = atomic_load_explicit(&g->tail, memory_order_relaxed);
        uint64_t head = atomic_load_explicit(&g->head, memory_order_acquire);
        for (; tail != head; tail++) write_row(t->f, &g->rows[tail % PTB_TRACE_RING]);
        atomic_store_explicit(&g->tail, tail, memory_order_release);
    }
}

static void *writer(void *arg)
{
    ptb_trace *t = arg;
    struct timespec pause = {0, 10 * 1000 * 1000};
    while (atomic_load(&t->running)) {
        drain(t);
        nanosleep(&pause, NULL);
    }
    drain(t);
    return NULL;
}

int ptb_trace_open(ptb_trace *t, const char *path, char *err, size_t errsz)
{
    memset(t, 0, sizeof *t);
    t->f = fopen(path, "w");
    if (!t->f) {
        snprintf(err, errsz, "trace %s: %s", path, strerror(errno));
        return -1;
    }
    fprintf(t->f, "%s\n", PTB_TRACE_HEADER);
    atomic_init(&t->running, 1);
    int rc = pthread_create(&t->thread, NULL, writer, t);
    if (rc != 0) {
        fclose(t->f);
        t->f = NULL;
        snprintf(err, errsz, "trace %s: cannot start the writer: %s", path, strerror(rc));
        return -1;
    }
    return 0;
}

void ptb_trace_push(ptb_trace *t, const ptb_trace_row *row)
{
    ptb_trace_ring *g = &t->ring[row->device];
    uint64_t head = atomic_load_explicit(&g->head, memory_order_relaxed);
    uint64_t tail = atomic_load_explicit(&g->tail, memory_order_acquire);
    if (head - tail >= PTB_TRACE_RING) {
        atomic_fetch_add_explicit(&g->dropped, 1, memory_order_relaxed);
        return;
    }
    g->rows[head % PTB_TRACE_RING] = *row;
    atomic_store_explicit(&g->head, head + 1, memory_order_release);
}

uint64_t ptb_trace_close(ptb_trace *t)
{
    if (!t->f) return 0;
    atomic_store(&t->running, 0);
    pthread_join(t->thread, NULL);
    fclose(t->f);
    t->f = NULL;
    uint64_t dropped = 0;
    for (int d = 0; d < PTB_MAX_DEVICES; d++) dropped += atomic_load(&t->ring[d].dropped);
    return dropped;
}
