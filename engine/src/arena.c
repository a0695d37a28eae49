#include "arena.h"

#include <assert.h>
#include <stdint.h>

void *arena_take(pt_data *d, size_t n)
{
    uintptr_t base = (uintptr_t)d->arena;
    uintptr_t at = (base + d->arena_top + 63) & ~(uintptr_t)63;
    size_t top = (size_t)(at - base) + n;
    assert(top <= d->arena_size && "arena too small: model_build_layout undersized it");
    d->arena_top = top;
    return (void *)at;
}
