/* Tissue blocks once per frame, and the keyframe to catch up from (tissue_stream.h). */
#include "tissue_stream.h"
#include "stats.h"

#include <string.h>

unsigned pd_tissue_key_interval(double frame_rate_hz)
{
    double n = 2.0 * frame_rate_hz;
    return n < 1 ? 1u : (unsigned)(n + 0.5);
}

static void drop_tracks(pd_tissue_stream *ts)
{
    for (int i = 0; i < ts->n; i++) ptp_tissue_track_free(&ts->track[i]);
    ts->n = 0;
    pd_frame_unref(ts->key);
    ts->key = NULL;
}

/* New tracks for another model's tissues: their first frame is a keyframe. */
static int new_tracks(pd_tissue_stream *ts, const pd_tissue_frame *f, unsigned key_interval)
{
    drop_tracks(ts);
    ts->layout = f->layout;
    for (int i = 0; i < f->n; i++) {
        if (ptp_tissue_track_init(&ts->track[i], (uint32_t)i, f->nnode[i], (float)PTP_TISSUE_QUANTUM, key_interval) != 0) {
            drop_tracks(ts);
            ts->layout = 0;
            return -1;
        }
        ts->n++;
    }
    return 0;
}

int pd_tissue_stream_build(pd_tissue_stream *ts, const pd_tissue_frame *f, uint64_t seq, double t,
                           unsigned key_interval)
{
    if (ts->built_seq == seq) return 0;
    ts->blocks.len = 0;
    ts->built_seq = seq;
    ts->base_seq = seq;
    if ((ts->layout != f->layout || ts->n != f->n) && new_tracks(ts, f, key_interval) < 0) return -1;
    if (!ts->n) return 0;
    int key = ts->force_key;
    for (int i = 0; i < ts->n; i++) key |= ptp_tissue_track_needs_key(&ts->track[i], f->disp + f->off[i]);
    for (int i = 0; i < ts->n; i++)
        if (ptp_tissue_track_put(&ts->track[i], &ts->blocks, seq, key) != 0) {
            /* some tracks may hold this frame as their keyframe already: start afresh */
            ts->blocks.len = 0;
            ts->force_key = 1;
            return -1;
        }
    ts->force_key = 0;
    if (key) {
        ts->key_time = t;
        pd_frame_unref(ts->key);
        ts->key = NULL;
    }
    ts->base_seq = ts->track[0].key_seq;
    return 0;
}

pd_frame *pd_tissue_stream_keyframe(pd_tissue_stream *ts, uint64_t base_seq, unsigned session, int zlib_level,
                                    size_t pre)
{
    if (ts->key && ts->key->seq == base_seq) return ts->key;
    if (!ts->n || ts->track[0].key_seq != base_seq) return NULL;
    ptp_buf payload = {0};
    for (int i = 0; i < ts->n; i++) {
        const ptp_tissue_track *t = &ts->track[i];
        if (ptp_put_tissue(&payload, 0, t->id, t->nnode, t->quantum, t->key) != 0) {
            ptp_buf_free(&payload);
            return NULL;
        }
    }
    ptp_frame_meta meta = {PTP_MSG_STATE, PTP_F_KEYFRAME, session, ts->key_time, base_seq, base_seq};
    ptp_packed pk;
    int rc = ptp_pack(&meta, payload.data, payload.len, zlib_level, pre, &pk);
    ptp_buf_free(&payload);
    if (rc != 0) return NULL;
    pd_frame_unref(ts->key);
    ts->key = pd_frame_new(&pk);
    if (ts->key) atomic_fetch_add(&pd_stat.frames_encoded, 1);
    return ts->key;
}

void pd_tissue_stream_replayed(pd_tissue_stream *ts, pd_frame *f)
{
    if (!f || f->seq != f->base_seq) return;
    pd_frame_unref(ts->key);
    ts->key = pd_frame_ref(f);
}

void pd_tissue_stream_free(pd_tissue_stream *ts)
{
    drop_tracks(ts);
    ptp_buf_free(&ts->blocks);
    memset(ts, 0, sizeof *ts);
}
