/* One partus.v1 WebSocket connection (the lws per-session data). Network thread only. */
#ifndef PARTUSD_CONN_H
#define PARTUSD_CONN_H

#include "daemon.h"
#include "frame_out.h"
#include "msg.h"

enum { PD_FIELD_POSES = 1, PD_FIELD_METRICS = 2, PD_FIELD_TISSUES = 4, PD_FIELD_CONTACTS = 8, PD_FIELD_ALL = 15 };
#define PD_CLOSE_TOO_SLOW 4001

struct pd_conn {
    pd_conn *prev, *next;
    uint64_t id;
    struct lws *wsi;
    int role;                 /* PTP_ROLE_*, 0 until authenticated */
    int established;
    /* incoming message being reassembled */
    ptp_buf rx;
    int rx_binary, rx_active;
    /* command rate: token bucket */
    double bucket, bucket_t;
    /* outgoing */
    pd_msgq q;
    pd_frame *cur;            /* frame being written, message cur_msg next */
    size_t cur_msg;
    pd_frame *pending_key;    /* a keyframe that pending's tissue deltas refer to, sent before it */
    pd_frame *pending;        /* latest frame not yet started (latest wins) */
    uint64_t key_seq;         /* the tissue keyframe the client holds once the queued frames are sent */
    pd_frame *deferred;       /* latest frame held back by the subscriber's rate, sent by a timer */
    int skipped;              /* consecutive frames replaced before they were sent */
    /* stream subscription */
    unsigned session;         /* 0 = none */
    int fields;
    double rate_hz, last_frame_t;
    uint64_t scene_version;
    int view_after_frame;     /* the session's view goes out once the frame being sent is complete */
    int view_after_scene;     /* subscribed before the session had a scene: the view waits for it */
    /* closing */
    int closing;
    int close_code;
    char close_reason[100];
};

pd_conn *pd_conn_find(uint64_t id);
/* Queues a text message (takes m); drops the connection when its queue is over the limit. */
void pd_conn_send(pd_conn *c, pd_msg *m);
void pd_conn_send_text(pd_conn *c, char *text); /* takes malloc'd text */
/* Closes with a WebSocket close code after the queued messages, or at once if it is not reading. */
void pd_conn_close(pd_conn *c, int code, const char *reason);
/* Starts streaming a session to the connection: scene first, then the latest frame. */
void pd_conn_subscribe(pd_conn *c, pd_session *s, int fields, double rate_hz);

/* Handles one complete text message (commands.c). */
void pd_handle_text(pd_conn *c, const char *text, size_t len);

int pd_ws_callback(struct lws *wsi, enum lws_callback_reasons reason, void *user, void *in, size_t len);
extern const size_t pd_http_pss_size;
int pd_http_callback(struct lws *wsi, enum lws_callback_reasons reason, void *user, void *in, size_t len);

/* JSON status of one session (for list_sessions and /api/sessions). */
json_t *pd_session_status(pd_session *s);

#endif
