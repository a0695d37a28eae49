/* A blocking partus.v1 client connection over libwebsockets: connect, send one JSON text
 * message, wait for the next incoming message (text, or a complete binary frame reassembled
 * by libpartus-proto) with a deadline. One connection per process. */
#ifndef PARTUSCTL_CONN_H
#define PARTUSCTL_CONN_H

#include "partus/proto_frame.h"

#include <stddef.h>

typedef struct {
    const char *url;       /* ws://HOST[:PORT][/PATH] or wss://... */
    const char *ca_file;   /* PEM bundle to verify a wss:// server with; NULL = system store */
    int insecure;          /* wss:// without verifying the certificate */
    double timeout_s;      /* for connecting and for each wait */
} ctl_conn_opts;

enum ctl_msg_kind { CTL_MSG_NONE, CTL_MSG_TEXT, CTL_MSG_FRAME, CTL_MSG_CLOSED, CTL_MSG_TIMEOUT };

typedef struct {
    int kind;
    char *text;            /* CTL_MSG_TEXT: NUL-terminated, caller frees */
    ptp_header head;       /* CTL_MSG_FRAME: header and inflated payload (valid until the next wait) */
    const uint8_t *raw;
    size_t raw_len;
} ctl_msg;

/* 0, or -1 with the reason in err (unreachable host, refused handshake, bad URL, TLS). */
int ctl_connect(const ctl_conn_opts *o, char *err, size_t errsz);
/* Queues a text message and writes it out; 0, or -1 when the connection is gone. */
int ctl_send(const char *text, size_t len);
/* Waits up to timeout_s (< 0: forever) for the next message. CTL_MSG_CLOSED carries the reason
 * in err; CTL_MSG_TIMEOUT means nothing came. */
int ctl_wait(ctl_msg *m, double timeout_s, char *err, size_t errsz);
/* Asks ctl_wait to return CTL_MSG_TIMEOUT at once (safe from a signal handler). */
void ctl_interrupt(void);
void ctl_close(void);
double ctl_now(void);

#endif
