/* Counting allocator for "allocates nothing" tests: included by exactly one file of a test
 * program, it replaces malloc and friends with wrappers around glibc's that count calls while
 * alloc_counting is set. (Such programs are built without sanitizers, which bring their own
 * allocator.) */
#ifndef PARTUS_ALLOC_COUNT_H
#define PARTUS_ALLOC_COUNT_H

#include <stdatomic.h>
#include <stddef.h>

extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void *__libc_memalign(size_t, size_t);
extern void __libc_free(void *);

static atomic_long alloc_calls;
static atomic_int alloc_counting;

void *malloc(size_t n)
{
    if (atomic_load(&alloc_counting)) atomic_fetch_add(&alloc_calls, 1);
    return __libc_malloc(n);
}
void *calloc(size_t n, size_t s)
{
    if (atomic_load(&alloc_counting)) atomic_fetch_add(&alloc_calls, 1);
    return __libc_calloc(n, s);
}
void *realloc(void *p, size_t n)
{
    if (atomic_load(&alloc_counting)) atomic_fetch_add(&alloc_calls, 1);
    return __libc_realloc(p, n);
}
void *aligned_alloc(size_t a, size_t n)
{
    if (atomic_load(&alloc_counting)) atomic_fetch_add(&alloc_calls, 1);
    return __libc_memalign(a, n);
}
void free(void *p) { __libc_free(p); }

#endif
