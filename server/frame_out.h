/* An encoded frame shared by every viewer that sends it (reference counted, network thread only). */
#ifndef PARTUSD_FRAME_OUT_H
#define PARTUSD_FRAME_OUT_H

#include "partus/proto_frame.h"

typedef struct {
    int refs;
    uint64_t seq, base_seq; /* from its header: a keyframe has base_seq == seq */
    ptp_packed pk;          /* messages with LWS_PRE headroom */
} pd_frame;

/* Takes ownership of pk. NULL when out of memory (pk is then freed). */
pd_frame *pd_frame_new(ptp_packed *pk);
pd_frame *pd_frame_ref(pd_frame *f);
void pd_frame_unref(pd_frame *f);

#endif
