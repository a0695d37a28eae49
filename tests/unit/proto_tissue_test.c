/* Tissue keyframes and deltas: a receiver that holds the keyframe reconstructs every frame to
 * within half a quantum, whichever frames it skipped; keyframes come at the interval, on demand
 * and when a delta would overflow int16; a delta without its keyframe is refused. */
#include "check.h"
#include "partus/proto_frame.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define NNODE 50

static void displacement(double t, double *d)
{
    for (int i = 0; i < 3 * NNODE; i++) d[i] = 0.004 * sin(0.7 * t + 0.1 * i) + 0.0005 * i * t;
}

/* Encodes one frame (tissue only), packs and reassembles it, returns the parsed view. */
static int roundtrip(ptp_tissue_track *tr, uint64_t seq, const double *d, ptp_assembler *a, ptp_frame_view *v,
                     int *key)
{
    ptp_buf payload = {0};
    *key = ptp_tissue_track_needs_key(tr, d);
    if (ptp_tissue_track_put(tr, &payload, seq, *key) != 0) return -1;
    ptp_frame_meta meta = {PTP_MSG_STATE, (uint8_t)(*key ? PTP_F_KEYFRAME : 0), 1, 0.01 * (double)seq, seq,
                           tr->key_seq};
    ptp_packed pk;
    int rc = ptp_pack(&meta, payload.data, payload.len, 6, 0, &pk);
    ptp_buf_free(&payload);
    if (rc) return rc;
    rc = ptp_assemble(a, pk.data + pk.off[0], pk.len[0]);
    ptp_packed_free(&pk);
    if (rc != 1) return -1;
    return ptp_parse_payload(a->raw.data, a->raw.len, v);
}

static void receiver_reconstructs_every_frame(void)
{
    ptp_tissue_track tr = {0};
    CHECK_EQ_INT(ptp_tissue_track_init(&tr, 3, NNODE, (float)PTP_TISSUE_QUANTUM, 10), 0);
    ptp_assembler a = {0};
    int16_t key[3 * NNODE];
    uint64_t key_seq = 0;
    int keys = 0;
    double d[3 * NNODE];
    for (uint64_t seq = 1; seq <= 40; seq++) {
        displacement(0.05 * (double)seq, d);
        ptp_frame_view v;
        int is_key;
        CHECK_EQ_INT(roundtrip(&tr, seq, d, &a, &v, &is_key), 0);
        CHECK_EQ_INT(v.ntissue, 1);
        CHECK_EQ_INT(v.tissue[0].is_delta, !is_key);
        CHECK_EQ_INT(a.head.base_seq, is_key ? seq : key_seq);
        if (is_key) {
            keys++;
            key_seq = seq;
            for (int i = 0; i < 3 * NNODE; i++) key[i] = ptp_i16_at(v.tissue[0].values, (size_t)i);
        }
        /* a receiver that skips every odd frame still reads the even ones */
        if (seq % 2 && !is_key) continue;
        for (int i = 0; i < 3 * NNODE; i++) {
            int q = ptp_i16_at(v.tissue[0].values, (size_t)i) + (is_key ? 0 : key[i]);
            CHECK_NEAR(q * (double)v.tissue[0].quantum, d[i], 0.5 * PTP_TISSUE_QUANTUM * 1.001);
        }
    }
    CHECK_EQ_INT(keys, 4); /* frames 1, 11, 21, 31 */
    ptp_assembler_free(&a);
    ptp_tissue_track_free(&tr);
}

static void overflow_forces_a_keyframe(void)
{
    ptp_tissue_track tr = {0};
    CHECK_EQ_INT(ptp_tissue_track_init(&tr, 0, 1, (float)PTP_TISSUE_QUANTUM, 1000), 0);
    ptp_buf b = {0};
    double d[3] = {-0.3, 0, 0};
    CHECK_EQ_INT(ptp_tissue_track_needs_key(&tr, d), 1); /* none yet */
    CHECK_EQ_INT(ptp_tissue_track_put(&tr, &b, 1, 1), 0);
    d[0] = -0.29;
    CHECK_EQ_INT(ptp_tissue_track_needs_key(&tr, d), 0);
    CHECK_EQ_INT(ptp_tissue_track_put(&tr, &b, 2, 0), 0);
    d[0] = 0.3; /* 0.6 m from the keyframe: 60000 quanta */
    CHECK_EQ_INT(ptp_tissue_track_needs_key(&tr, d), 1);
    CHECK_EQ_INT(ptp_tissue_track_put(&tr, &b, 3, 0), PTP_ERANGE);
    CHECK_EQ_INT(ptp_tissue_track_put(&tr, &b, 3, 1), 0);
    CHECK_EQ_INT(tr.key_seq, 3);
    ptp_frame_view v;
    CHECK_EQ_INT(ptp_parse_payload(b.data, b.len, &v), 0);
    CHECK_EQ_INT(v.ntissue, 3);
    CHECK_EQ_INT(v.tissue[2].is_delta, 0);
    CHECK_EQ_INT(ptp_i16_at(v.tissue[2].values, 0), 30000);
    ptp_buf_free(&b);
    ptp_tissue_track_free(&tr);
}

static void bad_tracks_are_refused(void)
{
    ptp_tissue_track tr = {0};
    CHECK_EQ_INT(ptp_tissue_track_init(&tr, 0, 10, 0.0f, 10), PTP_ERANGE);
    CHECK_EQ_INT(ptp_tissue_track_init(&tr, 0, 10, 1e-5f, 0), PTP_ERANGE);
    CHECK_EQ_INT(ptp_tissue_track_init(&tr, 0, 10, 1e-5f, 5), 0);
    ptp_buf b = {0};
    CHECK_EQ_INT(ptp_tissue_track_put(&tr, &b, 1, 0), PTP_ERANGE); /* a delta before any keyframe */
    CHECK_EQ_INT(b.len, 0);
    ptp_tissue_track_free(&tr);
}

CHECK_MAIN("proto_tissue", CASE(receiver_reconstructs_every_frame), CASE(overflow_forces_a_keyframe),
           CASE(bad_tracks_are_refused))
