/* partus.v1 binary frames: fixed little-endian header, pose / tissue / metric / contact blocks,
 * one zlib pass per frame, chunks of at most PTP_MAX_MESSAGE bytes. Pure functions, no I/O.
 * protocol/SPEC.md is the normative description; protocol/vectors/ holds golden frames. */
#ifndef PARTUS_PROTO_FRAME_H
#define PARTUS_PROTO_FRAME_H

#include <stddef.h>
#include <stdint.h>

#define PTP_VERSION 1
#define PTP_HEADER_SIZE 48
#define PTP_MAX_MESSAGE 65536                               /* bytes per binary message */
#define PTP_CHUNK_PAYLOAD (PTP_MAX_MESSAGE - PTP_HEADER_SIZE)
#define PTP_MAX_FRAME (64u << 20)                           /* raw payload bound, bytes */
#define PTP_TISSUE_QUANTUM 1e-5                             /* m per int16 unit */
#define PTP_POSE_FLOATS 7                                   /* px py pz qx qy qz qw */

enum ptp_msg_type { PTP_MSG_STATE = 1 };
enum ptp_flag { PTP_F_KEYFRAME = 1, PTP_F_ZLIB = 2 };
enum ptp_block_type { PTP_BLOCK_POSES = 1, PTP_BLOCK_TISSUE_KEY = 2, PTP_BLOCK_TISSUE_DELTA = 3,
                      PTP_BLOCK_METRICS = 4, PTP_BLOCK_CONTACTS = 5 };

/* Decoder errors (negative). */
enum ptp_decode_err { PTP_EHEADER = -1, PTP_EVERSION = -2, PTP_ECHUNK = -3, PTP_EINFLATE = -4,
                      PTP_EBLOCK = -5, PTP_ENOMEM = -6, PTP_ERANGE = -7 };
const char *ptp_decode_strerror(int err);

typedef struct {
    uint8_t type, flags;
    uint16_t version;
    uint32_t session;
    double sim_time;       /* s */
    uint64_t seq;          /* frame number within the session, from 1 */
    uint64_t base_seq;     /* keyframe this frame's tissue deltas refer to (= seq on keyframes) */
    uint32_t raw_len;      /* payload bytes after inflating (whole frame) */
    uint32_t total_len;    /* payload bytes as stored (whole frame, compressed if PTP_F_ZLIB) */
    uint32_t chunk_offset; /* where this message's bytes start within the stored payload */
    uint32_t chunk_len;    /* payload bytes carried by this message */
} ptp_header;

void ptp_header_write(const ptp_header *h, uint8_t out[PTP_HEADER_SIZE]);
/* Reads and validates a header from a message of len bytes; 0 or a negative ptp_decode_err. */
int ptp_header_read(const uint8_t *msg, size_t len, ptp_header *out);

/* A growable byte buffer; zero-initialise, free with ptp_buf_free. */
typedef struct { uint8_t *data; size_t len, cap; } ptp_buf;
int ptp_buf_reserve(ptp_buf *b, size_t extra); /* 0 or PTP_ENOMEM */
void ptp_buf_free(ptp_buf *b);

/* Payload blocks, appended to a payload buffer (each padded to 4 bytes). */
int ptp_put_poses(ptp_buf *payload, uint32_t nbody, const float *pose); /* nbody x 7 */
int ptp_put_tissue(ptp_buf *payload, int is_delta, uint32_t tissue, uint32_t nnode, float quantum,
                   const int16_t *values); /* nnode x 3 */
int ptp_put_metrics(ptp_buf *payload, uint32_t n, const float *values);

/* One contact of a CONTACTS block: body_a (a pose-block index) is touched by body_b, or, when
 * body_b has PTP_CONTACT_TISSUE set, by the soft tissue whose id is in its low bits. */
#define PTP_MAX_CONTACTS 64          /* contacts per block, strongest first */
#define PTP_CONTACT_TISSUE 0x8000u
#define PTP_CONTACT_BYTES 32         /* per contact in the block */
typedef struct {
    uint16_t body_a, body_b;
    float point[3];                  /* m, pelvis frame */
    float normal[3];                 /* unit, from b towards a */
    float force;                     /* N, normal force on a */
} ptp_contact;
/* n <= PTP_MAX_CONTACTS, else PTP_ERANGE; 0 or PTP_ENOMEM. */
int ptp_put_contacts(ptp_buf *payload, uint32_t n, const ptp_contact *contacts);

/* Displacements (m, nnode x 3) to int16 units of quantum, rounding; returns how many values
 * were clamped to the int16 range. */
size_t ptp_quantize(const double *disp, size_t n3, double quantum, int16_t *out);
/* out = cur - key per value; returns 0, or PTP_ERANGE when a difference leaves the int16 range
 * (the sender then sends a keyframe instead). */
int ptp_delta(const int16_t *cur, const int16_t *key, size_t n3, int16_t *out);

/* The sender's side of one tissue's displacement stream: keeps the current keyframe and writes
 * either a TISSUE_KEY block (when forced, every key_interval frames, or when a delta would leave
 * the int16 range) or a TISSUE_DELTA block against that keyframe. Zero-initialise, then
 * ptp_tissue_track_init; free with ptp_tissue_track_free. */
typedef struct {
    uint32_t id, nnode;
    float quantum;
    uint32_t key_interval;   /* frames between keyframes (>= 1) */
    uint32_t since_key;
    uint64_t key_seq;        /* seq of the current keyframe, 0 = none yet */
    int16_t *key, *cur, *delta; /* nnode x 3 each */
} ptp_tissue_track;

int ptp_tissue_track_init(ptp_tissue_track *t, uint32_t id, uint32_t nnode, float quantum, uint32_t key_interval);
/* 1 when the next frame of this track must be a keyframe (disp: nnode x 3 displacements, m). */
int ptp_tissue_track_needs_key(ptp_tissue_track *t, const double *disp);
/* Appends the block for frame seq: a keyframe when `key` is set (all tracks of a frame share the
 * decision, so that the frame's base_seq is one keyframe), else a delta. Call
 * ptp_tissue_track_needs_key first with the same disp. 0 or PTP_ENOMEM / PTP_ERANGE. */
int ptp_tissue_track_put(ptp_tissue_track *t, ptp_buf *payload, uint64_t seq, int key);
void ptp_tissue_track_free(ptp_tissue_track *t);

/* A frame split into messages: message i is data[off[i] .. off[i]+len[i]), and `pre` writable
 * bytes precede each message (libwebsockets' LWS_PRE). */
typedef struct {
    uint8_t *data;
    size_t nmsg;
    size_t *off, *len;
    size_t pre;
    size_t bytes; /* sum of len */
} ptp_packed;

typedef struct {
    uint8_t type, flags; /* PTP_F_ZLIB is set by ptp_pack when it compresses */
    uint32_t session;
    double sim_time;
    uint64_t seq, base_seq;
} ptp_frame_meta;

/* Compresses payload once (zlib level `level`, or stores it when level < 0) and splits it into
 * messages of at most PTP_MAX_MESSAGE bytes. 0 or PTP_ENOMEM / PTP_ERANGE. */
int ptp_pack(const ptp_frame_meta *meta, const uint8_t *payload, size_t len, int level, size_t pre,
             ptp_packed *out);
void ptp_packed_free(ptp_packed *p);

/* Reassembles the messages of one frame (in order) and inflates the payload. */
typedef struct {
    ptp_header head;  /* of the frame being assembled / just completed */
    ptp_buf stored;   /* stored payload bytes received so far */
    ptp_buf raw;      /* payload after inflating, valid when ptp_assemble returned 1 */
    int active;
} ptp_assembler;
/* 1: frame complete (head and raw valid); 0: more messages needed; <0: error (state reset). */
int ptp_assemble(ptp_assembler *a, const uint8_t *msg, size_t len);
void ptp_assembler_free(ptp_assembler *a);

/* A parsed payload: views into the raw buffer (little-endian, 4-byte aligned). */
#define PTP_MAX_TISSUES 16
typedef struct {
    uint32_t id, nnode;
    float quantum;
    int is_delta;
    const uint8_t *values; /* nnode x 3 int16 LE */
} ptp_tissue_view;

typedef struct {
    uint32_t nbody;
    const uint8_t *poses;   /* nbody x 7 f32 LE, NULL when absent */
    uint32_t ntissue;
    ptp_tissue_view tissue[PTP_MAX_TISSUES];
    uint32_t nmetric;
    const uint8_t *metrics; /* nmetric f32 LE, NULL when absent */
    uint32_t ncontact;
    const uint8_t *contacts; /* ncontact x PTP_CONTACT_BYTES, NULL when absent; read with ptp_contact_at */
} ptp_frame_view;

/* Walks the blocks of a raw payload; unknown block types are skipped (forward compatibility).
 * 0 or PTP_EBLOCK. */
int ptp_parse_payload(const uint8_t *raw, size_t len, ptp_frame_view *out);
float ptp_f32_at(const uint8_t *p, size_t i);
int16_t ptp_i16_at(const uint8_t *p, size_t i);
void ptp_contact_at(const uint8_t *contacts, size_t i, ptp_contact *out);

#endif
