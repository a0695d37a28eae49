/* The libwebsockets client behind partusctl: one context, one connection, an outgoing text
 * queue written one message per WRITEABLE, incoming messages reassembled and queued in order. */
#include "conn.h"

#include "partus/proto_cmd.h"

#include <libwebsockets.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define TICK_US 50000 /* the service loop looks at deadlines and interrupts this often */

typedef struct item {
    struct item *next;
    int kind;
    ptp_header head;
    size_t len;
    unsigned char data[]; /* text: LWS_PRE + text + NUL; frame: raw payload */
} item;

typedef struct { item *head, *tail; } queue;

static struct {
    struct lws_context *ctx;
    struct lws *wsi;
    lws_sorted_usec_list_t tick;
    int established, closed, closing;
    char reason[300];
    queue out, in;
    item *last;        /* the item handed out by the previous ctl_wait */
    ptp_buf rx;
    int rx_binary, rx_active;
    ptp_assembler as;
} C;

static volatile sig_atomic_t interrupted;

double ctl_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void push(queue *q, item *it)
{
    it->next = NULL;
    if (q->tail) q->tail->next = it;
    else q->head = it;
    q->tail = it;
}

static item *pop(queue *q)
{
    item *it = q->head;
    if (it && !(q->head = it->next)) q->tail = NULL;
    return it;
}

static void clear(queue *q)
{
    for (item *it; (it = pop(q));) free(it);
}

static item *item_new(int kind, const void *data, size_t len, size_t pre)
{
    item *it = malloc(sizeof *it + pre + len + 1);
    if (!it) return NULL;
    memset(it, 0, sizeof *it);
    it->kind = kind;
    it->len = len;
    memcpy(it->data + pre, data, len);
    it->data[pre + len] = 0;
    return it;
}

static void fail(const char *fmt, const char *what)
{
    if (!C.reason[0]) snprintf(C.reason, sizeof C.reason, fmt, what ? what : "no reason given");
    C.closed = 1;
}

static void on_message(void)
{
    if (!C.rx_binary) {
        item *it = item_new(CTL_MSG_TEXT, C.rx.data, C.rx.len, 0);
        if (it) push(&C.in, it);
        return;
    }
    int rc = ptp_assemble(&C.as, C.rx.data, C.rx.len);
    if (rc < 0) {
        fail("the server sent a malformed binary frame (%s)", ptp_decode_strerror(rc));
        return;
    }
    if (rc == 1) {
        item *it = item_new(CTL_MSG_FRAME, C.as.raw.data, C.as.raw.len, 0);
        if (!it) return;
        it->head = C.as.head;
        push(&C.in, it);
    }
}

static int callback(struct lws *wsi, enum lws_callback_reasons reason, void *user, void *in, size_t len)
{
    (void)user;
    switch (reason) {
    case LWS_CALLBACK_CLIENT_CONNECTION_ERROR:
        fail("%s", in ? (const char *)in : NULL);
        C.wsi = NULL;
        return 0;
    case LWS_CALLBACK_CLIENT_ESTABLISHED:
        C.established = 1;
        if (C.out.head) lws_callback_on_writable(wsi);
        return 0;
    case LWS_CALLBACK_CLIENT_RECEIVE:
        if (!C.rx_active) {
            C.rx_active = 1;
            C.rx.len = 0;
            C.rx_binary = lws_frame_is_binary(wsi);
        }
        if (ptp_buf_reserve(&C.rx, len + 1) != 0) return -1;
        memcpy(C.rx.data + C.rx.len, in, len);
        C.rx.len += len;
        if (!lws_is_final_fragment(wsi) || lws_remaining_packet_payload(wsi)) return 0;
        C.rx_active = 0;
        on_message();
        return 0;
    case LWS_CALLBACK_CLIENT_WRITEABLE: {
        if (C.closing) {
            lws_close_reason(wsi, LWS_CLOSE_STATUS_NORMAL, (unsigned char *)"bye", 3);
            return -1;
        }
        item *it = pop(&C.out);
        if (!it) return 0;
        int n = lws_write(wsi, it->data + LWS_PRE, it->len, LWS_WRITE_TEXT);
        size_t want = it->len;
        free(it);
        if (n < (int)want) return -1;
        if (C.out.head) lws_callback_on_writable(wsi);
        return 0;
    }
    case LWS_CALLBACK_WS_PEER_INITIATED_CLOSE: {
        const unsigned char *p = in;
        if (len >= 2) {
            char why[200];
            snprintf(why, sizeof why, "code %u%s%.*s", (unsigned)(p[0] << 8 | p[1]), len > 2 ? ": " : "",
                     (int)(len > 2 ? len - 2 : 0), (const char *)p + 2);
            fail("the server closed the connection (%s)", why);
        } else {
            fail("%s", "the server closed the connection");
        }
        return 0;
    }
    case LWS_CALLBACK_CLIENT_CLOSED:
        fail("%s", "the connection closed");
        C.wsi = NULL;
        return 0;
    default:
        return 0;
    }
}

static void on_tick(lws_sorted_usec_list_t *sul)
{
    lws_sul_schedule(C.ctx, 0, sul, on_tick, TICK_US);
}

void ctl_interrupt(void)
{
    interrupted = 1;
    if (C.ctx) lws_cancel_service(C.ctx);
}

static const struct lws_protocols protocols[] = {
    {PTP_SUBPROTOCOL, callback, 0, PTP_MAX_MESSAGE, 0, NULL, 0},
    {NULL, NULL, 0, 0, 0, NULL, 0},
};

/* libwebsockets' words for a refused upgrade, explained. */
static const char *explain(const char *reason)
{
    if (strstr(reason, "not 101") || !strcmp(reason, "read failed"))
        return " (the server refused the WebSocket upgrade: a token in the URL it does not know, its connection "
               "limit, or no partusd at this URL)";
    return "";
}

int ctl_connect(const ctl_conn_opts *o, char *err, size_t errsz)
{
    char url[1024];
    const char *prot, *host, *path;
    int port;
    if (strlen(o->url) >= sizeof url) {
        snprintf(err, errsz, "the URL is longer than %zu characters", sizeof url - 1);
        return -1;
    }
    snprintf(url, sizeof url, "%s", o->url);
    if (lws_parse_uri(url, &prot, &host, &port, &path) || !host[0]) {
        snprintf(err, errsz, "\"%s\" is not a URL like ws://127.0.0.1:8080/", o->url);
        return -1;
    }
    int tls = strcmp(prot, "wss") == 0;
    if (!tls && strcmp(prot, "ws") != 0) {
        snprintf(err, errsz, "\"%s\": the scheme must be ws:// or wss://", o->url);
        return -1;
    }
    char fullpath[1100];
    /* lws_parse_uri drops the leading '/' of a path but leaves a lone "/" as it is */
    snprintf(fullpath, sizeof fullpath, "%s%s", path[0] == '/' ? "" : "/", path);

    lws_set_log_level(0, NULL);
    struct lws_context_creation_info info;
    memset(&info, 0, sizeof info);
    info.port = CONTEXT_PORT_NO_LISTEN;
    info.protocols = protocols;
    info.options = tls ? LWS_SERVER_OPTION_DO_SSL_GLOBAL_INIT : 0;
    info.client_ssl_ca_filepath = o->ca_file;
    info.gid = -1;
    info.uid = -1;
    C.ctx = lws_create_context(&info);
    if (!C.ctx) {
        snprintf(err, errsz, "cannot set up the WebSocket client%s", o->ca_file ? " (is --ca a readable PEM file?)" : "");
        return -1;
    }
    lws_sul_schedule(C.ctx, 0, &C.tick, on_tick, TICK_US);
    struct lws_client_connect_info ci;
    memset(&ci, 0, sizeof ci);
    ci.context = C.ctx;
    ci.address = host;
    ci.port = port;
    ci.path = fullpath;
    ci.host = host;
    ci.origin = host;
    ci.protocol = PTP_SUBPROTOCOL;
    ci.ssl_connection = tls ? LCCSCF_USE_SSL : 0;
    if (tls && o->insecure)
        ci.ssl_connection |= LCCSCF_ALLOW_SELFSIGNED | LCCSCF_SKIP_SERVER_CERT_HOSTNAME_CHECK | LCCSCF_ALLOW_EXPIRED;
    ci.pwsi = &C.wsi;
    if (!lws_client_connect_via_info(&ci) && !C.closed) fail("%s", "the connection could not be started");
    double deadline = ctl_now() + o->timeout_s;
    while (!C.established && !C.closed && !interrupted) {
        if (ctl_now() > deadline) {
            snprintf(err, errsz, "cannot connect to %s: no answer within %g s", o->url, o->timeout_s);
            return -1;
        }
        lws_service(C.ctx, 0);
    }
    if (!C.established) {
        snprintf(err, errsz, "cannot connect to %s: %s%s", o->url, interrupted ? "interrupted" : C.reason,
                 interrupted ? "" : explain(C.reason));
        return -1;
    }
    return 0;
}

int ctl_send(const char *text, size_t len)
{
    if (C.closed || !C.wsi) return -1;
    item *it = item_new(CTL_MSG_TEXT, text, len, LWS_PRE);
    if (!it) return -1;
    push(&C.out, it);
    lws_callback_on_writable(C.wsi);
    return 0;
}

int ctl_wait(ctl_msg *m, double timeout_s, char *err, size_t errsz)
{
    free(C.last);
    C.last = NULL;
    memset(m, 0, sizeof *m);
    double deadline = timeout_s < 0 ? -1 : ctl_now() + timeout_s;
    while (!C.in.head && !C.closed && !interrupted && (deadline < 0 || ctl_now() <= deadline))
        lws_service(C.ctx, 0);
    item *it = pop(&C.in);
    if (!it) {
        snprintf(err, errsz, "%s", C.closed ? C.reason : interrupted ? "interrupted" : "no reply in time");
        return m->kind = C.closed ? CTL_MSG_CLOSED : CTL_MSG_TIMEOUT;
    }
    m->kind = it->kind;
    if (it->kind == CTL_MSG_TEXT) {
        m->text = strdup((const char *)it->data);
        free(it);
    } else {
        m->head = it->head;
        m->raw = it->data;
        m->raw_len = it->len;
        C.last = it;
    }
    return m->kind;
}

void ctl_close(void)
{
    if (!C.ctx) return;
    if (C.wsi && !C.closed) {
        /* a clean close frame, so the server logs a normal close rather than a dropped peer */
        C.closing = 1;
        lws_callback_on_writable(C.wsi);
        double deadline = ctl_now() + 1.0;
        while (!C.closed && ctl_now() < deadline) lws_service(C.ctx, 0);
    }
    lws_sul_cancel(&C.tick);
    lws_context_destroy(C.ctx);
    C.ctx = NULL;
    clear(&C.out);
    clear(&C.in);
    free(C.last);
    C.last = NULL;
    ptp_buf_free(&C.rx);
    ptp_assembler_free(&C.as);
}
