/* Growable byte buffer used by the encoders and the assembler. */
#include "partus/proto_frame.h"

#include <stdlib.h>

int ptp_buf_reserve(ptp_buf *b, size_t extra)
{
    if (extra > SIZE_MAX / 2 - b->len) return PTP_ENOMEM;
    if (b->len + extra <= b->cap) return 0;
    size_t cap = b->cap ? b->cap : 256;
    while (cap < b->len + extra) cap *= 2;
    uint8_t *p = realloc(b->data, cap);
    if (!p) return PTP_ENOMEM;
    b->data = p;
    b->cap = cap;
    return 0;
}

void ptp_buf_free(ptp_buf *b)
{
    free(b->data);
    b->data = NULL;
    b->len = b->cap = 0;
}
