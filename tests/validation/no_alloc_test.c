/* pt_step allocates nothing: this program replaces malloc and friends with counting
 * wrappers around glibc's and steps the neck bench 10,000 times. (Built without sanitizers,
 * which bring their own allocator.) */
#include "scene.h"

#include <stdatomic.h>
#include <stddef.h>

extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void *__libc_memalign(size_t, size_t);
extern void __libc_free(void *);

static atomic_long allocations;
static atomic_int counting;

void *malloc(size_t n)
{
    if (atomic_load(&counting)) atomic_fetch_add(&allocations, 1);
    return __libc_malloc(n);
}
void *calloc(size_t n, size_t s)
{
    if (atomic_load(&counting)) atomic_fetch_add(&allocations, 1);
    return __libc_calloc(n, s);
}
void *realloc(void *p, size_t n)
{
    if (atomic_load(&counting)) atomic_fetch_add(&allocations, 1);
    return __libc_realloc(p, n);
}
void *aligned_alloc(size_t a, size_t n)
{
    if (atomic_load(&counting)) atomic_fetch_add(&allocations, 1);
    return __libc_memalign(a, n);
}
void free(void *p) { __libc_free(p); }

static void ten_thousand_steps_allocate_nothing(void)
{
    char err[4096];
    pt_spec *s = pt_spec_load("assets/scenarios/neck-bench.json", err, sizeof err);
    CHECK_MSG(s != NULL, "%s", err);
    pt_model *m = s ? pt_compile(s, err, sizeof err) : NULL;
    if (!m) return;
    pt_data *d = pt_data_create(m);
    pt_step(m, d); /* warm-up outside the count (thread pools start lazily) */
    atomic_store(&counting, 1);
    for (int i = 0; i < 10000; i++) pt_step(m, d);
    atomic_store(&counting, 0);
    CHECK_EQ_INT(atomic_load(&allocations), 0);
    /* the counter itself works: compiling allocates */
    atomic_store(&counting, 1);
    pt_model *again = pt_compile(s, err, sizeof err);
    atomic_store(&counting, 0);
    CHECK(atomic_load(&allocations) > 0);
    pt_model_free(again);
    pt_data_free(d);
    pt_model_free(m);
    pt_spec_free(s);
}

CHECK_MAIN("no_alloc", CASE(ten_thousand_steps_allocate_nothing))
