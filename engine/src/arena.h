/* Scratch memory for pt_step from the data's preallocated arena (after MuJoCo's
 * mj_markStack/mj_freeStack): take blocks, then release everything taken since a mark. */
#ifndef PARTUS_ARENA_H
#define PARTUS_ARENA_H

#include <stddef.h>
#include "partus/data.h"

/* 64-byte aligned block of n bytes; asserts when the model's arena_size is exceeded
 * (a sizing bug in the compiler, not a run-time condition). */
void *arena_take(pt_data *d, size_t n);

static inline size_t arena_mark(const pt_data *d) { return d->arena_top; }
static inline void arena_release(pt_data *d, size_t mark) { d->arena_top = mark; }

#endif
