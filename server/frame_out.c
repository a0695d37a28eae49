#include "frame_out.h"

#include <stdlib.h>

pd_frame *pd_frame_new(ptp_packed *pk)
{
    pd_frame *f = malloc(sizeof *f);
    if (!f) {
        ptp_packed_free(pk);
        return NULL;
    }
    f->refs = 1;
    f->pk = *pk;
    ptp_header h;
    if (pk->nmsg && ptp_header_read(pk->data + pk->off[0], pk->len[0], &h) == 0) {
        f->seq = h.seq;
        f->base_seq = h.base_seq;
    } else {
        f->seq = f->base_seq = 0;
    }
    return f;
}

pd_frame *pd_frame_ref(pd_frame *f)
{
    if (f) f->refs++;
    return f;
}

void pd_frame_unref(pd_frame *f)
{
    if (f && --f->refs == 0) {
        ptp_packed_free(&f->pk);
        free(f);
    }
}
