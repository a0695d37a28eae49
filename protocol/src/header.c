/* The fixed 48-byte frame header. */
#include "partus/proto_frame.h"

#include "le.h"

#include <math.h>

void ptp_header_write(const ptp_header *h, uint8_t out[PTP_HEADER_SIZE])
{
    out[0] = h->type;
    out[1] = h->flags;
    le_put16(out + 2, h->version);
    le_put32(out + 4, h->session);
    le_putf64(out + 8, h->sim_time);
    le_put64(out + 16, h->seq);
    le_put64(out + 24, h->base_seq);
    le_put32(out + 32, h->raw_len);
    le_put32(out + 36, h->total_len);
    le_put32(out + 40, h->chunk_offset);
    le_put32(out + 44, h->chunk_len);
}

int ptp_header_read(const uint8_t *msg, size_t len, ptp_header *h)
{
    if (len < PTP_HEADER_SIZE) return PTP_EHEADER;
    h->type = msg[0];
    h->flags = msg[1];
    h->version = le_get16(msg + 2);
    h->session = le_get32(msg + 4);
    h->sim_time = le_getf64(msg + 8);
    h->seq = le_get64(msg + 16);
    h->base_seq = le_get64(msg + 24);
    h->raw_len = le_get32(msg + 32);
    h->total_len = le_get32(msg + 36);
    h->chunk_offset = le_get32(msg + 40);
    h->chunk_len = le_get32(msg + 44);
    if (h->version != PTP_VERSION) return PTP_EVERSION;
    if (h->type != PTP_MSG_STATE || (h->flags & ~(PTP_F_KEYFRAME | PTP_F_ZLIB)) != 0)
        return PTP_EHEADER;
    if (!isfinite(h->sim_time) || h->base_seq > h->seq) return PTP_EHEADER;
    if (h->raw_len > PTP_MAX_FRAME || h->total_len > PTP_MAX_FRAME) return PTP_ERANGE;
    if (!(h->flags & PTP_F_ZLIB) && h->total_len != h->raw_len) return PTP_EHEADER;
    if (len - PTP_HEADER_SIZE != h->chunk_len || h->chunk_len > PTP_CHUNK_PAYLOAD) return PTP_ECHUNK;
    if ((uint64_t)h->chunk_offset + h->chunk_len > h->total_len) return PTP_ECHUNK;
    return 0;
}

const char *ptp_decode_strerror(int err)
{
    switch (err) {
    case 0: return "ok";
    case PTP_EHEADER: return "malformed frame header";
    case PTP_EVERSION: return "unsupported protocol version";
    case PTP_ECHUNK: return "chunk out of order or out of bounds";
    case PTP_EINFLATE: return "payload does not inflate to the announced size";
    case PTP_EBLOCK: return "malformed payload block";
    case PTP_ENOMEM: return "out of memory";
    case PTP_ERANGE: return "value out of range";
    default: return "unknown error";
    }
}
