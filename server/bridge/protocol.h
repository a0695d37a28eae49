/* The haptic link: a small versioned binary datagram protocol between partus-bridge and the
 * server (partusd, or any program built on link_server.h). One datagram is one message;
 * every field is little-endian; a message has a fixed 16-byte header and a fixed-size body
 * per type, so a datagram of any other length is rejected. The layout is in README.md.
 * Units: metres, m/s, newtons, N/m, N*s/m; times are CLOCK_MONOTONIC nanoseconds of the
 * sender's clock. */
#ifndef PTB_PROTOCOL_H
#define PTB_PROTOCOL_H

#include <stddef.h>
#include <stdint.h>

#define PTB_MAGIC 0x42485450u /* the bytes "PTHB" */
#define PTB_VERSION 1
#define PTB_MAX_DEVICES 2
#define PTB_TOKEN_LEN 32 /* bytes, NUL-padded */
#define PTB_NAME_LEN 24
#define PTB_TEXT_LEN 96
#define PTB_MAX_MSG 512 /* no message is longer than this */

typedef enum {
    PTT_MSG_HELLO = 1,   /* bridge -> server: token and device capabilities */
    PTT_MSG_WELCOME = 2, /* server -> bridge: session accepted */
    PTT_MSG_REJECT = 3,  /* server -> bridge: refused, with a reason */
    PTT_MSG_STATE = 4,   /* bridge -> server: one device's pose, velocity, buttons */
    PTT_MSG_MODEL = 5,   /* server -> bridge: one device's local force model */
    PTT_MSG_PING = 6,    /* bridge -> server: clock probe */
    PTT_MSG_PONG = 7,    /* server -> bridge: clock probe answer */
    PTT_MSG_ARM = 8,     /* server -> bridge: re-arm a latched servo */
    PTT_MSG_BYE = 9,     /* either way: the sender is leaving */
} ptt_msg_type;

/* Why the servo output is held at zero (bit set in ptb_state.latch). */
typedef enum {
    PTT_LATCH_STALE = 1 << 0,   /* no fresh model for longer than the latch time */
    PTT_LATCH_LINK = 1 << 1,    /* the server went away */
    PTT_LATCH_NAN = 1 << 2,     /* a non-finite model or device reading */
    PTT_LATCH_DEVICE = 1 << 3,  /* the device reported an error */
} ptt_latch;

typedef enum {
    PTT_REJECT_TOKEN = 1,   /* the token is not the bridge token */
    PTT_REJECT_BUSY = 2,    /* another bridge is connected */
    PTT_REJECT_VERSION = 3, /* unsupported protocol version */
    PTT_REJECT_CAPS = 4,    /* device capabilities out of range */
} ptt_reject;

typedef struct {
    uint8_t type, device, flags;
    uint32_t seq;     /* per sender and type, increasing */
    uint32_t session; /* given by WELCOME; 0 in HELLO */
} ptb_header;

typedef struct {
    char name[PTB_NAME_LEN];   /* NUL-terminated */
    double max_force_n;        /* peak force the device can render */
    double max_stiffness_n_per_m;
    double max_damping_ns_per_m;
    double workspace_min_m[3]; /* usable workspace box in the device frame */
    double workspace_max_m[3];
} ptb_caps;

typedef struct {
    uint64_t t_ns;
    char token[PTB_TOKEN_LEN + 1]; /* NUL-terminated */
    uint8_t ndevices;              /* 1 or 2 */
    ptb_caps caps[PTB_MAX_DEVICES];
} ptb_hello;

typedef struct {
    uint64_t t_ns;
    uint32_t session;
    uint32_t model_rate_hz; /* what the server intends to send */
} ptb_welcome;

typedef struct {
    uint32_t code; /* ptt_reject */
    char message[PTB_TEXT_LEN + 1];
} ptb_reject;

typedef struct {
    uint64_t t_ns;         /* bridge clock, when the device was sampled */
    double pos_m[3];       /* device frame */
    double vel_m_s[3];
    double force_n[3];     /* what the servo commanded at that tick */
    uint32_t buttons;      /* bit i = button i+1 */
    uint32_t latch;        /* ptt_latch bits; 0 = rendering */
    uint32_t model_seq;    /* seq of the newest model the servo had applied */
} ptb_state;

/* Local linear force model, in the device frame:
 *   F(x, v) = force + K (anchor - x) + B (anchor_vel - v)
 * K and B symmetric, stored xx, yy, zz, xy, yz, zx. */
typedef struct {
    uint64_t t_ns;       /* server clock, the simulation instant the model linearises */
    uint64_t state_t_ns; /* t_ns of the bridge state it was computed from (0 if none) */
    double anchor_m[3];
    double anchor_vel_m_s[3];
    double force_n[3];
    double k_n_per_m[6];
    double b_ns_per_m[6];
} ptb_model;

typedef struct {
    uint64_t t1_ns; /* bridge clock at send */
    uint64_t t2_ns; /* server clock at receipt (PONG only) */
    uint64_t t3_ns; /* server clock at answer (PONG only) */
} ptb_ping;

typedef struct {
    ptb_header h;
    union {
        ptb_hello hello;
        ptb_welcome welcome;
        ptb_reject reject;
        ptb_state state;
        ptb_model model;
        ptb_ping ping;
        uint32_t bye_reason;
    } u;
} ptb_msg;

/* Encodes msg into buf (at least PTB_MAX_MSG bytes); returns the length. */
size_t ptb_encode(const ptb_msg *msg, uint8_t *buf);

/* Decodes one datagram. Returns 0 and fills *msg, or -1 with a message in err: wrong magic,
 * version, type, length for the type, device index, or (for HELLO) device count. Values are
 * not range-checked here: see ptb_model_check and ptb_caps_check. */
int ptb_decode(const uint8_t *buf, size_t len, ptb_msg *msg, char *err, size_t errsz);

/* 0 if every number in the model is finite, K and B are positive semi-definite; otherwise -1
 * with the reason in err. */
int ptb_model_check(const ptb_model *m, char *err, size_t errsz);

/* 0 if the capabilities are finite and in physical range (force 0..50 N, stiffness
 * 0..1e5 N/m, damping 0..1e3 N*s/m, a non-empty workspace under 2 m); otherwise -1. */
int ptb_caps_check(const ptb_caps *c, char *err, size_t errsz);

/* Symmetric 3x3 from the 6-vector (xx, yy, zz, xy, yz, zx): eigenvalues, ascending. */
void ptb_sym3_eigenvalues(const double s[6], double ev[3]);

/* y = S x for a symmetric S stored as a 6-vector. */
void ptb_sym3_mulv(const double s[6], const double x[3], double y[3]);

#endif
