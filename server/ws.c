/* The partus.v1 WebSocket protocol: authentication at the handshake, message reassembly with a
 * hard cap, the per-connection output (text queue first, then the latest frame, one lws_write
 * per WRITEABLE), and the fan-out of each session's frames, encoded once per field set. */
#include "conn.h"
#include "record.h"
#include "stats.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>

pd_conn *pd_conn_find(uint64_t id)
{
    for (pd_conn *c = pd.conns; c; c = c->next)
        if (c->id == id) return c;
    return NULL;
}

void pd_conn_close(pd_conn *c, int code, const char *reason)
{
    if (c->closing) return;
    c->closing = 1;
    c->close_code = code;
    snprintf(c->close_reason, sizeof c->close_reason, "%s", reason);
    if (lws_send_pipe_choked(c->wsi)) lws_set_timeout(c->wsi, PENDING_TIMEOUT_USER_OK, LWS_TO_KILL_ASYNC);
    else lws_callback_on_writable(c->wsi);
}

void pd_conn_send(pd_conn *c, pd_msg *m)
{
    if (!m) return;
    if (c->closing) {
        pd_msg_free(m);
        return;
    }
    if (c->q.n >= pd.cfg.max_queued_messages) {
        pd_msg_free(m);
        atomic_fetch_add(&pd_stat.viewers_dropped, 1);
        pd_conn_close(c, PD_CLOSE_TOO_SLOW, "too slow: message queue full");
        return;
    }
    pd_msgq_push(&c->q, m);
    lws_callback_on_writable(c->wsi);
}

void pd_conn_send_text(pd_conn *c, char *text) { pd_conn_send(c, pd_msg_take(c->id, text)); }

static int mask_of(int fields) { return fields & PD_FIELD_ALL; }

/* The latest frame of a session for a field set, encoding it on first use. The tissue blocks
 * are built once per frame for every field set that has them, so all share one base_seq. */
static pd_frame *frame_for(pd_session *s, int fields)
{
    int k = mask_of(fields);
    if (s->latest[k] && s->latest_seq[k] == s->encoded_seq) return s->latest[k];
    if (s->net_state == PD_REPLAY || !s->net_pose) return s->latest[PD_FIELD_ALL];
    ptp_buf payload = {0};
    uint64_t base = s->encoded_seq;
    if ((k & PD_FIELD_POSES) && ptp_put_poses(&payload, (uint32_t)s->net_nbody, s->net_pose) != 0) goto fail;
    if ((k & PD_FIELD_TISSUES) &&
        pd_tissue_stream_build(&s->tissue, &s->net_tissue, s->encoded_seq, s->net_time,
                               pd_tissue_key_interval(pd.cfg.frame_rate_hz)) == 0 && s->tissue.blocks.len) {
        if (ptp_buf_reserve(&payload, s->tissue.blocks.len) != 0) goto fail;
        memcpy(payload.data + payload.len, s->tissue.blocks.data, s->tissue.blocks.len);
        payload.len += s->tissue.blocks.len;
        base = s->tissue.base_seq;
    }
    if ((k & PD_FIELD_METRICS) && ptp_put_metrics(&payload, PD_NMETRIC, s->net_metric) != 0) goto fail;
    if ((k & PD_FIELD_CONTACTS) && ptp_put_contacts(&payload, s->net_contact.n, s->net_contact.c) != 0) goto fail;
    ptp_frame_meta meta = {PTP_MSG_STATE, base == s->encoded_seq ? PTP_F_KEYFRAME : 0, s->id, s->net_time,
                           s->encoded_seq, base};
    ptp_packed pk;
    if (ptp_pack(&meta, payload.data, payload.len, pd.cfg.zlib_level, LWS_PRE, &pk) != 0) goto fail;
    ptp_buf_free(&payload);
    pd_frame *f = pd_frame_new(&pk);
    if (!f) return NULL;
    atomic_fetch_add(&pd_stat.frames_encoded, 1);
    pd_frame_unref(s->latest[k]);
    s->latest[k] = f;
    s->latest_seq[k] = s->encoded_seq;
    return f;
fail:
    ptp_buf_free(&payload);
    return NULL;
}

static void drop_queued(pd_frame **slot)
{
    if (!*slot) return;
    pd_frame_unref(*slot);
    *slot = NULL;
    atomic_fetch_add(&pd_stat.frames_dropped, 1);
}

/* Queues the newest frame for a connection (latest wins), keeping what its tissue deltas need:
 * a client never gets a delta against a keyframe it does not hold when that keyframe is still
 * the current one (SPEC.md 6). */
static void offer_frame(pd_conn *c, pd_session *s, pd_frame *f)
{
    if (!f || c->closing) return;
    if (f->base_seq == f->seq) {
        drop_queued(&c->pending_key);
        c->key_seq = f->seq;
    } else if (c->pending && c->pending->seq == f->base_seq) {
        /* the keyframe not yet started is this delta's base: it goes first */
        drop_queued(&c->pending_key);
        c->pending_key = c->pending;
        c->pending = NULL;
    } else if (c->key_seq != f->base_seq) {
        pd_frame *key = pd_tissue_stream_keyframe(&s->tissue, f->base_seq, s->id, pd.cfg.zlib_level, LWS_PRE);
        if (key) {
            drop_queued(&c->pending_key);
            drop_queued(&c->pending);
            c->pending_key = pd_frame_ref(key);
            c->key_seq = key->seq;
        }
    }
    if (c->pending) {
        drop_queued(&c->pending);
        if (++c->skipped > pd.cfg.slow_viewer_frames) {
            atomic_fetch_add(&pd_stat.viewers_dropped, 1);
            pd_conn_close(c, PD_CLOSE_TOO_SLOW, "too slow: frames not taken");
            return;
        }
    }
    c->pending = pd_frame_ref(f);
    lws_callback_on_writable(c->wsi);
}

static char *scene_event(pd_session *s)
{
    json_t *scene = s->net_scene ? json_loads(s->net_scene, 0, NULL) : NULL;
    return ptp_event("scene", s->id, s->net_time, scene ? scene : json_object());
}

/* A frame held back for the subscriber's rate is older than any frame offered after it, and may be
 * of another session or field set than a new subscription: it must not go out when its timer
 * fires after either. */
static void drop_deferred(pd_conn *c)
{
    if (!c->deferred) return;
    pd_frame_unref(c->deferred);
    c->deferred = NULL;
    lws_set_timer_usecs(c->wsi, LWS_SET_TIMER_USEC_CANCEL);
}

void pd_conn_subscribe(pd_conn *c, pd_session *s, int fields, double rate_hz)
{
    if (c->session != s->id) {
        pd_session *old = pd_find_session(c->session);
        if (old) old->nviewers--;
        s->nviewers++;
    }
    c->session = s->id;
    c->fields = fields;
    c->rate_hz = rate_hz;
    c->last_frame_t = 0;
    c->key_seq = 0; /* frames of another session or field set hold no keyframe of these */
    drop_deferred(c); /* nor is a frame held for the old subscription one of them */
    if (s->net_scene) {
        c->scene_version = s->net_scene_version;
        pd_conn_send_text(c, scene_event(s));
        offer_frame(c, s, frame_for(s, fields));
    }
    if (s->view) {
        /* the instructor's latest view follows the frames just offered (after a half-written
         * older frame, if any, and the tissue keyframe the latest frame needs); without a frame to
         * wait for it goes at once, and before the session has a scene it waits for the first */
        if (!s->net_scene) c->view_after_scene = 1;
        else if (c->pending) c->view_after_frame = 1 + (c->cur != NULL) + (c->pending_key != NULL);
        else pd_conn_send(c, pd_msg_new(c->id, s->view, strlen(s->view)));
    }
}

static void send_view(pd_conn *c)
{
    pd_session *s = pd_find_session(c->session);
    if (s && s->view) pd_conn_send(c, pd_msg_new(c->id, s->view, strlen(s->view)));
}

/* Replies and events out of a session; frames when its slot holds a newer state. */
static void service_session(pd_session *s)
{
    pd_msgq out = {0};
    ptp_packed packed;
    int has_packed = 0, new_frame = 0, scene_changed = 0, state;
    pthread_mutex_lock(&s->lock);
    out = s->out;
    s->out = (pd_msgq){0};
    state = s->state;
    if (s->slot_seq != s->encoded_seq) {
        new_frame = 1;
        s->encoded_seq = s->slot_seq;
        s->net_time = s->slot_time;
        if (s->slot_has_packed) {
            packed = s->slot_packed;
            has_packed = 1;
            s->slot_has_packed = 0;
        } else if (s->slot_pose) {
            if (s->net_cap < s->slot_nbody) {
                float *p = realloc(s->net_pose, sizeof *p * 7 * (size_t)s->slot_nbody);
                if (p) {
                    s->net_pose = p;
                    s->net_cap = s->slot_nbody;
                }
            }
            if (s->net_cap >= s->slot_nbody) {
                memcpy(s->net_pose, s->slot_pose, sizeof(float) * 7 * (size_t)s->slot_nbody);
                s->net_nbody = s->slot_nbody;
            }
            memcpy(s->net_metric, s->slot_metric, sizeof s->net_metric);
            s->net_contact = s->slot_contact;
            /* out of memory: the stream goes on with the tissue of the last frame copied */
            pd_tissue_frame_copy(&s->net_tissue, &s->slot_tissue);
        }
    }
    if (s->replay_view) {
        free(s->view);
        s->view = s->replay_view;
        s->replay_view = NULL;
    }
    if (s->scene_version != s->net_scene_version && s->scene) {
        free(s->net_scene);
        s->net_scene = strdup(s->scene);
        s->net_scene_version = s->scene_version;
        scene_changed = 1;
        /* the meshes behind the new scene's mesh_url, served by http.c */
        for (int i = 0; i < PD_MAX_DOCS; i++) free(s->net_mesh[i]);
        for (int i = 0; i < PD_MAX_DOCS; i++) {
            s->net_mesh[i] = s->mesh[i];
            s->net_mesh_len[i] = s->mesh_len[i];
            s->mesh[i] = NULL;
        }
        s->net_nmesh = s->nmesh;
        s->nmesh = 0;
    }
    char error[sizeof s->error];
    memcpy(error, s->error, sizeof error);
    pthread_mutex_unlock(&s->lock);
    if (state == PD_FAILED && s->net_state != PD_FAILED) fprintf(stderr, "partusd: session %u: %s\n", s->id, error);
    s->net_state = state;

    if (s->load_conn && state != PD_LOADING) {
        pd_conn *c = pd_conn_find(s->load_conn);
        if (c) {
            char *reply = state == PD_FAILED ? ptp_reply_error(s->load_id, PTP_ERR_ENGINE, error)
                                             : ptp_reply_ok(s->load_id, json_pack("{s:I,s:s,s:b}", "session",
                                                                                  (json_int_t)s->id, "scenario",
                                                                                  s->scenario, "running", 0));
            pd_conn_send_text(c, reply);
        }
        s->load_conn = 0;
        /* a session that never loaded has nothing to show: it goes once its caller knows */
        if (state == PD_FAILED) s->reaped = 1;
    }
    for (pd_msg *m; (m = pd_msgq_pop(&out));) {
        if (s->rec && m->record_kind) pd_record_put(s->rec, m->record_kind, pd_now(), pd_msg_text(m), m->len);
        if (m->conn) {
            pd_conn *c = pd_conn_find(m->conn);
            if (c) pd_conn_send(c, m);
            else pd_msg_free(m);
            continue;
        }
        for (pd_conn *c = pd.conns; c; c = c->next)
            if (c->session == s->id) pd_conn_send(c, pd_msg_new(c->id, pd_msg_text(m), m->len));
        pd_msg_free(m);
    }
    if (scene_changed) {
        char *ev = scene_event(s);
        if (s->rec && ev) pd_record_put(s->rec, PD_REC_PUSH, pd_now(), ev, strlen(ev));
        for (pd_conn *c = pd.conns; c && ev; c = c->next)
            if (c->session == s->id) {
                c->scene_version = s->net_scene_version;
                pd_conn_send(c, pd_msg_new(c->id, ev, strlen(ev)));
            }
        free(ev);
    }
    if (!new_frame) return;
    if (has_packed) {
        pd_frame *f = pd_frame_new(&packed);
        for (int k = 0; k < PD_NMASK; k++) {
            pd_frame_unref(s->latest[k]);
            s->latest[k] = pd_frame_ref(f);
            s->latest_seq[k] = s->encoded_seq;
        }
        pd_tissue_stream_replayed(&s->tissue, f);
        pd_frame_unref(f);
    }
    if (s->rec) {
        pd_frame *f = frame_for(s, PD_FIELD_ALL);
        for (size_t i = 0; f && i < f->pk.nmsg; i++)
            pd_record_put(s->rec, PD_REC_FRAME, pd_now(), f->pk.data + f->pk.off[i], f->pk.len[i]);
    }
    double now = pd_now();
    for (pd_conn *c = pd.conns; c; c = c->next) {
        if (c->session != s->id || c->closing) continue;
        /* a subscriber's own rate: hold back frames that come sooner than it asked for; the
         * newest held one goes out when its time comes, so a paused scene still arrives */
        double wait = c->rate_hz > 0 ? 0.9 / c->rate_hz - (now - c->last_frame_t) : 0;
        if (wait > 0) {
            pd_frame_unref(c->deferred);
            c->deferred = pd_frame_ref(frame_for(s, c->fields));
            lws_set_timer_usecs(c->wsi, (lws_usec_t)(wait * 1e6) + 1);
            continue;
        }
        drop_deferred(c);
        c->last_frame_t = now;
        offer_frame(c, s, frame_for(s, c->fields));
        if (c->view_after_scene) {
            c->view_after_scene = 0;
            if (c->pending) c->view_after_frame = 1 + (c->cur != NULL) + (c->pending_key != NULL);
            else send_view(c);
        }
    }
}

void pd_service_sessions(void)
{
    for (int i = 0; i < pd.nsessions; i++) service_session(pd.sessions[i]);
    for (int i = pd.nsessions - 1; i >= 0; i--)
        if (pd.sessions[i]->reaped) pd_remove_session(pd.sessions[i]);
}

static int write_next(pd_conn *c)
{
    if (c->closing && !c->q.head) {
        lws_close_reason(c->wsi, (enum lws_close_status)c->close_code, (unsigned char *)c->close_reason,
                         strlen(c->close_reason));
        return -1;
    }
    if (c->q.head) {
        pd_msg *m = pd_msgq_pop(&c->q);
        int n = lws_write(c->wsi, m->buf + LWS_PRE, m->len, LWS_WRITE_TEXT);
        size_t len = m->len;
        pd_msg_free(m);
        if (n < (int)len) return -1;
        atomic_fetch_add(&pd_stat.bytes_sent, len);
    } else if (c->cur || c->pending_key || c->pending) {
        if (!c->cur) {
            pd_frame **next = c->pending_key ? &c->pending_key : &c->pending;
            c->cur = *next;
            *next = NULL;
            c->cur_msg = 0;
            c->skipped = 0;
        }
        const ptp_packed *pk = &c->cur->pk;
        size_t len = pk->len[c->cur_msg];
        int n = lws_write(c->wsi, pk->data + pk->off[c->cur_msg], len, LWS_WRITE_BINARY);
        if (n < (int)len) return -1;
        atomic_fetch_add(&pd_stat.bytes_sent, len);
        if (++c->cur_msg == pk->nmsg) {
            pd_frame_unref(c->cur);
            c->cur = NULL;
            atomic_fetch_add(&pd_stat.frames_sent, 1);
            if (c->view_after_frame && --c->view_after_frame == 0) send_view(c);
        }
    }
    if (c->q.head || c->cur || c->pending_key || c->pending || c->closing) lws_callback_on_writable(c->wsi);
    return 0;
}

static int url_role(struct lws *wsi, int *has_token)
{
    char buf[256];
    const char *tok = lws_get_urlarg_by_name(wsi, "token=", buf, sizeof buf);
    *has_token = tok != NULL;
    return tok ? pd_config_role(&pd.cfg, tok) : 0;
}

static void conn_release(pd_conn *c)
{
    if (!c->established) return;
    c->established = 0;
    if (c->prev) c->prev->next = c->next;
    else pd.conns = c->next;
    if (c->next) c->next->prev = c->prev;
    pd.nconns--;
    atomic_fetch_sub(&pd_stat.viewers, 1);
    pd_session *s = pd_find_session(c->session);
    if (s) s->nviewers--;
    pd_msgq_clear(&c->q);
    pd_frame_unref(c->cur);
    pd_frame_unref(c->pending_key);
    pd_frame_unref(c->pending);
    pd_frame_unref(c->deferred);
    ptp_buf_free(&c->rx);
}

int pd_ws_callback(struct lws *wsi, enum lws_callback_reasons reason, void *user, void *in, size_t len)
{
    pd_conn *c = user;
    int has_token;
    switch (reason) {
    case LWS_CALLBACK_FILTER_PROTOCOL_CONNECTION: {
        int role = url_role(wsi, &has_token);
        if (pd.nconns >= pd.cfg.max_connections || (has_token && !role)) {
            atomic_fetch_add(&pd_stat.connections_rejected, 1);
            return 1;
        }
        return 0;
    }
    case LWS_CALLBACK_ESTABLISHED: {
        memset(c, 0, sizeof *c);
        c->wsi = wsi;
        c->id = ++pd.next_conn_id;
        int role = url_role(wsi, &has_token);
        c->role = has_token ? role : pd.cfg.anonymous_role;
        c->bucket = pd.cfg.commands_burst;
        c->bucket_t = pd_now();
        c->fields = PD_FIELD_ALL;
        c->established = 1;
        int sndbuf = pd.cfg.socket_send_buffer;
        setsockopt(lws_get_socket_fd(wsi), SOL_SOCKET, SO_SNDBUF, &sndbuf, sizeof sndbuf);
        c->next = pd.conns;
        if (pd.conns) pd.conns->prev = c;
        pd.conns = c;
        pd.nconns++;
        atomic_fetch_add(&pd_stat.viewers, 1);
        atomic_fetch_add(&pd_stat.connections_total, 1);
        return 0;
    }
    case LWS_CALLBACK_CLOSED:
        conn_release(c);
        return 0;
    case LWS_CALLBACK_RECEIVE:
        if (c->closing) return 0;
        if (!c->rx_active) {
            c->rx_active = 1;
            c->rx.len = 0;
            c->rx_binary = lws_frame_is_binary(wsi);
        }
        if (c->rx.len + len > pd.cfg.max_message_bytes) {
            static const char why[] = "message too large";
            lws_close_reason(wsi, LWS_CLOSE_STATUS_MESSAGE_TOO_LARGE, (unsigned char *)why, sizeof why - 1);
            atomic_fetch_add(&pd_stat.commands[PTP_ERR_TOO_LARGE], 1);
            return -1;
        }
        if (ptp_buf_reserve(&c->rx, len + 1) != 0) return -1;
        memcpy(c->rx.data + c->rx.len, in, len);
        c->rx.len += len;
        if (!lws_is_final_fragment(wsi) || lws_remaining_packet_payload(wsi)) return 0;
        c->rx_active = 0;
        if (c->rx_binary) {
            atomic_fetch_add(&pd_stat.commands[PTP_ERR_BAD_REQUEST], 1);
            pd_conn_send_text(c, ptp_reply_error(NULL, PTP_ERR_BAD_REQUEST,
                                                 "clients send JSON text messages; binary is server to client only"));
        } else {
            pd_handle_text(c, (const char *)c->rx.data, c->rx.len);
        }
        if (c->rx.cap > 65536) ptp_buf_free(&c->rx);
        return 0;
    case LWS_CALLBACK_SERVER_WRITEABLE:
        return write_next(c);
    case LWS_CALLBACK_TIMER:
        if (c->deferred) {
            pd_session *s = pd_find_session(c->session);
            c->last_frame_t = pd_now();
            if (s) offer_frame(c, s, c->deferred);
            pd_frame_unref(c->deferred);
            c->deferred = NULL;
        }
        return 0;
    case LWS_CALLBACK_EVENT_WAIT_CANCELLED:
        pd_service_sessions();
        return 0;
    default:
        return 0;
    }
}
