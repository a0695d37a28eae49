/* A partus.v1 client on the libwebsockets client API: authenticates with a URL token, says
 * hello, subscribes, decodes frames with libpartus-proto, pauses the session and checks that
 * the paused frame carries the poses get_state reports.
 *   server_lws_client PORT TOKEN        prints PASS/FAIL lines, exit status 0 when all pass */
#include "partus/proto.h"

#include <jansson.h>
#include <libwebsockets.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static struct {
    int done, failed, established, hello_ok, subscribed, nbody, frames, keyframes, paused;
    int bad_quat, wrong_nbody, scene_first, matched;
    double state_time;
    double state_pose[16][7];
    json_t *pending[4];
    int npending;
    ptp_assembler asm_;
    ptp_buf rx;
} st;

static void queue(const char *text) { st.pending[st.npending++] = json_string(text); }

static void check(const char *name, int ok)
{
    printf("%s server_lws_client/%s\n", ok ? "PASS" : "FAIL", name);
    if (!ok) st.failed = 1;
}

static void on_text(const char *text, size_t len)
{
    json_t *o = json_loadb(text, len, 0, NULL);
    if (!o) return;
    json_t *ev = json_object_get(o, "event");
    if (ev && strcmp(json_string_value(ev), "scene") == 0) {
        st.nbody = (int)json_array_size(json_object_get(json_object_get(o, "data"), "bodies"));
        st.scene_first = st.frames == 0;
    }
    json_int_t id = json_integer_value(json_object_get(o, "id"));
    int ok = json_is_true(json_object_get(o, "ok"));
    json_t *res = json_object_get(o, "result");
    if (id == 1) st.hello_ok = ok && strcmp(json_string_value(json_object_get(res, "role")), "instructor") == 0;
    if (id == 2) st.subscribed = ok;
    if (id == 3 && ok) {
        st.paused = 1;
        queue("{\"id\":4,\"op\":\"get_state\"}");
    }
    if (id == 4 && ok) {
        st.state_time = json_number_value(json_object_get(res, "time_s"));
        json_t *bodies = json_object_get(res, "bodies");
        for (size_t i = 0; i < json_array_size(bodies) && i < 16; i++) {
            json_t *b = json_array_get(bodies, i);
            for (int k = 0; k < 3; k++)
                st.state_pose[i][k] = json_number_value(json_array_get(json_object_get(b, "pos_m"), (size_t)k));
            for (int k = 0; k < 4; k++)
                st.state_pose[i][3 + k] = json_number_value(json_array_get(json_object_get(b, "quat_xyzw"), (size_t)k));
        }
    }
    json_decref(o);
}

static void on_binary(const uint8_t *msg, size_t len)
{
    if (ptp_assemble(&st.asm_, msg, len) != 1) return;
    ptp_frame_view v;
    if (ptp_parse_payload(st.asm_.raw.data, st.asm_.raw.len, &v) != 0) return;
    st.frames++;
    if (st.asm_.head.flags & PTP_F_KEYFRAME) st.keyframes++;
    if ((int)v.nbody != st.nbody) st.wrong_nbody++;
    for (uint32_t i = 0; i < v.nbody; i++) {
        double n = 0;
        for (int k = 3; k < 7; k++) n += pow(ptp_f32_at(v.poses, 7 * i + k), 2);
        if (fabs(n - 1) > 1e-5) st.bad_quat++;
    }
    if (st.frames == 30) queue("{\"id\":3,\"op\":\"pause\"}");
    if (st.state_time > 0 && st.asm_.head.sim_time == st.state_time && v.nbody <= 16) {
        int ok = 1;
        for (uint32_t i = 0; i < v.nbody; i++)
            for (int k = 0; k < 7; k++)
                ok &= fabs(ptp_f32_at(v.poses, 7 * i + k) - st.state_pose[i][k]) <= 1e-6;
        st.matched = ok ? 1 : -1;
        st.done = 1;
    }
}

static int callback(struct lws *wsi, enum lws_callback_reasons reason, void *user, void *in, size_t len)
{
    (void)user;
    switch (reason) {
    case LWS_CALLBACK_CLIENT_ESTABLISHED:
        st.established = 1;
        queue("{\"id\":1,\"op\":\"hello\",\"args\":{\"client\":\"server_lws_client\"}}");
        queue("{\"id\":2,\"op\":\"subscribe\",\"args\":{\"rate_hz\":30}}");
        lws_callback_on_writable(wsi);
        break;
    case LWS_CALLBACK_CLIENT_RECEIVE:
        if (ptp_buf_reserve(&st.rx, len) != 0) return -1;
        memcpy(st.rx.data + st.rx.len, in, len);
        st.rx.len += len;
        if (!lws_is_final_fragment(wsi) || lws_remaining_packet_payload(wsi)) break;
        if (lws_frame_is_binary(wsi)) on_binary(st.rx.data, st.rx.len);
        else on_text((const char *)st.rx.data, st.rx.len);
        st.rx.len = 0;
        if (st.npending) lws_callback_on_writable(wsi);
        break;
    case LWS_CALLBACK_CLIENT_WRITEABLE:
        if (st.npending) {
            const char *t = json_string_value(st.pending[0]);
            size_t n = strlen(t);
            unsigned char buf[LWS_PRE + 512];
            memcpy(buf + LWS_PRE, t, n);
            if (lws_write(wsi, buf + LWS_PRE, n, LWS_WRITE_TEXT) < (int)n) return -1;
            json_decref(st.pending[0]);
            memmove(st.pending, st.pending + 1, sizeof st.pending[0] * (size_t)--st.npending);
            if (st.npending) lws_callback_on_writable(wsi);
        }
        break;
    case LWS_CALLBACK_CLIENT_CONNECTION_ERROR:
    case LWS_CALLBACK_CLIENT_CLOSED:
        st.done = 1;
        break;
    default:
        break;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: server_lws_client PORT TOKEN\n");
        return 2;
    }
    static struct lws_protocols protocols[] = {{PTP_SUBPROTOCOL, callback, 0, 65536, 0, NULL, 0}, {NULL, NULL, 0, 0, 0, NULL, 0}};
    struct lws_context_creation_info info;
    memset(&info, 0, sizeof info);
    info.port = CONTEXT_PORT_NO_LISTEN;
    info.protocols = protocols;
    lws_set_log_level(LLL_ERR, NULL);
    struct lws_context *ctx = lws_create_context(&info);
    char path[256];
    snprintf(path, sizeof path, "/?token=%s", argv[2]);
    struct lws_client_connect_info ci;
    memset(&ci, 0, sizeof ci);
    ci.context = ctx;
    ci.address = "127.0.0.1";
    ci.port = atoi(argv[1]);
    ci.path = path;
    ci.host = ci.address;
    ci.origin = ci.address;
    ci.protocol = PTP_SUBPROTOCOL;
    if (!ctx || !lws_client_connect_via_info(&ci)) {
        check("connect", 0);
        return 1;
    }
    for (int i = 0; i < 20000 && !st.done; i++) lws_service(ctx, 0);
    lws_context_destroy(ctx);
    check("handshake_and_hello", st.established && st.hello_ok);
    check("scene_before_frames", st.subscribed && st.scene_first && st.nbody > 0);
    check("frames_decode", st.frames >= 30 && st.keyframes == st.frames && !st.wrong_nbody && !st.bad_quat);
    check("paused_frame_matches_state", st.paused && st.matched == 1);
    ptp_assembler_free(&st.asm_);
    ptp_buf_free(&st.rx);
    return st.failed;
}
