/* The network thread's side of the tissue displacement stream of one session: the tissue blocks
 * of each frame, built once per frame with ptp_tissue_track (SPEC.md 6: keyframes and deltas
 * against the current keyframe, one base_seq per frame), and the keyframe a client that lacks
 * it gets before a delta (late joiners, viewers that skipped the keyframe). */
#ifndef PARTUSD_TISSUE_STREAM_H
#define PARTUSD_TISSUE_STREAM_H

#include "frame_out.h"
#include "tissue_frame.h"

typedef struct {
    uint64_t layout;                          /* of the tracks (pd_tissue_frame.layout) */
    int n;
    ptp_tissue_track track[PTP_MAX_TISSUES];
    int force_key;                            /* the next frame is a keyframe */
    uint64_t built_seq;                       /* frame whose blocks are in `blocks`, 0 = none */
    uint64_t base_seq;                        /* its keyframe (= built_seq on keyframes) */
    ptp_buf blocks;                           /* TISSUE_KEY / TISSUE_DELTA blocks of built_seq */
    double key_time;                          /* sim time of the current keyframe */
    pd_frame *key;                            /* the current keyframe for catching up, once needed */
} pd_tissue_stream;

/* Frames between keyframes when no delta overflows: 2 s of frames. */
unsigned pd_tissue_key_interval(double frame_rate_hz);

/* Builds the tissue blocks of frame seq (sim time t) from f unless they are built already:
 * afterwards ts->blocks holds them and ts->base_seq is the frame's base_seq. 0, or -1 when out of
 * memory (the next frame is then a keyframe). */
int pd_tissue_stream_build(pd_tissue_stream *ts, const pd_tissue_frame *f, uint64_t seq, double t,
                           unsigned key_interval);

/* A frame holding the keyframe that frame base_seq's deltas refer to (tissue blocks only),
 * encoded on first use and kept; NULL when that keyframe is no longer the current one. */
pd_frame *pd_tissue_stream_keyframe(pd_tissue_stream *ts, uint64_t base_seq, unsigned session, int zlib_level,
                                    size_t pre);

/* Replay: a recorded frame that is a keyframe becomes the one to catch up from. */
void pd_tissue_stream_replayed(pd_tissue_stream *ts, pd_frame *f);

void pd_tissue_stream_free(pd_tissue_stream *ts);

#endif
