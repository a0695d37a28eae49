/* Payload blocks: an 8-byte block header (u16 type, u16 reserved, u32 body length) then the body,
 * padded with zeros to a multiple of 4 bytes so that typed views stay aligned. */
#include "partus/proto_frame.h"

#include "le.h"

#include <string.h>

#define BLOCK_HEAD 8

static uint8_t *block_begin(ptp_buf *b, uint16_t type, size_t body)
{
    size_t padded = (body + 3) & ~(size_t)3;
    if (body > PTP_MAX_FRAME || ptp_buf_reserve(b, BLOCK_HEAD + padded) != 0) return NULL;
    uint8_t *p = b->data + b->len;
    le_put16(p, type);
    le_put16(p + 2, 0);
    le_put32(p + 4, (uint32_t)body);
    memset(p + BLOCK_HEAD, 0, padded);
    b->len += BLOCK_HEAD + padded;
    return p + BLOCK_HEAD;
}

int ptp_put_poses(ptp_buf *b, uint32_t nbody, const float *pose)
{
    uint8_t *p = block_begin(b, PTP_BLOCK_POSES, 4 + (size_t)nbody * PTP_POSE_FLOATS * 4);
    if (!p) return PTP_ENOMEM;
    le_put32(p, nbody);
    for (size_t i = 0; i < (size_t)nbody * PTP_POSE_FLOATS; i++) le_putf32(p + 4 + 4 * i, pose[i]);
    return 0;
}

int ptp_put_tissue(ptp_buf *b, int is_delta, uint32_t tissue, uint32_t nnode, float quantum,
                   const int16_t *values)
{
    uint8_t *p = block_begin(b, is_delta ? PTP_BLOCK_TISSUE_DELTA : PTP_BLOCK_TISSUE_KEY,
                             12 + (size_t)nnode * 3 * 2);
    if (!p) return PTP_ENOMEM;
    le_put32(p, tissue);
    le_put32(p + 4, nnode);
    le_putf32(p + 8, quantum);
    for (size_t i = 0; i < (size_t)nnode * 3; i++) le_put16(p + 12 + 2 * i, (uint16_t)values[i]);
    return 0;
}

int ptp_put_metrics(ptp_buf *b, uint32_t n, const float *values)
{
    uint8_t *p = block_begin(b, PTP_BLOCK_METRICS, 4 + (size_t)n * 4);
    if (!p) return PTP_ENOMEM;
    le_put32(p, n);
    for (size_t i = 0; i < n; i++) le_putf32(p + 4 + 4 * i, values[i]);
    return 0;
}

int ptp_put_contacts(ptp_buf *b, uint32_t n, const ptp_contact *c)
{
    if (n > PTP_MAX_CONTACTS) return PTP_ERANGE;
    uint8_t *p = block_begin(b, PTP_BLOCK_CONTACTS, 4 + (size_t)n * PTP_CONTACT_BYTES);
    if (!p) return PTP_ENOMEM;
    le_put32(p, n);
    for (uint32_t i = 0; i < n; i++) {
        uint8_t *q = p + 4 + (size_t)i * PTP_CONTACT_BYTES;
        le_put16(q, c[i].body_a);
        le_put16(q + 2, c[i].body_b);
        for (int k = 0; k < 3; k++) le_putf32(q + 4 + 4 * k, c[i].point[k]);
        for (int k = 0; k < 3; k++) le_putf32(q + 16 + 4 * k, c[i].normal[k]);
        le_putf32(q + 28, c[i].force);
    }
    return 0;
}

void ptp_contact_at(const uint8_t *p, size_t i, ptp_contact *out)
{
    const uint8_t *q = p + i * PTP_CONTACT_BYTES;
    out->body_a = le_get16(q);
    out->body_b = le_get16(q + 2);
    for (int k = 0; k < 3; k++) out->point[k] = le_getf32(q + 4 + 4 * k);
    for (int k = 0; k < 3; k++) out->normal[k] = le_getf32(q + 16 + 4 * k);
    out->force = le_getf32(q + 28);
}

float ptp_f32_at(const uint8_t *p, size_t i) { return le_getf32(p + 4 * i); }
int16_t ptp_i16_at(const uint8_t *p, size_t i) { return (int16_t)le_get16(p + 2 * i); }

int ptp_parse_payload(const uint8_t *raw, size_t len, ptp_frame_view *v)
{
    memset(v, 0, sizeof *v);
    size_t at = 0;
    while (at < len) {
        if (len - at < BLOCK_HEAD) return PTP_EBLOCK;
        uint16_t type = le_get16(raw + at);
        uint32_t body = le_get32(raw + at + 4);
        size_t padded = ((size_t)body + 3) & ~(size_t)3;
        if (padded > len - at - BLOCK_HEAD) return PTP_EBLOCK;
        const uint8_t *p = raw + at + BLOCK_HEAD;
        switch (type) {
        case PTP_BLOCK_POSES:
            if (v->poses || body < 4 || (body - 4) / 28 != le_get32(p) || (body - 4) % 28) return PTP_EBLOCK;
            v->nbody = le_get32(p);
            v->poses = p + 4;
            break;
        case PTP_BLOCK_TISSUE_KEY:
        case PTP_BLOCK_TISSUE_DELTA: {
            if (v->ntissue == PTP_MAX_TISSUES || body < 12) return PTP_EBLOCK;
            uint32_t nnode = le_get32(p + 4);
            if ((body - 12) % 6 || (body - 12) / 6 != nnode) return PTP_EBLOCK;
            ptp_tissue_view *t = &v->tissue[v->ntissue++];
            t->id = le_get32(p);
            t->nnode = nnode;
            t->quantum = le_getf32(p + 8);
            if (!(t->quantum > 0)) return PTP_EBLOCK;
            t->is_delta = type == PTP_BLOCK_TISSUE_DELTA;
            t->values = p + 12;
            break;
        }
        case PTP_BLOCK_METRICS:
            if (v->metrics || body < 4 || (body - 4) % 4 || (body - 4) / 4 != le_get32(p)) return PTP_EBLOCK;
            v->nmetric = le_get32(p);
            v->metrics = p + 4;
            break;
        case PTP_BLOCK_CONTACTS:
            if (v->contacts || body < 4 || (body - 4) % PTP_CONTACT_BYTES ||
                (body - 4) / PTP_CONTACT_BYTES != le_get32(p))
                return PTP_EBLOCK;
            v->ncontact = le_get32(p);
            v->contacts = p + 4;
            break;
        default:
            break; /* a newer block this decoder does not know */
        }
        at += BLOCK_HEAD + padded;
    }
    return 0;
}
