/* The haptic link's wire format: every message survives encode -> decode, every malformed
 * datagram is refused with a reason, and the model and capability checks hold. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "protocol.h"

static ptb_msg sample(int type)
{
    ptb_msg m;
    memset(&m, 0, sizeof m);
    m.h = (ptb_header){.type = (uint8_t)type, .device = 1, .flags = 3, .seq = 0xA1B2C3D4u, .session = 77};
    switch (type) {
    case PTT_MSG_HELLO:
        m.h.device = 0;
        m.u.hello.t_ns = 123456789012345ull;
        strcpy(m.u.hello.token, "s3cret-token");
        m.u.hello.ndevices = 2;
        for (int d = 0; d < 2; d++) {
            ptb_caps *c = &m.u.hello.caps[d];
            strcpy(c->name, d ? "right" : "left");
            c->max_force_n = 3.3;
            c->max_stiffness_n_per_m = 700 + d;
            c->max_damping_ns_per_m = 5;
            for (int i = 0; i < 3; i++) {
                c->workspace_min_m[i] = -0.05 - 0.01 * i;
                c->workspace_max_m[i] = 0.05 + 0.01 * i;
            }
        }
        break;
    case PTT_MSG_WELCOME: m.u.welcome = (ptb_welcome){.t_ns = 42, .session = 9, .model_rate_hz = 500}; break;
    case PTT_MSG_REJECT:
        m.u.reject.code = PTT_REJECT_TOKEN;
        strcpy(m.u.reject.message, "the token is not the bridge token");
        break;
    case PTT_MSG_STATE:
        m.u.state = (ptb_state){.t_ns = 5, .pos_m = {0.01, -0.02, 0.03}, .vel_m_s = {1e-3, 2e-3, -3e-3},
                                .force_n = {-1.5, 0.25, 3.0}, .buttons = 2, .latch = PTT_LATCH_LINK, .model_seq = 99};
        break;
    case PTT_MSG_MODEL:
        m.u.model = (ptb_model){.t_ns = 6, .state_t_ns = 5, .anchor_m = {0.1, 0.2, 0.3}, .anchor_vel_m_s = {1, 2, 3},
                                .force_n = {-0.5, 0.5, 1}, .k_n_per_m = {400, 300, 200, 10, 20, 30},
                                .b_ns_per_m = {1, 2, 3, 0.1, 0.2, 0.3}};
        break;
    case PTT_MSG_PING:
    case PTT_MSG_PONG: m.u.ping = (ptb_ping){.t1_ns = 1, .t2_ns = 2, .t3_ns = 3}; break;
    case PTT_MSG_BYE: m.u.bye_reason = 7; break;
    default: break;
    }
    return m;
}

static void round_trip_every_type(void)
{
    for (int type = PTT_MSG_HELLO; type <= PTT_MSG_BYE; type++) {
        ptb_msg in = sample(type), out;
        uint8_t buf[PTB_MAX_MSG];
        size_t n = ptb_encode(&in, buf);
        char err[128] = "";
        CHECK_MSG(n >= 16 && n <= PTB_MAX_MSG, "type %d encodes to %zu bytes", type, n);
        CHECK_MSG(ptb_decode(buf, n, &out, err, sizeof err) == 0, "type %d: %s", type, err);
        CHECK_MSG(memcmp(&in.h, &out.h, sizeof in.h) == 0, "type %d: header differs", type);
        /* Compare field by field through a second encoding: equal bytes, equal message. */
        uint8_t again[PTB_MAX_MSG];
        CHECK_EQ_INT(ptb_encode(&out, again), n);
        CHECK_MSG(memcmp(buf, again, n) == 0, "type %d: re-encoding differs", type);
    }
    ptb_msg in = sample(PTT_MSG_MODEL), out;
    uint8_t buf[PTB_MAX_MSG];
    char err[128];
    ptb_decode(buf, ptb_encode(&in, buf), &out, err, sizeof err);
    CHECK_NEAR(out.u.model.k_n_per_m[5], 30, 0);
    CHECK_NEAR(out.u.model.anchor_vel_m_s[2], 3, 0);
    in = sample(PTT_MSG_HELLO);
    ptb_decode(buf, ptb_encode(&in, buf), &out, err, sizeof err);
    CHECK(strcmp(out.u.hello.token, "s3cret-token") == 0);
    CHECK(strcmp(out.u.hello.caps[1].name, "right") == 0);
    CHECK_NEAR(out.u.hello.caps[1].workspace_max_m[2], 0.07, 0);
}

static void little_endian_layout(void)
{
    /* The header as README.md documents it: magic "PTHB", version, type, device, flags, seq, session. */
    ptb_msg m = sample(PTT_MSG_ARM);
    uint8_t buf[PTB_MAX_MSG];
    CHECK_EQ_INT(ptb_encode(&m, buf), 16);
    CHECK(memcmp(buf, "PTHB", 4) == 0);
    CHECK_EQ_INT(buf[4], PTB_VERSION);
    CHECK_EQ_INT(buf[5], PTT_MSG_ARM);
    CHECK_EQ_INT(buf[8], 0xD4);
    CHECK_EQ_INT(buf[11], 0xA1);
    CHECK_EQ_INT(buf[12], 77);
    m = sample(PTT_MSG_STATE);
    CHECK_EQ_INT(ptb_encode(&m, buf), 112);
    double x;
    memcpy(&x, buf + 24, 8);
    CHECK_NEAR(x, 0.01, 0);
    CHECK_EQ_INT(ptb_encode(&(ptb_msg){.h = {.type = PTT_MSG_MODEL}}, buf), 200);
    CHECK_EQ_INT(ptb_encode(&(ptb_msg){.h = {.type = PTT_MSG_HELLO}}, buf), 256);
}

static int refused(const uint8_t *buf, size_t n, const char *expect)
{
    ptb_msg out;
    char err[128] = "";
    int rc = ptb_decode(buf, n, &out, err, sizeof err);
    if (rc == 0) return 0;
    if (expect && !strstr(err, expect)) {
        CHECK_MSG(0, "error \"%s\" does not mention \"%s\"", err, expect);
    }
    return 1;
}

static void malformed_datagrams_refused(void)
{
    for (int type = PTT_MSG_HELLO; type <= PTT_MSG_BYE; type++) {
        ptb_msg m = sample(type);
        uint8_t buf[PTB_MAX_MSG + 1];
        size_t n = ptb_encode(&m, buf);
        for (size_t cut = 0; cut < n; cut++) CHECK_MSG(refused(buf, cut, NULL), "type %d cut to %zu accepted", type, cut);
        buf[n] = 0;
        CHECK_MSG(refused(buf, n + 1, "must be"), "type %d with a byte more accepted", type);
    }
    ptb_msg m = sample(PTT_MSG_STATE);
    uint8_t buf[PTB_MAX_MSG];
    size_t n = ptb_encode(&m, buf);
    buf[0] ^= 0xFF;
    CHECK(refused(buf, n, "magic"));
    buf[0] ^= 0xFF;
    buf[4] = 2;
    CHECK(refused(buf, n, "version 2"));
    buf[4] = PTB_VERSION;
    buf[5] = 0;
    CHECK(refused(buf, n, "unknown message type 0"));
    buf[5] = 200;
    CHECK(refused(buf, n, "unknown message type 200"));
    buf[5] = PTT_MSG_STATE;
    buf[6] = 2;
    CHECK(refused(buf, n, "device index 2"));
    m = sample(PTT_MSG_HELLO);
    m.u.hello.ndevices = 3;
    CHECK(refused(buf, ptb_encode(&m, buf), "3 devices"));
    m.u.hello.ndevices = 0;
    CHECK(refused(buf, ptb_encode(&m, buf), "0 devices"));
}

static void symmetric_eigenvalues(void)
{
    double ev[3];
    ptb_sym3_eigenvalues((double[6]){3, 1, 2, 0, 0, 0}, ev);
    CHECK_NEAR(ev[0], 1, 1e-12);
    CHECK_NEAR(ev[1], 2, 1e-12);
    CHECK_NEAR(ev[2], 3, 1e-12);
    /* [[2,1,0],[1,2,0],[0,0,5]]: 1, 3, 5 */
    ptb_sym3_eigenvalues((double[6]){2, 2, 5, 1, 0, 0}, ev);
    CHECK_NEAR(ev[0], 1, 1e-12);
    CHECK_NEAR(ev[1], 3, 1e-12);
    CHECK_NEAR(ev[2], 5, 1e-12);
    /* A repeated eigenvalue: 4 I. */
    ptb_sym3_eigenvalues((double[6]){4, 4, 4, 0, 0, 0}, ev);
    CHECK_NEAR(ev[0], 4, 1e-12);
    CHECK_NEAR(ev[2], 4, 1e-12);
    /* [[1,1,1],[1,1,1],[1,1,1]]: 0, 0, 3 */
    ptb_sym3_eigenvalues((double[6]){1, 1, 1, 1, 1, 1}, ev);
    CHECK_NEAR(ev[0], 0, 1e-12);
    CHECK_NEAR(ev[1], 0, 1e-12);
    CHECK_NEAR(ev[2], 3, 1e-12);
    double y[3];
    ptb_sym3_mulv((double[6]){1, 2, 3, 4, 5, 6}, (double[3]){1, 1, 1}, y);
    /* rows: [1 4 6], [4 2 5], [6 5 3] */
    CHECK_NEAR(y[0], 11, 0);
    CHECK_NEAR(y[1], 11, 0);
    CHECK_NEAR(y[2], 14, 0);
}

static void model_and_caps_checks(void)
{
    char err[128];
    ptb_model m = sample(PTT_MSG_MODEL).u.model;
    CHECK(ptb_model_check(&m, err, sizeof err) == 0);
    m.force_n[1] = NAN;
    CHECK(ptb_model_check(&m, err, sizeof err) < 0 && strstr(err, "non-finite"));
    m = sample(PTT_MSG_MODEL).u.model;
    m.anchor_m[0] = INFINITY;
    CHECK(ptb_model_check(&m, err, sizeof err) < 0);
    m = sample(PTT_MSG_MODEL).u.model;
    m.k_n_per_m[3] = 500; /* xy coupling larger than the diagonal: an eigenvalue below zero */
    CHECK(ptb_model_check(&m, err, sizeof err) < 0 && strstr(err, "stiffness"));
    m = sample(PTT_MSG_MODEL).u.model;
    m.b_ns_per_m[2] = -1;
    CHECK(ptb_model_check(&m, err, sizeof err) < 0 && strstr(err, "damping"));

    ptb_caps c = sample(PTT_MSG_HELLO).u.hello.caps[0];
    CHECK(ptb_caps_check(&c, err, sizeof err) == 0);
    c.max_force_n = 0;
    CHECK(ptb_caps_check(&c, err, sizeof err) < 0 && strstr(err, "max force"));
    c = sample(PTT_MSG_HELLO).u.hello.caps[0];
    c.max_stiffness_n_per_m = NAN;
    CHECK(ptb_caps_check(&c, err, sizeof err) < 0 && strstr(err, "stiffness"));
    c = sample(PTT_MSG_HELLO).u.hello.caps[0];
    c.workspace_max_m[1] = c.workspace_min_m[1];
    CHECK(ptb_caps_check(&c, err, sizeof err) < 0 && strstr(err, "workspace axis 1"));
}

CHECK_MAIN("bridge_protocol", CASE(round_trip_every_type), CASE(little_endian_layout),
           CASE(malformed_datagrams_refused), CASE(symmetric_eigenvalues), CASE(model_and_caps_checks))
