/* Dynamic HTTP: /healthz, /metrics (Prometheus text), /api/sessions (JSON) and the tissue meshes
 * /api/sessions/<id>/tissues/<i>.json. Files under / come from the web_root mount and never
 * reach this callback. Bodies go out in pieces, one per WRITEABLE. */
#include "conn.h"
#include "stats.h"
#include "tissue_mesh.h"
#include "body_mesh.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PIECE 32768 /* body bytes per write */

typedef struct {
    unsigned char *buf; /* LWS_PRE + body */
    size_t len, sent;
} http_reply;

const size_t pd_http_pss_size = sizeof(http_reply);

static void add(ptp_buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void add(ptp_buf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0 || ptp_buf_reserve(b, (size_t)n + 1) != 0) return;
    va_start(ap, fmt);
    vsnprintf((char *)b->data + b->len, (size_t)n + 1, fmt, ap);
    va_end(ap);
    b->len += (size_t)n;
}

static void metrics_text(ptp_buf *b)
{
    add(b, "# HELP partus_sessions Simulation sessions.\n# TYPE partus_sessions gauge\npartus_sessions %d\n", pd.nsessions);
    add(b, "# HELP partus_rtf Achieved real-time factor (simulated s per wall s).\n# TYPE partus_rtf gauge\n");
    for (int i = 0; i < pd.nsessions; i++) {
        pd_session *s = pd.sessions[i];
        pthread_mutex_lock(&s->lock);
        add(b, "partus_rtf{session=\"%u\",scenario=\"%s\"} %.6g\n", s->id, s->scenario, s->rtf);
        pthread_mutex_unlock(&s->lock);
    }
    add(b, "# HELP partus_step_seconds Mean wall time of one engine step.\n# TYPE partus_step_seconds gauge\n");
    for (int i = 0; i < pd.nsessions; i++) {
        pd_session *s = pd.sessions[i];
        pthread_mutex_lock(&s->lock);
        add(b, "partus_step_seconds{session=\"%u\"} %.6g\n", s->id, s->step_time_s);
        pthread_mutex_unlock(&s->lock);
    }
    add(b, "# HELP partus_session_viewers Connections subscribed to a session.\n# TYPE partus_session_viewers gauge\n");
    for (int i = 0; i < pd.nsessions; i++)
        add(b, "partus_session_viewers{session=\"%u\"} %d\n", pd.sessions[i]->id, pd.sessions[i]->nviewers);
    add(b, "# HELP partus_viewers Open WebSocket connections.\n# TYPE partus_viewers gauge\npartus_viewers %d\n",
        atomic_load(&pd_stat.viewers));
    add(b, "# HELP partus_bytes_sent_total WebSocket payload bytes sent.\n# TYPE partus_bytes_sent_total counter\n"
           "partus_bytes_sent_total %llu\n", atomic_load(&pd_stat.bytes_sent));
    add(b, "# HELP partus_frames_sent_total Frames delivered to viewers.\n# TYPE partus_frames_sent_total counter\n"
           "partus_frames_sent_total %llu\n", atomic_load(&pd_stat.frames_sent));
    add(b, "# HELP partus_frames_encoded_total Frames encoded (once per field set).\n"
           "# TYPE partus_frames_encoded_total counter\npartus_frames_encoded_total %llu\n",
        atomic_load(&pd_stat.frames_encoded));
    add(b, "# HELP partus_frames_dropped_total Frames a slow viewer skipped.\n# TYPE partus_frames_dropped_total counter\n"
           "partus_frames_dropped_total %llu\n", atomic_load(&pd_stat.frames_dropped));
    add(b, "# HELP partus_viewers_dropped_total Connections closed for being too slow.\n"
           "# TYPE partus_viewers_dropped_total counter\npartus_viewers_dropped_total %llu\n",
        atomic_load(&pd_stat.viewers_dropped));
    add(b, "# HELP partus_connections_total WebSocket connections accepted.\n# TYPE partus_connections_total counter\n"
           "partus_connections_total %llu\n", atomic_load(&pd_stat.connections_total));
    add(b, "# HELP partus_connections_rejected_total Handshakes refused (bad token, limit).\n"
           "# TYPE partus_connections_rejected_total counter\npartus_connections_rejected_total %llu\n",
        atomic_load(&pd_stat.connections_rejected));
    add(b, "# HELP partus_commands_total Commands by result.\n# TYPE partus_commands_total counter\n");
    for (int k = 0; k < PTP_ERR_COUNT; k++)
        add(b, "partus_commands_total{result=\"%s\"} %llu\n", ptp_err_name((ptp_err)k), atomic_load(&pd_stat.commands[k]));
}

/* The session's document k (a mesh behind a mesh_url) as the reply body. */
static unsigned document(ptp_buf *b, const pd_session *s, unsigned k)
{
    size_t n = s->net_mesh_len[k];
    if (ptp_buf_reserve(b, n + 1) == 0) {
        memcpy(b->data + b->len, s->net_mesh[k], n);
        b->len += n;
    }
    return HTTP_STATUS_OK;
}

/* A body's collision meshes as OBJ, or a 404 that says what is missing. */
static unsigned body_mesh(ptp_buf *b, unsigned session, unsigned body)
{
    pd_session *s = pd_find_session(session);
    if (!s) {
        add(b, "no session %u (see /api/sessions)\n", session);
        return HTTP_STATUS_NOT_FOUND;
    }
    unsigned k = PD_BODY_DOC + body;
    if (body >= (unsigned)(PD_MAX_DOCS - PD_BODY_DOC) || !s->net_mesh[k]) {
        add(b, "session %u has no mesh for body %u (see the scene's bodies)\n", session, body);
        return HTTP_STATUS_NOT_FOUND;
    }
    return document(b, s, k);
}

/* A tissue mesh of a session, or a 404 that says what is missing. */
static unsigned tissue_mesh(ptp_buf *b, unsigned session, unsigned tissue)
{
    pd_session *s = pd_find_session(session);
    if (!s) {
        add(b, "no session %u (see /api/sessions)\n", session);
        return HTTP_STATUS_NOT_FOUND;
    }
    if (tissue >= (unsigned)s->net_nmesh) {
        add(b, "session %u has no tissue %u (it has %d; see the scene's tissues)\n", session, tissue, s->net_nmesh);
        return HTTP_STATUS_NOT_FOUND;
    }
    return document(b, s, tissue);
}

int pd_http_callback(struct lws *wsi, enum lws_callback_reasons reason, void *user, void *in, size_t len)
{
    http_reply *r = user;
    (void)in;
    (void)len;
    switch (reason) {
    case LWS_CALLBACK_HTTP: {
        char uri[256] = "";
        ptp_buf body = {0};
        ptp_buf_reserve(&body, LWS_PRE);
        body.len = LWS_PRE;
        const char *type = "text/plain; charset=utf-8";
        unsigned status = HTTP_STATUS_OK, session, tissue;
        if (lws_hdr_copy(wsi, uri, sizeof uri, WSI_TOKEN_GET_URI) <= 0) {
            status = HTTP_STATUS_METHOD_NOT_ALLOWED;
            add(&body, "only GET\n");
        } else if (strcmp(uri, "/healthz") == 0) {
            add(&body, "ok\n");
        } else if (strcmp(uri, "/metrics") == 0) {
            type = "text/plain; version=0.0.4";
            metrics_text(&body);
        } else if (strcmp(uri, "/api/sessions") == 0) {
            type = "application/json";
            json_t *a = json_array();
            for (int i = 0; i < pd.nsessions; i++) json_array_append_new(a, pd_session_status(pd.sessions[i]));
            json_t *o = json_pack("{s:o}", "sessions", a);
            char *t = json_dumps(o, JSON_COMPACT);
            json_decref(o);
            add(&body, "%s\n", t ? t : "{}");
            free(t);
        } else if (pd_body_mesh_path(uri, &session, &tissue)) {
            status = body_mesh(&body, session, tissue);
            if (status == HTTP_STATUS_OK) type = "model/obj";
        } else if (pd_tissue_mesh_path(uri, &session, &tissue)) {
            status = tissue_mesh(&body, session, tissue);
            if (status == HTTP_STATUS_OK) type = "application/json";
        } else {
            status = HTTP_STATUS_NOT_FOUND;
            add(&body, "not found\n");
        }
        r->buf = body.data;
        r->len = body.len - LWS_PRE;
        r->sent = 0;
        unsigned char hdr[LWS_PRE + 512], *start = hdr + LWS_PRE, *p = start, *end = hdr + sizeof hdr - 1;
        if (lws_add_http_common_headers(wsi, status, type, (lws_filepos_t)r->len, &p, end) ||
            lws_add_http_header_by_token(wsi, WSI_TOKEN_HTTP_CACHE_CONTROL, (unsigned char *)"no-store", 8, &p, end) ||
            lws_finalize_write_http_header(wsi, start, &p, end))
            return 1;
        lws_callback_on_writable(wsi);
        return 0;
    }
    case LWS_CALLBACK_HTTP_WRITEABLE: {
        if (!r || !r->buf) break;
        size_t piece = r->len - r->sent < PIECE ? r->len - r->sent : PIECE;
        int last = r->sent + piece == r->len;
        /* lws may use the LWS_PRE bytes ahead of a piece: they hold body bytes already written */
        int n = lws_write(wsi, r->buf + LWS_PRE + r->sent, piece, last ? LWS_WRITE_HTTP_FINAL : LWS_WRITE_HTTP);
        r->sent += piece;
        if (n < (int)piece) {
            free(r->buf);
            r->buf = NULL;
            return -1;
        }
        if (!last) {
            lws_callback_on_writable(wsi);
            return 0;
        }
        free(r->buf);
        r->buf = NULL;
        if (lws_http_transaction_completed(wsi)) return -1;
        return 0;
    }
    case LWS_CALLBACK_CLOSED_HTTP:
        if (r) {
            free(r->buf);
            r->buf = NULL;
        }
        break;
    default:
        break;
    }
    return lws_callback_http_dummy(wsi, reason, user, in, len);
}
