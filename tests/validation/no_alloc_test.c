/* pt_step allocates nothing: this program replaces malloc and friends with counting
 * wrappers around glibc's and steps the neck bench 10,000 times. (Built without sanitizers,
 * which bring their own allocator.) */
#include "scene.h"

#include <stddef.h>

#include "alloc_count.h"

static void ten_thousand_steps_allocate_nothing(void)
{
    char err[4096];
    pt_spec *s = pt_spec_load("assets/scenarios/neck-bench.json", err, sizeof err);
    CHECK_MSG(s != NULL, "%s", err);
    pt_model *m = s ? pt_compile(s, err, sizeof err) : NULL;
    if (!m) return;
    pt_data *d = pt_data_create(m);
    pt_step(m, d); /* warm-up outside the count (thread pools start lazily) */
    atomic_store(&alloc_counting, 1);
    for (int i = 0; i < 10000; i++) pt_step(m, d);
    atomic_store(&alloc_counting, 0);
    CHECK_EQ_INT(atomic_load(&alloc_calls), 0);
    /* the counter itself works: compiling allocates */
    atomic_store(&alloc_counting, 1);
    pt_model *again = pt_compile(s, err, sizeof err);
    atomic_store(&alloc_counting, 0);
    CHECK(atomic_load(&alloc_calls) > 0);
    pt_model_free(again);
    pt_data_free(d);
    pt_model_free(m);
    pt_spec_free(s);
}

CHECK_MAIN("no_alloc", CASE(ten_thousand_steps_allocate_nothing))
