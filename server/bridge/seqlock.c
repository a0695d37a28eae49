#include "seqlock.h"

#include <assert.h>
#include <string.h>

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

uint32_t ptb_slot_read(ptb_slot *s, void *out, size_t n)
{
    assert(n <= PTB_SLOT_BYTES);
    uint64_t w[PTB_SLOT_BYTES / 8];
    size_t nw = (n + 7) / 8;
    for (;;) {
        uint32_t q1 = atomic_load_explicit(&s->seq, memory_order_acquire);
        if (q1 & 1) continue;
        for (size_t i = 0; i < nw; i++) w[i] = atomic_load_explicit(&s->words[i], memory_order_relaxed);
        /* The words must be read before the sequence is checked again. */
        atomic_thread_fence(memory_order_acquire);
        uint32_t q2 = atomic_load_explicit(&s->seq, memory_order_relaxed);
        if (q1 == q2) {
            memcpy(out, w, n);
            return q1 / 2;
        }
    }
}
