/* The server end of the haptic link, for partusd (or any program that plays the server): a
 * UNIX datagram socket, a thread that answers HELLO and PING, keeps the latest state of each
 * device in a latest-wins slot, and sends each force model the simulation publishes. The
 * simulation thread only reads and writes slots (a seqlock each); it never touches the socket
 * and never waits. */
#ifndef PTB_LINK_SERVER_H
#define PTB_LINK_SERVER_H

#include <stddef.h>
#include <stdint.h>

#include "protocol.h"

typedef struct ptb_link_server ptb_link_server;

typedef struct {
    const char *socket_path; /* created (mode 0600) and removed on close */
    const char *token;       /* the bridge-role token a HELLO must carry; 1..32 bytes */
    uint32_t model_rate_hz;  /* announced in WELCOME */
    double peer_timeout_s;   /* a bridge silent this long is disconnected */
    int realtime;            /* 1: run the link thread SCHED_FIFO when the system allows it */
} ptb_link_server_def;

/* Defaults: no path or token (both must be set), 500 Hz, 1 s, real-time link thread. */
ptb_link_server_def ptb_link_server_default_def(void);

/* Binds and starts the link thread; NULL with a message on error. */
ptb_link_server *ptb_link_server_open(const ptb_link_server_def *def, char *err, size_t errsz);

/* Says BYE to a connected bridge, stops the thread, removes the socket, frees. */
void ptb_link_server_close(ptb_link_server *s);

typedef struct {
    int connected;
    uint32_t session;
    int ndevices;
    ptb_caps caps[PTB_MAX_DEVICES];
    uint64_t states, models_sent, pings, bad_datagrams, rejected_hellos;
    char last_error[128]; /* the last malformed or refused datagram, for logs */
} ptb_link_server_info;

void ptb_link_server_get_info(ptb_link_server *s, ptb_link_server_info *out);

/* The latest state of device dev (0..1): returns its version, 0 while none has arrived in
 * the current session; *out is left alone then. Any thread. */
uint32_t ptb_link_server_state(ptb_link_server *s, int dev, ptb_state *out);

/* Publishes a force model for device dev; the link thread sends it (latest wins). A t_ns of 0
 * is stamped with the current time. One publishing thread per device. */
void ptb_link_server_publish(ptb_link_server *s, int dev, const ptb_model *m);

/* Asks the bridge to re-arm latched servos. Any thread. */
void ptb_link_server_arm(ptb_link_server *s);

#endif
