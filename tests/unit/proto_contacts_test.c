/* partus.v1 CONTACTS blocks: what is encoded decodes to the same numbers through a whole frame
 * (zlib, chunking), the count is capped, and a block whose count disagrees with its length, or a
 * second one, is refused. */
#include "check.h"
#include "partus/proto_frame.h"

#include <string.h>

static ptp_contact contact_n(int i)
{
    return (ptp_contact){.body_a = (uint16_t)(i % 5), .body_b = (uint16_t)(i % 2 ? PTP_CONTACT_TISSUE | (i % 16) : 7),
                         .point = {0.001f * (float)i, -0.1f + 1e-4f * (float)i, 0.05f},
                         .normal = {0, 1, 0},
                         .force = 1000.0f / (float)(i + 1)};
}

/* Encodes n contacts after a pose block, packs (zlib, LWS-style headroom), reassembles, parses. */
static void round_trip(uint32_t n, int level)
{
    ptp_contact in[PTP_MAX_CONTACTS];
    for (uint32_t i = 0; i < n; i++) in[i] = contact_n((int)i);
    float pose[7] = {0.01f, 0.02f, 0.03f, 0, 0, 0, 1};
    ptp_buf payload = {0};
    CHECK_EQ_INT(ptp_put_poses(&payload, 1, pose), 0);
    CHECK_EQ_INT(ptp_put_contacts(&payload, n, in), 0);
    CHECK_EQ_INT(payload.len, 8 + 4 + 28 + 8 + 4 + (size_t)n * PTP_CONTACT_BYTES);
    ptp_frame_meta meta = {PTP_MSG_STATE, PTP_F_KEYFRAME, 1, 0.25, 3, 3};
    ptp_packed pk;
    CHECK_EQ_INT(ptp_pack(&meta, payload.data, payload.len, level, 16, &pk), 0);
    ptp_assembler a = {0};
    int rc = 0;
    for (size_t i = 0; i < pk.nmsg; i++) rc = ptp_assemble(&a, pk.data + pk.off[i], pk.len[i]);
    CHECK_EQ_INT(rc, 1);
    ptp_frame_view v;
    CHECK_EQ_INT(ptp_parse_payload(a.raw.data, a.raw.len, &v), 0);
    CHECK_EQ_INT(v.nbody, 1);
    CHECK_EQ_INT(v.ncontact, n);
    CHECK(v.contacts != NULL);
    for (uint32_t i = 0; i < v.ncontact; i++) {
        ptp_contact c;
        ptp_contact_at(v.contacts, i, &c);
        CHECK_EQ_INT(c.body_a, in[i].body_a);
        CHECK_EQ_INT(c.body_b, in[i].body_b);
        CHECK(memcmp(c.point, in[i].point, sizeof c.point) == 0);
        CHECK(memcmp(c.normal, in[i].normal, sizeof c.normal) == 0);
        CHECK(c.force == in[i].force);
    }
    ptp_assembler_free(&a);
    ptp_packed_free(&pk);
    ptp_buf_free(&payload);
}

static void contacts_round_trip(void)
{
    round_trip(3, 6);
    round_trip(PTP_MAX_CONTACTS, 6);
    round_trip(PTP_MAX_CONTACTS, -1);
}

/* No contact is an empty block, which still says "contacts: none" (unlike an absent block). */
static void empty_block_reads_as_none(void)
{
    ptp_buf b = {0};
    CHECK_EQ_INT(ptp_put_contacts(&b, 0, NULL), 0);
    ptp_frame_view v;
    CHECK_EQ_INT(ptp_parse_payload(b.data, b.len, &v), 0);
    CHECK_EQ_INT(v.ncontact, 0);
    CHECK(v.contacts != NULL);
    ptp_buf_free(&b);
    CHECK_EQ_INT(ptp_parse_payload(NULL, 0, &v), 0);
    CHECK(v.contacts == NULL);
}

static void count_over_the_cap_is_refused(void)
{
    ptp_contact in[PTP_MAX_CONTACTS + 1];
    for (int i = 0; i <= PTP_MAX_CONTACTS; i++) in[i] = contact_n(i);
    ptp_buf b = {0};
    CHECK_EQ_INT(ptp_put_contacts(&b, PTP_MAX_CONTACTS + 1, in), PTP_ERANGE);
    CHECK_EQ_INT(b.len, 0); /* nothing half-written */
    ptp_buf_free(&b);
}

static void malformed_contact_blocks_are_rejected(void)
{
    ptp_contact in[2] = {contact_n(0), contact_n(1)};
    ptp_buf b = {0};
    CHECK_EQ_INT(ptp_put_contacts(&b, 2, in), 0);
    ptp_frame_view v;
    b.data[8] = 3; /* count disagrees with the length */
    CHECK_EQ_INT(ptp_parse_payload(b.data, b.len, &v), PTP_EBLOCK);
    b.data[8] = 2;
    b.data[4] = (uint8_t)(b.data[4] - 4); /* length no longer a whole number of contacts */
    CHECK_EQ_INT(ptp_parse_payload(b.data, b.len - 4, &v), PTP_EBLOCK);
    b.data[4] = (uint8_t)(b.data[4] + 4);
    CHECK_EQ_INT(ptp_parse_payload(b.data, b.len, &v), 0);
    CHECK_EQ_INT(ptp_put_contacts(&b, 2, in), 0); /* two blocks are ambiguous */
    CHECK_EQ_INT(ptp_parse_payload(b.data, b.len, &v), PTP_EBLOCK);
    ptp_buf_free(&b);
}

CHECK_MAIN("proto_contacts", CASE(contacts_round_trip), CASE(empty_block_reads_as_none),
           CASE(count_over_the_cap_is_refused), CASE(malformed_contact_blocks_are_rejected))
