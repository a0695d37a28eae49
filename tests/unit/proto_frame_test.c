/* partus.v1 binary frames: the golden vectors decode to what their .json says and re-encode to
 * the same bytes; quantisation, deltas, chunking and every malformed input are rejected cleanly. */
#include "check.h"
#include "partus/proto_frame.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *vectors_dir(void)
{
    static char dir[512];
    const char *root = getenv("PARTUS_ROOT");
    snprintf(dir, sizeof dir, "%s/protocol/vectors", root ? root : ".");
    return dir;
}

typedef struct { uint8_t *msg[16]; size_t len[16]; size_t n; uint8_t *file; size_t size; } messages;

static int load_frames(const char *name, messages *m)
{
    char path[600];
    snprintf(path, sizeof path, "%s/%s.frames", vectors_dir(), name);
    memset(m, 0, sizeof *m);
    FILE *f = fopen(path, "rb");
    if (!f) return -1;
    fseek(f, 0, SEEK_END);
    m->size = (size_t)ftell(f);
    fseek(f, 0, SEEK_SET);
    m->file = malloc(m->size);
    if (fread(m->file, 1, m->size, f) != m->size) { fclose(f); return -1; }
    fclose(f);
    for (size_t at = 0; at + 4 <= m->size && m->n < 16;) {
        size_t l = m->file[at] | m->file[at + 1] << 8 | m->file[at + 2] << 16 | (size_t)m->file[at + 3] << 24;
        m->msg[m->n] = m->file + at + 4;
        m->len[m->n++] = l;
        at += 4 + l;
    }
    return 0;
}

static json_t *load_json(const char *name)
{
    char path[600];
    snprintf(path, sizeof path, "%s/%s.json", vectors_dir(), name);
    return json_load_file(path, 0, NULL);
}

static void check_values(const ptp_tissue_view *t, json_t *exp)
{
    json_t *vals = json_object_get(exp, "values");
    size_t n = 3 * (size_t)t->nnode;
    if (vals) {
        CHECK_EQ_INT(json_array_size(vals), n);
        for (size_t i = 0; i < n && i < json_array_size(vals); i++)
            CHECK_EQ_INT(ptp_i16_at(t->values, i), json_integer_value(json_array_get(vals, i)));
        return;
    }
    long long sum = 0, sumsq = 0;
    for (size_t i = 0; i < n; i++) {
        long long v = ptp_i16_at(t->values, i);
        sum += v;
        sumsq += v * v;
    }
    CHECK_EQ_INT(sum, json_integer_value(json_object_get(exp, "values_sum")));
    CHECK_EQ_INT(sumsq, json_integer_value(json_object_get(exp, "values_sumsq")));
    json_t *head = json_object_get(exp, "values_head");
    for (size_t i = 0; i < json_array_size(head); i++)
        CHECK_EQ_INT(ptp_i16_at(t->values, i), json_integer_value(json_array_get(head, i)));
}

/* Decodes one vector, compares with its description, re-encodes and compares the bytes. */
static void check_vector(const char *name)
{
    messages m;
    json_t *exp = load_json(name);
    CHECK_MSG(exp && load_frames(name, &m) == 0, "vector %s missing", name);
    if (!exp) return;
    CHECK_EQ_INT(m.n, json_integer_value(json_object_get(exp, "messages")));
    ptp_assembler a = {0};
    int rc = 0;
    for (size_t i = 0; i < m.n; i++) {
        CHECK(m.len[i] <= PTP_MAX_MESSAGE);
        rc = ptp_assemble(&a, m.msg[i], m.len[i]);
        CHECK_EQ_INT(rc, i + 1 == m.n ? 1 : 0);
    }
    json_t *h = json_object_get(exp, "header");
    CHECK_EQ_INT(a.head.type, json_integer_value(json_object_get(h, "type")));
    CHECK_EQ_INT(a.head.flags, json_integer_value(json_object_get(h, "flags")));
    CHECK_EQ_INT(a.head.session, json_integer_value(json_object_get(h, "session")));
    CHECK_EQ_INT(a.head.seq, json_integer_value(json_object_get(h, "seq")));
    CHECK_EQ_INT(a.head.base_seq, json_integer_value(json_object_get(h, "base_seq")));
    CHECK_EQ_INT(a.head.raw_len, json_integer_value(json_object_get(h, "raw_len")));
    CHECK(a.head.sim_time == json_number_value(json_object_get(h, "sim_time")));

    ptp_frame_view v;
    CHECK_EQ_INT(ptp_parse_payload(a.raw.data, a.raw.len, &v), 0);
    json_t *poses = json_object_get(exp, "poses");
    CHECK_EQ_INT(v.nbody, json_array_size(poses));
    for (size_t i = 0; i < v.nbody && i < json_array_size(poses); i++)
        for (size_t k = 0; k < 7; k++)
            CHECK(ptp_f32_at(v.poses, 7 * i + k) == (float)json_number_value(json_array_get(json_array_get(poses, i), k)));
    json_t *tissue = json_object_get(exp, "tissue");
    CHECK_EQ_INT(v.ntissue, json_array_size(tissue));
    for (size_t i = 0; i < v.ntissue && i < json_array_size(tissue); i++) {
        json_t *t = json_array_get(tissue, i);
        CHECK_EQ_INT(v.tissue[i].id, json_integer_value(json_object_get(t, "id")));
        CHECK_EQ_INT(v.tissue[i].nnode, json_integer_value(json_object_get(t, "nnode")));
        CHECK_EQ_INT(v.tissue[i].is_delta, json_is_true(json_object_get(t, "delta")));
        CHECK(v.tissue[i].quantum == (float)json_number_value(json_object_get(t, "quantum")));
        check_values(&v.tissue[i], t);
    }
    json_t *metrics = json_object_get(exp, "metrics");
    CHECK_EQ_INT(v.nmetric, json_array_size(metrics));
    for (size_t i = 0; i < v.nmetric; i++)
        CHECK(ptp_f32_at(v.metrics, i) == (float)json_number_value(json_array_get(metrics, i)));
    json_t *contacts = json_object_get(exp, "contacts");
    CHECK_EQ_INT(v.ncontact, json_array_size(contacts));
    ptp_contact *cs = calloc(v.ncontact + 1, sizeof *cs);
    for (size_t i = 0; i < v.ncontact && i < json_array_size(contacts); i++) {
        json_t *c = json_array_get(contacts, i);
        ptp_contact_at(v.contacts, i, &cs[i]);
        CHECK_EQ_INT(cs[i].body_a, json_integer_value(json_object_get(c, "body_a")));
        CHECK_EQ_INT(cs[i].body_b, json_integer_value(json_object_get(c, "body_b")));
        for (size_t k = 0; k < 3; k++) {
            CHECK(cs[i].point[k] == (float)json_number_value(json_array_get(json_object_get(c, "point"), k)));
            CHECK(cs[i].normal[k] == (float)json_number_value(json_array_get(json_object_get(c, "normal"), k)));
        }
        CHECK(cs[i].force == (float)json_number_value(json_object_get(c, "force")));
    }

    /* re-encode from the decoded content: the encoder is deterministic */
    ptp_buf payload = {0};
    float *pose = malloc(sizeof *pose * 7 * (v.nbody + 1));
    for (size_t i = 0; i < 7 * (size_t)v.nbody; i++) pose[i] = ptp_f32_at(v.poses, i);
    ptp_put_poses(&payload, v.nbody, pose);
    for (size_t i = 0; i < v.ntissue; i++) {
        int16_t *q = malloc(sizeof *q * 3 * v.tissue[i].nnode);
        for (size_t k = 0; k < 3 * (size_t)v.tissue[i].nnode; k++) q[k] = ptp_i16_at(v.tissue[i].values, k);
        ptp_put_tissue(&payload, v.tissue[i].is_delta, v.tissue[i].id, v.tissue[i].nnode, v.tissue[i].quantum, q);
        free(q);
    }
    if (v.nmetric) {
        float mv[64];
        for (size_t i = 0; i < v.nmetric && i < 64; i++) mv[i] = ptp_f32_at(v.metrics, i);
        ptp_put_metrics(&payload, v.nmetric, mv);
    }
    if (v.contacts) ptp_put_contacts(&payload, v.ncontact, cs);
    free(cs);
    CHECK_EQ_INT(payload.len, a.raw.len);
    CHECK(payload.len == a.raw.len && memcmp(payload.data, a.raw.data, a.raw.len) == 0);
    ptp_frame_meta meta = {a.head.type, a.head.flags, a.head.session, a.head.sim_time, a.head.seq, a.head.base_seq};
    ptp_packed pk;
    CHECK_EQ_INT(ptp_pack(&meta, payload.data, payload.len, (a.head.flags & PTP_F_ZLIB) ? 6 : -1, 16, &pk), 0);
    CHECK_EQ_INT(pk.nmsg, m.n);
    for (size_t i = 0; i < pk.nmsg && i < m.n; i++) {
        CHECK_EQ_INT(pk.len[i], m.len[i]);
        CHECK_MSG(pk.len[i] == m.len[i] && memcmp(pk.data + pk.off[i], m.msg[i], m.len[i]) == 0,
                  "%s message %zu differs from the golden bytes", name, i);
        CHECK(pk.off[i] >= 16);
    }
    ptp_packed_free(&pk);
    ptp_buf_free(&payload);
    free(pose);
    ptp_assembler_free(&a);
    free(m.file);
    json_decref(exp);
}

static void golden_poses(void) { check_vector("poses"); }
static void golden_stored(void) { check_vector("stored"); }
static void golden_tissue_key(void) { check_vector("tissue_key"); }
static void golden_tissue_delta(void) { check_vector("tissue_delta"); }
static void golden_chunked(void) { check_vector("chunked"); }
static void golden_contacts(void) { check_vector("contacts"); }

/* The delta vector applied to the keyframe vector gives the absolute values its .json lists. */
static void delta_applies_to_keyframe(void)
{
    messages mk, md;
    json_t *exp = load_json("tissue_delta");
    CHECK(exp && load_frames("tissue_key", &mk) == 0 && load_frames("tissue_delta", &md) == 0);
    if (!exp) return;
    ptp_assembler ak = {0}, ad = {0};
    CHECK_EQ_INT(ptp_assemble(&ak, mk.msg[0], mk.len[0]), 1);
    CHECK_EQ_INT(ptp_assemble(&ad, md.msg[0], md.len[0]), 1);
    CHECK_EQ_INT(ad.head.base_seq, ak.head.seq);
    ptp_frame_view vk, vd;
    ptp_parse_payload(ak.raw.data, ak.raw.len, &vk);
    ptp_parse_payload(ad.raw.data, ad.raw.len, &vd);
    json_t *abs = json_object_get(json_object_get(json_array_get(json_object_get(exp, "tissue"), 0), "absolute"), "values");
    for (size_t i = 0; i < 15; i++)
        CHECK_EQ_INT(ptp_i16_at(vk.tissue[0].values, i) + ptp_i16_at(vd.tissue[0].values, i),
                     json_integer_value(json_array_get(abs, i)));
    ptp_assembler_free(&ak);
    ptp_assembler_free(&ad);
    free(mk.file);
    free(md.file);
    json_decref(exp);
}

static void quantize_rounds_and_clamps(void)
{
    double d[6] = {0.0, 1.4e-5, -1.6e-5, 0.2, 0.5, NAN};
    int16_t q[6];
    CHECK_EQ_INT(ptp_quantize(d, 6, PTP_TISSUE_QUANTUM, q), 2);
    CHECK_EQ_INT(q[0], 0);
    CHECK_EQ_INT(q[1], 1);
    CHECK_EQ_INT(q[2], -2);
    CHECK_EQ_INT(q[3], 20000);
    CHECK_EQ_INT(q[4], 32767);
    CHECK_EQ_INT(q[5], -32767);
    /* every in-range value comes back within half a quantum */
    for (int i = 0; i < 4; i++) CHECK_NEAR(q[i] * PTP_TISSUE_QUANTUM, d[i], PTP_TISSUE_QUANTUM / 2 + 1e-12);
}

static void delta_out_of_range_is_refused(void)
{
    int16_t key[2] = {-30000, 5}, cur[2] = {30000, 6}, out[2] = {0, 0};
    CHECK_EQ_INT(ptp_delta(cur, key, 2, out), PTP_ERANGE);
    int16_t cur2[2] = {-29000, 4};
    CHECK_EQ_INT(ptp_delta(cur2, key, 2, out), 0);
    CHECK_EQ_INT(out[0], 1000);
    CHECK_EQ_INT(out[1], -1);
}

static int pack_poses(uint64_t seq, size_t nbody, int level, ptp_packed *pk)
{
    ptp_buf b = {0};
    float *pose = calloc(7 * nbody, sizeof *pose);
    for (size_t i = 0; i < nbody; i++) pose[7 * i + 6] = 1;
    ptp_put_poses(&b, (uint32_t)nbody, pose);
    ptp_frame_meta meta = {PTP_MSG_STATE, PTP_F_KEYFRAME, 1, 0.25, seq, seq};
    int rc = ptp_pack(&meta, b.data, b.len, level, 0, pk);
    free(pose);
    ptp_buf_free(&b);
    return rc;
}

static void malformed_headers_are_rejected(void)
{
    ptp_packed pk;
    CHECK_EQ_INT(pack_poses(1, 2, 6, &pk), 0);
    uint8_t msg[256];
    size_t n = pk.len[0];
    ptp_header h;
    memcpy(msg, pk.data + pk.off[0], n);
    CHECK_EQ_INT(ptp_header_read(msg, n, &h), 0);
    CHECK_EQ_INT(ptp_header_read(msg, 10, &h), PTP_EHEADER);
    CHECK_EQ_INT(ptp_header_read(msg, n - 1, &h), PTP_ECHUNK);  /* truncated */
    msg[2] = 9;
    CHECK_EQ_INT(ptp_header_read(msg, n, &h), PTP_EVERSION);
    memcpy(msg, pk.data + pk.off[0], n);
    msg[0] = 77;
    CHECK_EQ_INT(ptp_header_read(msg, n, &h), PTP_EHEADER);
    memcpy(msg, pk.data + pk.off[0], n);
    msg[1] |= 0x80;
    CHECK_EQ_INT(ptp_header_read(msg, n, &h), PTP_EHEADER);
    memcpy(msg, pk.data + pk.off[0], n);
    msg[24] = 2; /* base_seq beyond seq */
    CHECK_EQ_INT(ptp_header_read(msg, n, &h), PTP_EHEADER);
    memcpy(msg, pk.data + pk.off[0], n);
    msg[35] = 0x7f; /* raw length of 2 GiB */
    CHECK_EQ_INT(ptp_header_read(msg, n, &h), PTP_ERANGE);
    ptp_packed_free(&pk);
}

static void corrupt_payload_then_recovery(void)
{
    ptp_packed pk;
    CHECK_EQ_INT(pack_poses(5, 3, 6, &pk), 0);
    ptp_assembler a = {0};
    uint8_t msg[512];
    size_t n = pk.len[0];
    memcpy(msg, pk.data + pk.off[0], n);
    msg[PTP_HEADER_SIZE + 3] ^= 0x55; /* damage the zlib stream */
    CHECK(ptp_assemble(&a, msg, n) < 0);
    /* the assembler is usable again for the next good frame */
    CHECK_EQ_INT(ptp_assemble(&a, pk.data + pk.off[0], n), 1);
    ptp_frame_view v;
    CHECK_EQ_INT(ptp_parse_payload(a.raw.data, a.raw.len, &v), 0);
    CHECK_EQ_INT(v.nbody, 3);
    CHECK(ptp_f32_at(v.poses, 6) == 1.0f);
    ptp_assembler_free(&a);
    ptp_packed_free(&pk);
}

static void chunks_out_of_order_are_rejected(void)
{
    messages m;
    CHECK(load_frames("chunked", &m) == 0);
    CHECK(m.n >= 3);
    if (m.n < 3) return;
    ptp_assembler a = {0};
    CHECK_EQ_INT(ptp_assemble(&a, m.msg[1], m.len[1]), PTP_ECHUNK); /* no first chunk yet */
    CHECK_EQ_INT(ptp_assemble(&a, m.msg[0], m.len[0]), 0);
    CHECK_EQ_INT(ptp_assemble(&a, m.msg[2], m.len[2]), PTP_ECHUNK); /* skipped one */
    for (size_t i = 0; i < m.n; i++) CHECK_EQ_INT(ptp_assemble(&a, m.msg[i], m.len[i]), i + 1 == m.n);
    ptp_assembler_free(&a);
    free(m.file);
}

static void malformed_blocks_are_rejected(void)
{
    ptp_buf b = {0};
    float pose[7] = {0, 0, 0, 0, 0, 0, 1};
    ptp_put_poses(&b, 1, pose);
    ptp_frame_view v;
    CHECK_EQ_INT(ptp_parse_payload(b.data, b.len, &v), 0);
    CHECK_EQ_INT(ptp_parse_payload(b.data, b.len - 4, &v), PTP_EBLOCK); /* truncated */
    CHECK_EQ_INT(ptp_parse_payload(b.data, 5, &v), PTP_EBLOCK);
    b.data[8] = 2; /* pose count disagrees with the block length */
    CHECK_EQ_INT(ptp_parse_payload(b.data, b.len, &v), PTP_EBLOCK);
    b.data[8] = 1;
    /* an unknown block type is skipped, the poses after it still read */
    ptp_buf u = {0};
    ptp_buf_reserve(&u, 12 + b.len);
    uint8_t unknown[12] = {99, 0, 0, 0, 4, 0, 0, 0, 1, 2, 3, 4};
    memcpy(u.data, unknown, 12);
    memcpy(u.data + 12, b.data, b.len);
    u.len = 12 + b.len;
    CHECK_EQ_INT(ptp_parse_payload(u.data, u.len, &v), 0);
    CHECK_EQ_INT(v.nbody, 1);
    /* two pose blocks are ambiguous */
    ptp_put_poses(&b, 1, pose);
    CHECK_EQ_INT(ptp_parse_payload(b.data, b.len, &v), PTP_EBLOCK);
    ptp_buf_free(&u);
    ptp_buf_free(&b);
}

static void messages_never_exceed_64k(void)
{
    ptp_packed pk;
    CHECK_EQ_INT(pack_poses(1, 20000, -1, &pk), 0); /* 560 kB stored */
    CHECK(pk.nmsg >= 9);
    size_t total = 0;
    for (size_t i = 0; i < pk.nmsg; i++) {
        CHECK(pk.len[i] <= PTP_MAX_MESSAGE);
        total += pk.len[i] - PTP_HEADER_SIZE;
    }
    CHECK_EQ_INT(total, 8 + 4 + 20000 * 28);
    ptp_packed_free(&pk);
}

CHECK_MAIN("proto_frame", CASE(golden_poses), CASE(golden_stored), CASE(golden_tissue_key),
           CASE(golden_tissue_delta), CASE(golden_chunked), CASE(golden_contacts), CASE(delta_applies_to_keyframe),
           CASE(quantize_rounds_and_clamps), CASE(delta_out_of_range_is_refused),
           CASE(malformed_headers_are_rejected), CASE(corrupt_payload_then_recovery),
           CASE(chunks_out_of_order_are_rejected), CASE(malformed_blocks_are_rejected),
           CASE(messages_never_exceed_64k))
