/* The bridge end of the haptic link: a UNIX datagram socket connected to the server's, and a
 * thread that says HELLO until welcomed, sends each device's latest state at a fixed rate,
 * pings every 100 ms for the clock offset, and hands each model it receives to the servo
 * through a latest-wins slot, with its time converted to the bridge's clock. A send that the
 * kernel refuses (the server's socket is gone) marks the link lost; the thread then goes back
 * to saying HELLO. */
#ifndef PTB_LINK_CLIENT_H
#define PTB_LINK_CLIENT_H

#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>

#include "protocol.h"
#include "seqlock.h"

#define PTB_RTT_BINS 20000 /* 10 us bins up to 200 ms */

/* A model as the servo receives it. */
typedef struct {
    ptb_model m;
    uint32_t seq;       /* counts the models of this device across sessions */
    double t_local_s;   /* m.t_ns on the bridge's clock, seconds */
} ptb_link_model;

typedef struct {
    /* set by ptb_link_client_start */
    char path[108];
    char token[PTB_TOKEN_LEN + 1];
    int ndevices;
    ptb_caps caps[PTB_MAX_DEVICES];
    uint64_t state_period_ns;
    int fd;
    pthread_t thread;
    int started;
    atomic_int running;
    /* shared with the servo and the main thread */
    atomic_int connected;      /* welcomed and not lost */
    atomic_int lost;           /* was connected, then lost, not welcomed again */
    atomic_uint arm_requests;  /* ARM messages received */
    atomic_int rejected;       /* ptt_reject code of a refusal, 0 if none */
    char reject_message[PTB_TEXT_LEN + 1];
    ptb_slot model[PTB_MAX_DEVICES]; /* written by the link thread */
    ptb_slot state[PTB_MAX_DEVICES]; /* written by the servo of each device */
    /* link thread only */
    uint32_t session, seq;
    uint32_t sent_state_version[PTB_MAX_DEVICES];
    int have_model_seq[PTB_MAX_DEVICES];
    uint32_t model_seq[PTB_MAX_DEVICES];   /* newest server seq in this session */
    uint32_t model_count[PTB_MAX_DEVICES]; /* models handed to the servo, all sessions */
    int64_t offset_ns;         /* server clock minus bridge clock */
    uint64_t ping_rtt_ns[16];
    int64_t ping_offset_ns[16];
    int npings;
    /* statistics, readable after stop */
    uint64_t models, models_out_of_order, bad_datagrams, states_sent, states_dropped, links_lost;
    uint32_t rtt_bins[PTB_RTT_BINS];
} ptb_link_client;

/* Starts the link thread. state_rate_hz: 200..1000. Returns 0 or -1 with a message. */
int ptb_link_client_start(ptb_link_client *c, const char *path, const char *token, int ndevices,
                          const ptb_caps *caps, double state_rate_hz, char *err, size_t errsz);

/* Says BYE if connected and stops the thread. */
void ptb_link_client_stop(ptb_link_client *c);

/* From the servo of device dev: publish its newest state. */
void ptb_link_client_put_state(ptb_link_client *c, int dev, const ptb_state *s);

/* From the servo: the newest model of device dev. Returns 0 and its version (0: none yet) in
 * *version, or -1 when a write was in progress (try again next tick); never waits. */
int ptb_link_client_model(ptb_link_client *c, int dev, ptb_link_model *out, uint32_t *version);

/* Round trip device -> server -> device (ms) at quantile q, from the models' echoed state
 * times; -1 with no samples. */
double ptb_link_client_rtt_ms(const ptb_link_client *c, double q);

/* Number of round-trip samples. */
uint64_t ptb_link_client_rtt_count(const ptb_link_client *c);

#endif
