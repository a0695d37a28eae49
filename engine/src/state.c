/* State hash, snapshots and checkpoints, all driven by the field table. */
#include "state_fields.h"
#include "partus/state.h"
#include "partus/error.h"

#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#define SNAPSHOT_MAGIC 0x31535450u /* "PTS1" little-endian */
#define SNAPSHOT_VERSION 1u

typedef struct {
    uint32_t magic;
    uint32_t version;
    uint64_t layout_hash;
    uint64_t payload_bytes;
    uint64_t checksum;      /* FNV-1a of the payload */
} snapshot_header;

static uint64_t fnv1a(uint64_t h, const void *p, size_t n)
{
    const unsigned char *c = p;
    for (size_t i = 0; i < n; i++) {
        h ^= c[i];
        h *= 1099511628211ULL;
    }
    return h;
}
#define FNV_OFFSET 1469598103934665603ULL

size_t pt_state_bytes(const pt_model *m)
{
    size_t n = 0;
#define SIZE_FIELD(type, name, count) n += sizeof(type) * (size_t)(count);
    PT_STATE_SCALARS(SIZE_FIELD)
    PT_STATE_ARRAYS(SIZE_FIELD)
#undef SIZE_FIELD
    return n;
}

void pt_state_save(const pt_model *m, const pt_data *d, unsigned char *buf)
{
    size_t at = 0;
#define SAVE_SCALAR(type, name, count) memcpy(buf + at, &d->name, sizeof(type)); at += sizeof(type);
#define SAVE_ARRAY(type, name, count) memcpy(buf + at, d->name, sizeof(type) * (size_t)(count)); at += sizeof(type) * (size_t)(count);
    PT_STATE_SCALARS(SAVE_SCALAR)
    PT_STATE_ARRAYS(SAVE_ARRAY)
#undef SAVE_SCALAR
#undef SAVE_ARRAY
}

void pt_state_load(const pt_model *m, pt_data *d, const unsigned char *buf)
{
    size_t at = 0;
#define LOAD_SCALAR(type, name, count) memcpy(&d->name, buf + at, sizeof(type)); at += sizeof(type);
#define LOAD_ARRAY(type, name, count) memcpy(d->name, buf + at, sizeof(type) * (size_t)(count)); at += sizeof(type) * (size_t)(count);
    PT_STATE_SCALARS(LOAD_SCALAR)
    PT_STATE_ARRAYS(LOAD_ARRAY)
#undef LOAD_SCALAR
#undef LOAD_ARRAY
}

uint64_t pt_state_hash(const pt_model *m, const pt_data *d)
{
    uint64_t h = FNV_OFFSET;
#define HASH_SCALAR(type, name, count) h = fnv1a(h, &d->name, sizeof(type));
#define HASH_ARRAY(type, name, count) h = fnv1a(h, d->name, sizeof(type) * (size_t)(count));
    PT_STATE_SCALARS(HASH_SCALAR)
    PT_STATE_ARRAYS(HASH_ARRAY)
#undef HASH_SCALAR
#undef HASH_ARRAY
    return h;
}

uint64_t pt_layout_hash(const pt_model *m) { return m->layout_hash; }

size_t pt_snapshot_size(const pt_model *m) { return sizeof(snapshot_header) + pt_state_bytes(m); }

long pt_snapshot(const pt_model *m, const pt_data *d, void *buf, size_t bufsz)
{
    size_t payload = pt_state_bytes(m);
    if (!buf || bufsz < sizeof(snapshot_header) + payload) return PT_EINVAL;
    unsigned char *p = (unsigned char *)buf + sizeof(snapshot_header);
    pt_state_save(m, d, p);
    snapshot_header h = {SNAPSHOT_MAGIC, SNAPSHOT_VERSION, m->layout_hash, payload, fnv1a(FNV_OFFSET, p, payload)};
    memcpy(buf, &h, sizeof h);
    return (long)(sizeof h + payload);
}

int pt_restore(const pt_model *m, pt_data *d, const void *buf, size_t len)
{
    snapshot_header h;
    if (!buf || len < sizeof h) return PT_ECORRUPT;
    memcpy(&h, buf, sizeof h);
    if (h.magic != SNAPSHOT_MAGIC || h.version != SNAPSHOT_VERSION) return PT_ECORRUPT;
    if (h.layout_hash != m->layout_hash || h.payload_bytes != pt_state_bytes(m)) return PT_ELAYOUT;
    if (len != sizeof h + h.payload_bytes) return PT_ECORRUPT;
    const unsigned char *p = (const unsigned char *)buf + sizeof h;
    if (fnv1a(FNV_OFFSET, p, h.payload_bytes) != h.checksum) return PT_ECORRUPT;
    pt_state_load(m, d, p);
    return PT_OK;
}

long pt_checkpoint_encode(const pt_model *m, const pt_data *d, unsigned char **out)
{
    *out = NULL;
    size_t raw_n = pt_snapshot_size(m);
    unsigned char *raw = malloc(raw_n);
    uLongf zn = compressBound((uLong)raw_n) + 8;
    unsigned char *z = malloc(zn);
    if (!raw || !z) {
        free(raw);
        free(z);
        return PT_ENOMEM;
    }
    pt_snapshot(m, d, raw, raw_n);
    /* 8-byte prefix: the raw size, so the decoder can size its buffer before inflating */
    uint64_t n64 = raw_n;
    memcpy(z, &n64, 8);
    uLongf body = zn - 8;
    int rc = compress2(z + 8, &body, raw, (uLong)raw_n, 6);
    free(raw);
    if (rc != Z_OK) {
        free(z);
        return PT_EIO;
    }
    *out = z;
    return (long)(body + 8);
}

int pt_checkpoint_decode(const pt_model *m, pt_data *d, const void *buf, size_t len)
{
    uint64_t n64;
    if (!buf || len < 8) return PT_ECORRUPT;
    memcpy(&n64, buf, 8);
    if (n64 != pt_snapshot_size(m)) return n64 > 16 && n64 < (1u << 30) ? PT_ELAYOUT : PT_ECORRUPT;
    unsigned char *raw = malloc(n64);
    if (!raw) return PT_ENOMEM;
    uLongf rn = (uLongf)n64;
    int rc = uncompress(raw, &rn, (const unsigned char *)buf + 8, (uLong)(len - 8));
    int r = (rc == Z_OK && rn == n64) ? pt_restore(m, d, raw, rn) : PT_ECORRUPT;
    free(raw);
    return r;
}
