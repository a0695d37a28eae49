/* One frame -> zlib once -> messages of at most PTP_MAX_MESSAGE bytes, and back. */
#include "partus/proto_frame.h"

#include <stdlib.h>
#include <string.h>
#include <zlib.h>

int ptp_pack(const ptp_frame_meta *meta, const uint8_t *payload, size_t len, int level, size_t pre,
             ptp_packed *out)
{
    memset(out, 0, sizeof *out);
    if (len > PTP_MAX_FRAME) return PTP_ERANGE;
    const uint8_t *stored = payload;
    size_t stored_len = len;
    uint8_t *z = NULL;
    uint8_t flags = meta->flags & PTP_F_KEYFRAME;
    if (level >= 0) {
        uLongf zlen = compressBound((uLong)len);
        z = malloc(zlen);
        if (!z) return PTP_ENOMEM;
        if (compress2(z, &zlen, payload, (uLong)len, level) != Z_OK) { free(z); return PTP_ENOMEM; }
        stored = z;
        stored_len = zlen;
        flags |= PTP_F_ZLIB;
    }
    size_t nmsg = stored_len ? (stored_len + PTP_CHUNK_PAYLOAD - 1) / PTP_CHUNK_PAYLOAD : 1;
    out->data = malloc(nmsg * (pre + PTP_HEADER_SIZE) + stored_len);
    out->off = malloc(nmsg * sizeof *out->off);
    out->len = malloc(nmsg * sizeof *out->len);
    if (!out->data || !out->off || !out->len) { free(z); ptp_packed_free(out); return PTP_ENOMEM; }
    out->nmsg = nmsg;
    out->pre = pre;
    ptp_header h = {.type = meta->type, .flags = flags, .version = PTP_VERSION, .session = meta->session,
                    .sim_time = meta->sim_time, .seq = meta->seq, .base_seq = meta->base_seq,
                    .raw_len = (uint32_t)len, .total_len = (uint32_t)stored_len};
    size_t at = 0, done = 0;
    for (size_t i = 0; i < nmsg; i++) {
        size_t piece = stored_len - done < PTP_CHUNK_PAYLOAD ? stored_len - done : PTP_CHUNK_PAYLOAD;
        h.chunk_offset = (uint32_t)done;
        h.chunk_len = (uint32_t)piece;
        at += pre;
        out->off[i] = at;
        out->len[i] = PTP_HEADER_SIZE + piece;
        ptp_header_write(&h, out->data + at);
        if (piece) memcpy(out->data + at + PTP_HEADER_SIZE, stored + done, piece);
        at += PTP_HEADER_SIZE + piece;
        done += piece;
        out->bytes += out->len[i];
    }
    free(z);
    return 0;
}

void ptp_packed_free(ptp_packed *p)
{
    free(p->data);
    free(p->off);
    free(p->len);
    memset(p, 0, sizeof *p);
}

static int fail(ptp_assembler *a, int err)
{
    a->active = 0;
    a->stored.len = 0;
    return err;
}

int ptp_assemble(ptp_assembler *a, const uint8_t *msg, size_t len)
{
    ptp_header h;
    int rc = ptp_header_read(msg, len, &h);
    if (rc < 0) return fail(a, rc);
    if (h.chunk_offset == 0) {
        a->head = h;
        a->stored.len = 0;
        a->active = 1;
    } else if (!a->active || h.seq != a->head.seq || h.session != a->head.session ||
               h.total_len != a->head.total_len || h.raw_len != a->head.raw_len ||
               h.chunk_offset != a->stored.len) {
        return fail(a, PTP_ECHUNK);
    }
    if (ptp_buf_reserve(&a->stored, h.chunk_len) != 0) return fail(a, PTP_ENOMEM);
    memcpy(a->stored.data + a->stored.len, msg + PTP_HEADER_SIZE, h.chunk_len);
    a->stored.len += h.chunk_len;
    if (a->stored.len < a->head.total_len) {
        /* an empty chunk that does not finish the frame can never make progress */
        return h.chunk_len ? 0 : fail(a, PTP_ECHUNK);
    }
    a->active = 0;
    a->raw.len = 0;
    if (ptp_buf_reserve(&a->raw, a->head.raw_len + 1) != 0) return fail(a, PTP_ENOMEM);
    if (a->head.flags & PTP_F_ZLIB) {
        uLongf rlen = a->head.raw_len;
        if (uncompress(a->raw.data, &rlen, a->stored.data, (uLong)a->stored.len) != Z_OK ||
            rlen != a->head.raw_len)
            return fail(a, PTP_EINFLATE);
    } else if (a->head.raw_len) {
        memcpy(a->raw.data, a->stored.data, a->head.raw_len);
    }
    a->raw.len = a->head.raw_len;
    a->stored.len = 0;
    return 1;
}

void ptp_assembler_free(ptp_assembler *a)
{
    ptp_buf_free(&a->stored);
    ptp_buf_free(&a->raw);
    a->active = 0;
}
