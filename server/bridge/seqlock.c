#include "seqlock.h"

#include <assert.h>
#include <string.h>
#include <time.h>

void ptb_slot_init(ptb_slot *s)
{
    atomic_init(&s->seq, 0);
    for (size_t i = 0; i < PTB_SLOT_BYTES / 8; i++) atomic_init(&s->words[i], 0);
}

void ptb_slot_write(ptb_slot *s, const void *data, size_t n)
{
    assert(n <= PTB_SLOT_BYTES);
    uint64_t w[PTB_SLOT_BYTES / 8] = {0};
    memcpy(w, data, n);
    size_t nw = (n + 7) / 8;
    uint32_t q = atomic_load_explicit(&s->seq, memory_order_relaxed);
    atomic_store_explicit(&s->seq, q + 1, memory_order_relaxed);
    /* The odd sequence must be visible before any word changes. */
    atomic_thread_fence(memory_order_release);
    for (size_t i = 0; i < nw; i++) atomic_store_explicit(&s->words[i], w[i], memory_order_relaxed);
    atomic_store_explicit(&s->seq, q + 2, memory_order_release);
}

/* One attempt: 0 and the version if no write overlapped it. */
static int attempt(ptb_slot *s, uint64_t *w, size_t nw, uint32_t *version)
{
    uint32_t q1 = atomic_load_explicit(&s->seq, memory_order_acquire);
    if (q1 & 1) return -1;
    for (size_t i = 0; i < nw; i++) w[i] = atomic_load_explicit(&s->words[i], memory_order_relaxed);
    /* The words must be read before the sequence is checked again. */
    atomic_thread_fence(memory_order_acquire);
    uint32_t q2 = atomic_load_explicit(&s->seq, memory_order_relaxed);
    if (q1 != q2) return -1;
    *version = q1 / 2;
    return 0;
}

#define TRIES 64

int ptb_slot_try_read(ptb_slot *s, void *out, size_t n, uint32_t *version)
{
    assert(n <= PTB_SLOT_BYTES);
    uint64_t w[PTB_SLOT_BYTES / 8];
    for (int i = 0; i < TRIES; i++) {
        if (attempt(s, w, (n + 7) / 8, version) == 0) {
            memcpy(out, w, n);
            return 0;
        }
    }
    return -1;
}

uint32_t ptb_slot_read(ptb_slot *s, void *out, size_t n)
{
    uint32_t v;
    /* A real-time reader spinning on the writer's core would never let it finish: sleep. */
    struct timespec pause = {0, 10000};
    while (ptb_slot_try_read(s, out, n, &v) < 0) nanosleep(&pause, NULL);
    return v;
}
