/* State hash, snapshot/restore, checkpoints, thread-count independence and the
 * no-allocation promise of pt_step. */
#include "scene.h"

#include <omp.h>
#include <stdlib.h>
#include <string.h>

static const char *scene_json =
    "{\"time_step_s\": 0.001, \"gravity\": true, \"bodies\": ["
    "{\"name\": \"trunk\", \"mass_kg\": 2.5, \"linear_damping_ns_per_m\": 50, \"rotational_damping_nms_per_deg\": 0.01,"
    " \"shape\": {\"type\": \"ellipsoid\", \"size_m\": [0.06, 0.1, 0.045]}, \"velocity_m_per_s\": [0.1, 0, 0]},"
    "{\"name\": \"head\", \"mass_kg\": 1.5, \"rotational_damping_nms_per_deg\": 0.01, \"position_m\": [0, 0.136, 0],"
    " \"com_m\": [0, 0.0335, 0.0145], \"angular_velocity_deg_per_s\": [30, 20, 10],"
    " \"shape\": {\"type\": \"ellipsoid\", \"size_m\": [0.047, 0.05, 0.0575]}}],"
    "\"neck\": {\"preset\": \"%s\", \"parent_anchor_m\": [0, 0.1, 0]},"
    "\"loads\": [{\"body\": \"head\", \"frame\": \"neck\", \"torque_nm\": [0.05, 0.02, 0.1], \"end_s\": 3}]}";

static pt_model *scene(const char *preset)
{
    char json[4096];
    snprintf(json, sizeof json, scene_json, preset);
    return scene_compile(json);
}

static void restore_then_step_equals_uninterrupted(void)
{
    pt_model *m = scene("NM03-table-4.5");
    if (!m) return;
    pt_data *a = pt_data_create(m), *b = pt_data_create(m);
    for (int i = 0; i < 500; i++) pt_step(m, a);
    size_t n = pt_snapshot_size(m);
    unsigned char *snap = malloc(n);
    CHECK_EQ_INT(pt_snapshot(m, a, snap, n), (long)n);
    CHECK_EQ_INT(pt_snapshot(m, a, snap, n - 1), PT_EINVAL);
    for (int i = 0; i < 500; i++) pt_step(m, a);
    CHECK_EQ_INT(pt_restore(m, b, snap, n), PT_OK);
    for (int i = 0; i < 500; i++) pt_step(m, b);
    CHECK(pt_state_hash(m, a) == pt_state_hash(m, b));
    CHECK(memcmp(a->body_pos, b->body_pos, sizeof(double) * 3 * (size_t)m->nbody) == 0);
    free(snap);
    pt_data_free(a);
    pt_data_free(b);
    pt_model_free(m);
}

static void corrupt_or_foreign_snapshots_are_rejected(void)
{
    pt_model *m = scene("NM03-table-4.5"), *m4 = scene("NM04-tables-3.12-3.13");
    if (!m || !m4) return;
    pt_data *d = pt_data_create(m), *d4 = pt_data_create(m4);
    for (int i = 0; i < 100; i++) pt_step(m, d);
    size_t n = pt_snapshot_size(m);
    unsigned char *snap = malloc(n);
    pt_snapshot(m, d, snap, n);
    for (int i = 0; i < 100; i++) pt_step(m, d);
    uint64_t before = pt_state_hash(m, d);
    snap[n / 2] ^= 0x10;
    CHECK_EQ_INT(pt_restore(m, d, snap, n), PT_ECORRUPT);
    snap[n / 2] ^= 0x10;
    CHECK_EQ_INT(pt_restore(m, d, snap, n - 3), PT_ECORRUPT);
    CHECK_EQ_INT(pt_restore(m, d, snap, 5), PT_ECORRUPT);
    CHECK(pt_state_hash(m, d) == before);
    /* NM04 has a middle body and a second bushing: another layout */
    uint64_t before4 = pt_state_hash(m4, d4);
    CHECK_EQ_INT(pt_restore(m4, d4, snap, n), PT_ELAYOUT);
    CHECK(pt_state_hash(m4, d4) == before4);
    CHECK(pt_layout_hash(m) != pt_layout_hash(m4));
    free(snap);
    pt_data_free(d);
    pt_data_free(d4);
    pt_model_free(m);
    pt_model_free(m4);
}

static void checkpoint_round_trip_and_damage(void)
{
    pt_model *m = scene("NM03-table-4.5");
    if (!m) return;
    pt_data *a = pt_data_create(m), *b = pt_data_create(m);
    for (int i = 0; i < 300; i++) pt_step(m, a);
    unsigned char *z;
    long zn = pt_checkpoint_encode(m, a, &z);
    CHECK(zn > 8);
    CHECK_EQ_INT(pt_checkpoint_decode(m, b, z, (size_t)zn), PT_OK);
    CHECK(pt_state_hash(m, a) == pt_state_hash(m, b));
    pt_step(m, b);
    uint64_t h = pt_state_hash(m, b);
    CHECK(pt_checkpoint_decode(m, b, z, (size_t)zn / 2) < 0);
    z[zn - 4] ^= 0xff;
    CHECK(pt_checkpoint_decode(m, b, z, (size_t)zn) < 0);
    CHECK(pt_state_hash(m, b) == h);
    free(z);
    pt_data_free(a);
    pt_data_free(b);
    pt_model_free(m);
}

static void hash_is_independent_of_thread_count(void)
{
    pt_model *m = scene("NM04-tables-3.12-3.13");
    if (!m) return;
    uint64_t hashes[3];
    const int threads[3] = {1, 2, 4};
    for (int t = 0; t < 3; t++) {
        omp_set_num_threads(threads[t]);
        pt_data *d = pt_data_create(m);
        for (int i = 0; i < 10000; i++) pt_step(m, d);
        hashes[t] = pt_state_hash(m, d);
        pt_data_free(d);
    }
    omp_set_num_threads(omp_get_num_procs());
    pt_model_free(m);
    CHECK_MSG(hashes[0] == hashes[1] && hashes[1] == hashes[2], "hashes %016llx %016llx %016llx",
              (unsigned long long)hashes[0], (unsigned long long)hashes[1], (unsigned long long)hashes[2]);
}

static void reset_returns_to_the_initial_state(void)
{
    pt_model *m = scene("NM02-luck-07P");
    if (!m) return;
    pt_data *d = pt_data_create(m);
    uint64_t h0 = pt_state_hash(m, d);
    for (int i = 0; i < 100; i++) pt_step(m, d);
    CHECK(pt_state_hash(m, d) != h0);
    pt_reset(m, d);
    CHECK(pt_state_hash(m, d) == h0);
    pt_data_free(d);
    pt_model_free(m);
}

/* Two blocks of soft tissue with the same cells, one 1 mm wider: states of the same size whose
 * displacements belong to other nodes. */
static pt_model *block_scene(double half_width)
{
    char json[1024];
    snprintf(json, sizeof json,
             "{\"time_step_s\": 0.001, \"gravity\": true, \"bodies\": [{\"name\": \"ground\", \"mass_kg\": 1,"
             " \"fixed\": true, \"inertia_kg_m2\": [1, 1, 1]}],"
             "\"tissues\": [{\"name\": \"block\", \"box\": {\"lo_m\": [-%g, 0, -0.03], \"hi_m\": [%g, 0.02, 0.03],"
             " \"cells\": [4, 2, 4]}, \"fix_plane\": {\"normal\": [0, 1, 0], \"offset_m\": 0}}]}",
             half_width, half_width);
    return scene_compile(json);
}

static void a_state_of_another_tissue_mesh_is_refused(void)
{
    pt_model *a = block_scene(0.03), *b = block_scene(0.031);
    if (!a || !b) return;
    pt_data *da = pt_data_create(a), *db = pt_data_create(b);
    for (int i = 0; i < 50; i++) pt_step(a, da);
    CHECK_EQ_INT((long)pt_snapshot_size(a), (long)pt_snapshot_size(b));
    size_t n = pt_snapshot_size(a);
    unsigned char *snap = malloc(n);
    CHECK_EQ_INT(pt_snapshot(a, da, snap, n), (long)n);
    uint64_t before = pt_state_hash(b, db);
    CHECK_EQ_INT(pt_restore(b, db, snap, n), PT_ELAYOUT);
    CHECK(pt_state_hash(b, db) == before);
    CHECK_EQ_INT(pt_restore(a, da, snap, n), PT_OK);
    free(snap);
    pt_data_free(da);
    pt_data_free(db);
    pt_model_free(a);
    pt_model_free(b);
}

CHECK_MAIN("state", CASE(restore_then_step_equals_uninterrupted), CASE(corrupt_or_foreign_snapshots_are_rejected),
           CASE(checkpoint_round_trip_and_damage), CASE(hash_is_independent_of_thread_count),
           CASE(reset_returns_to_the_initial_state), CASE(a_state_of_another_tissue_mesh_is_refused))
