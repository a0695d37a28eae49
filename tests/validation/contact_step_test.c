/* Contact inside pt_step: no allocation, snapshots carry the manifolds and friction springs
 * (restore then step equals stepping on), reset clears them, and the contact accessors check
 * their index. (Built without sanitizers: it replaces malloc with counting wrappers, tests/harness/alloc_count.h.) */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "partus/partus.h"

#include "alloc_count.h"

/* A box sliding and a head settling: both contact kinds, friction springs in use. */
static const char *SCENE =
    "{\"name\": \"contact-step\", \"time_step_s\": 0.001, \"gravity\": true,"
    " \"bodies\": ["
    "  {\"name\": \"pelvis\", \"mass_kg\": 10, \"fixed\": true, \"inertia_kg_m2\": [1, 1, 1]},"
    "  {\"name\": \"head\", \"mass_kg\": 1.5, \"position_m\": [0.003, 0.06, -0.002],"
    "   \"linear_damping_ns_per_m\": 5, \"orientation\": {\"axis\": [1, 0.2, 0], \"angle_deg\": 20},"
    "   \"shape\": {\"type\": \"ellipsoid\", \"size_m\": [0.047, 0.05, 0.0575]}},"
    "  {\"name\": \"block\", \"mass_kg\": 0.5, \"position_m\": [0.3, -0.099, 0], \"velocity_m_per_s\": [0.4, 0, 0.1],"
    "   \"shape\": {\"type\": \"box\", \"size_m\": [0.03, 0.02, 0.03]}}],"
    " \"contact\": {\"friction\": 0.3, \"meshes\": ["
    "   {\"body\": \"pelvis\", \"funnel\": {\"top_radius_m\": 0.08, \"bottom_radius_m\": 0.03, \"height_m\": 0.1,"
    "    \"segments\": 64, \"rings\": 16}},"
    "   {\"body\": \"pelvis\", \"position_m\": [0, -0.12, 0], \"grid\": {\"size_m\": [2, 0, 2], \"cells\": [9, 0, 9]}}]}}";

static pt_model *compile(void)
{
    char err[2048] = "";
    pt_spec *s = pt_spec_parse(SCENE, strlen(SCENE), err, sizeof err);
    CHECK_MSG(s != NULL, "spec: %s", err);
    if (!s) return NULL;
    pt_model *m = pt_compile(s, err, sizeof err);
    CHECK_MSG(m != NULL, "compile: %s", err);
    pt_spec_free(s);
    return m;
}

static void steps_allocate_nothing(void)
{
    pt_model *m = compile();
    if (!m) return;
    pt_data *d = pt_data_create(m);
    pt_step(m, d);
    atomic_store(&alloc_counting, 1);
    for (int i = 0; i < 2000; i++) pt_step(m, d);
    atomic_store(&alloc_counting, 0);
    CHECK_EQ_INT(atomic_load(&alloc_calls), 0);
    CHECK(pt_contact_count(m, d) > 0);
    pt_data_free(d);
    pt_model_free(m);
}

static void snapshot_carries_contacts(void)
{
    pt_model *m = compile();
    if (!m) return;
    pt_data *d = pt_data_create(m);
    for (int i = 0; i < 300; i++) pt_step(m, d);
    CHECK(pt_contact_count(m, d) > 0);
    size_t n = pt_snapshot_size(m);
    void *buf = malloc(n);
    CHECK(pt_snapshot(m, d, buf, n) > 0);
    for (int i = 0; i < 500; i++) pt_step(m, d);
    uint64_t straight = pt_state_hash(m, d);
    pt_contact first, again;
    memset(&first, 0, sizeof first); /* padding too, for the byte comparison below */
    memset(&again, 0, sizeof again);
    CHECK_EQ_INT(pt_contact_get(m, d, 0, &first), PT_OK);
    CHECK_EQ_INT(pt_restore(m, d, buf, n), PT_OK);
    for (int i = 0; i < 500; i++) pt_step(m, d);
    CHECK(pt_state_hash(m, d) == straight);
    CHECK_EQ_INT(pt_contact_get(m, d, 0, &again), PT_OK);
    CHECK(memcmp(&first, &again, sizeof first) == 0);
    /* Reset forgets every contact; out-of-range indices are refused. */
    pt_reset(m, d);
    CHECK_EQ_INT(pt_contact_count(m, d), 0);
    CHECK_EQ_INT(pt_contact_get(m, d, 0, &again), PT_ERANGE);
    CHECK_EQ_INT(pt_contact_get(m, d, -1, &again), PT_ERANGE);
    free(buf);
    pt_data_free(d);
    pt_model_free(m);
}

/* Each reported contact names its bodies and pushes body a away from body b. */
static void contacts_are_consistent(void)
{
    pt_model *m = compile();
    if (!m) return;
    pt_data *d = pt_data_create(m);
    for (int i = 0; i < 800; i++) pt_step(m, d);
    int head = pt_body_index(m, "head"), block = pt_body_index(m, "block"), pelvis = pt_body_index(m, "pelvis");
    int seen_head = 0, seen_block = 0;
    for (int i = 0; i < pt_contact_count(m, d); i++) {
        pt_contact c;
        CHECK_EQ_INT(pt_contact_get(m, d, i, &c), PT_OK);
        CHECK(c.body_b == pelvis && (c.body_a == head || c.body_a == block));
        seen_head += c.body_a == head;
        seen_block += c.body_a == block;
        double fn = c.force[0] * c.normal[0] + c.force[1] * c.normal[1] + c.force[2] * c.normal[2];
        CHECK(fn >= 0);
        CHECK_NEAR(c.normal[0] * c.normal[0] + c.normal[1] * c.normal[1] + c.normal[2] * c.normal[2], 1, 1e-12);
    }
    CHECK(seen_head > 0 && seen_block >= 4);
    pt_data_free(d);
    pt_model_free(m);
}

CHECK_MAIN("contact_step", CASE(steps_allocate_nothing), CASE(snapshot_carries_contacts), CASE(contacts_are_consistent))
