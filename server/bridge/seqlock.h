/* A latest-wins slot between one writer thread and any number of readers (a seqlock):
 * the writer never waits; a reader copies the newest complete value, retrying while a
 * write is in progress. The payload is held as atomic words so that the concurrent copy
 * is well defined in C11. Used for device states and force models between the servo, the
 * link thread and the simulation thread. */
#ifndef PTB_SEQLOCK_H
#define PTB_SEQLOCK_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

#define PTB_SLOT_BYTES 256

typedef struct {
    _Atomic uint32_t seq; /* odd while a write is in progress */
    _Atomic uint64_t words[PTB_SLOT_BYTES / 8];
} ptb_slot;

/* Zero sequence, empty payload. */
void ptb_slot_init(ptb_slot *s);

/* Publishes n bytes (n <= PTB_SLOT_BYTES). One writer per slot. */
void ptb_slot_write(ptb_slot *s, const void *data, size_t n);

/* Copies the newest n bytes into out and returns their version: 0 while nothing has been
 * written, then increasing by one per write. While a write is in progress it retries, sleeping
 * briefly after a few attempts so that a preempted writer can finish. */
uint32_t ptb_slot_read(ptb_slot *s, void *out, size_t n);

/* The same without ever waiting, for the servo: up to a few attempts, then -1 (out and
 * *version untouched) if a write was in progress throughout; 0 on success. */
int ptb_slot_try_read(ptb_slot *s, void *out, size_t n, uint32_t *version);

#endif
