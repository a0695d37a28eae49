/* A replay session: serves a recording to viewers with its original timing. Frames go out as
 * they were recorded (their session field rewritten to this session's id); scene and events
 * are pushed again; commands and replies in the file are skipped. */
#include "daemon.h"
#include "record.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* Sleeps until the monotonic deadline; 1 when asked to stop. */
static int sleep_until(pd_session *s, double deadline)
{
    struct timespec ts;
    double whole = floor(deadline);
    ts.tv_sec = (time_t)whole;
    ts.tv_nsec = (long)((deadline - whole) * 1e9);
    pthread_mutex_lock(&s->lock);
    while (!s->stop && pd_now() < deadline)
        if (pthread_cond_timedwait(&s->wake, &s->lock, &ts) != 0) break;
    int stop = s->stop;
    pthread_mutex_unlock(&s->lock);
    return stop;
}

static void set_scene(pd_session *s, const unsigned char *text, size_t len)
{
    json_t *o = json_loadb((const char *)text, len, 0, NULL);
    json_t *data = json_object_get(o, "data");
    if (json_is_object(data)) {
        json_object_set_new(data, "session", json_integer(s->id));
        json_object_set_new(data, "replay", json_string(s->replay_path));
        char *scene = json_dumps(data, JSON_COMPACT);
        pthread_mutex_lock(&s->lock);
        free(s->scene);
        s->scene = scene;
        s->scene_version++;
        pthread_mutex_unlock(&s->lock);
    }
    json_decref(o);
}

void *pd_session_replay_main(void *arg)
{
    pd_session *s = arg;
    char err[sizeof s->error];
    FILE *f = pd_record_open_read(s->replay_path, err, sizeof err);
    pthread_mutex_lock(&s->lock);
    s->state = f ? PD_REPLAY : PD_FAILED;
    if (!f) memcpy(s->error, err, sizeof err);
    pthread_mutex_unlock(&s->lock);
    lws_cancel_service(pd.ctx);
    double t0 = pd_now();
    ptp_buf frame = {0};
    size_t offs[1024], lens[1024], nmsg = 0;
    int kind, rc = 0;
    double t;
    unsigned char *data;
    size_t len;
    while (f && (rc = pd_record_next(f, &kind, &t, &data, &len)) == 1) {
        if (sleep_until(s, t0 + t)) {
            free(data);
            break;
        }
        ptp_header h;
        if (kind == PD_REC_FRAME && ptp_header_read(data, len, &h) == 0) {
            if (h.chunk_offset == 0) frame.len = nmsg = 0;
            if (nmsg < 1024 && ptp_buf_reserve(&frame, LWS_PRE + len) == 0) {
                data[4] = (unsigned char)s->id;
                data[5] = (unsigned char)(s->id >> 8);
                data[6] = (unsigned char)(s->id >> 16);
                data[7] = (unsigned char)(s->id >> 24);
                frame.len += LWS_PRE;
                offs[nmsg] = frame.len;
                lens[nmsg++] = len;
                memcpy(frame.data + frame.len, data, len);
                frame.len += len;
            }
            if ((uint64_t)h.chunk_offset + h.chunk_len == h.total_len && nmsg) {
                ptp_packed pk = {.data = frame.data, .nmsg = nmsg, .pre = LWS_PRE};
                pk.off = malloc(nmsg * sizeof *pk.off);
                pk.len = malloc(nmsg * sizeof *pk.len);
                if (pk.off && pk.len) {
                    memcpy(pk.off, offs, nmsg * sizeof *offs);
                    memcpy(pk.len, lens, nmsg * sizeof *lens);
                    for (size_t i = 0; i < nmsg; i++) pk.bytes += lens[i];
                    frame = (ptp_buf){0};
                    pthread_mutex_lock(&s->lock);
                    if (s->slot_has_packed) ptp_packed_free(&s->slot_packed);
                    s->slot_packed = pk;
                    s->slot_has_packed = 1;
                    s->slot_time = s->sim_time = h.sim_time;
                    s->slot_seq++;
                    pthread_mutex_unlock(&s->lock);
                    lws_cancel_service(pd.ctx);
                } else {
                    free(pk.off);
                    free(pk.len);
                }
                nmsg = 0;
                frame.len = 0;
            }
        } else if (kind == PD_REC_PUSH) {
            if (strstr((const char *)data, "\"event\":\"scene\"")) {
                set_scene(s, data, len);
            } else {
                pd_msg *m = pd_msg_new(0, (const char *)data, len);
                /* the latest view is kept for those who subscribe later, as in a live session */
                char *view = strstr((const char *)data, "\"event\":\"view\"") ? strndup((const char *)data, len) : NULL;
                pthread_mutex_lock(&s->lock);
                pd_msgq_push(&s->out, m);
                if (view) {
                    free(s->replay_view);
                    s->replay_view = view;
                }
                pthread_mutex_unlock(&s->lock);
            }
            lws_cancel_service(pd.ctx);
        }
        free(data);
    }
    ptp_buf_free(&frame);
    if (f) {
        fclose(f);
        pthread_mutex_lock(&s->lock);
        if (rc < 0) snprintf(s->error, sizeof s->error, "recording damaged after %.3f s", pd_now() - t0);
        else snprintf(s->error, sizeof s->error, "replay finished");
        pthread_mutex_unlock(&s->lock);
    }
    pthread_mutex_lock(&s->lock);
    while (!s->stop) pthread_cond_wait(&s->wake, &s->lock);
    pthread_mutex_unlock(&s->lock);
    return NULL;
}
