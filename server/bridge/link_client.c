#include "link_client.h"

#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include "clock.h"
#include "servo_thread.h"

#define HELLO_PERIOD_NS 200000000u
#define PING_PERIOD_NS 100000000u

static int send_msg(ptb_link_client *c, ptb_msg *m)
{
    uint8_t buf[PTB_MAX_MSG];
    m->h.seq = ++c->seq;
    m->h.session = c->session;
    size_t n = ptb_encode(m, buf);
    return send(c->fd, buf, n, MSG_DONTWAIT) == (ssize_t)n ? 0 : -1;
}

static void mark_lost(ptb_link_client *c)
{
    if (atomic_load(&c->connected)) {
        atomic_store(&c->lost, 1);
        c->links_lost++;
    }
    atomic_store(&c->connected, 0);
    c->session = 0;
}

/* After a failed send: the server's socket gone or not there means the link is down. */
static void send_failed(ptb_link_client *c)
{
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS) {
        c->states_dropped++;
        return;
    }
    mark_lost(c);
}

static void say_hello(ptb_link_client *c)
{
    struct sockaddr_un a = {.sun_family = AF_UNIX};
    memcpy(a.sun_path, c->path, strlen(c->path) + 1);
    /* (Re)connect each time: the server may have been restarted on a new socket. */
    if (connect(c->fd, (struct sockaddr *)&a, sizeof a) < 0) return;
    ptb_msg m = {.h = {.type = PTT_MSG_HELLO}};
    m.u.hello.t_ns = ptb_now_ns();
    memcpy(m.u.hello.token, c->token, sizeof c->token);
    m.u.hello.ndevices = (uint8_t)c->ndevices;
    memcpy(m.u.hello.caps, c->caps, sizeof c->caps);
    c->session = 0;
    (void)send_msg(c, &m);
}

static void on_pong(ptb_link_client *c, const ptb_ping *p, uint64_t t4)
{
    uint64_t rtt = (t4 - p->t1_ns) - (p->t3_ns - p->t2_ns);
    int64_t off = ((int64_t)(p->t2_ns - p->t1_ns) + (int64_t)(p->t3_ns - t4)) / 2;
    int i = c->npings++ % 16;
    c->ping_rtt_ns[i] = rtt;
    c->ping_offset_ns[i] = off;
    /* The probe with the shortest round trip has the least queueing in its offset. */
    int n = c->npings < 16 ? c->npings : 16, best = 0;
    for (int k = 1; k < n; k++)
        if (c->ping_rtt_ns[k] < c->ping_rtt_ns[best]) best = k;
    c->offset_ns = c->ping_offset_ns[best];
}

static void on_model(ptb_link_client *c, const ptb_msg *m, uint64_t now)
{
    int d = m->h.device;
    /* Latest wins within a session; the servo sees one sequence across sessions, so that a
     * restarted server (counting from 1 again) is not mistaken for an old one. */
    if (c->have_model_seq[d] && (int32_t)(m->h.seq - c->model_seq[d]) <= 0) {
        c->models_out_of_order++;
        return;
    }
    c->have_model_seq[d] = 1;
    c->model_seq[d] = m->h.seq;
    ptb_link_model lm = {.m = m->u.model, .seq = ++c->model_count[d]};
    lm.t_local_s = (double)((int64_t)m->u.model.t_ns - c->offset_ns) * 1e-9;
    ptb_slot_write(&c->model[d], &lm, sizeof lm);
    c->models++;
    if (m->u.model.state_t_ns != 0 && now >= m->u.model.state_t_ns) {
        uint64_t bin = (now - m->u.model.state_t_ns) / 10000u;
        c->rtt_bins[bin < PTB_RTT_BINS ? bin : PTB_RTT_BINS - 1]++;
    }
}

static void on_datagram(ptb_link_client *c, const uint8_t *buf, size_t n)
{
    ptb_msg m;
    char err[128];
    uint64_t now = ptb_now_ns();
    if (ptb_decode(buf, n, &m, err, sizeof err) < 0) {
        c->bad_datagrams++;
        return;
    }
    if (m.h.type == PTT_MSG_WELCOME) {
        c->session = m.u.welcome.session;
        c->npings = 0;
        memset(c->have_model_seq, 0, sizeof c->have_model_seq);
        atomic_store(&c->lost, 0);
        atomic_store(&c->connected, 1);
        return;
    }
    if (m.h.type == PTT_MSG_REJECT) {
        snprintf(c->reject_message, sizeof c->reject_message, "%s", m.u.reject.message);
        atomic_store(&c->rejected, m.u.reject.code ? (int)m.u.reject.code : -1);
        return;
    }
    if (!atomic_load(&c->connected) || m.h.session != c->session) {
        c->bad_datagrams++;
        return;
    }
    switch (m.h.type) {
    case PTT_MSG_MODEL: on_model(c, &m, now); break;
    case PTT_MSG_PONG: on_pong(c, &m.u.ping, now); break;
    case PTT_MSG_ARM: atomic_fetch_add(&c->arm_requests, 1); break;
    case PTT_MSG_BYE: mark_lost(c); break;
    default: c->bad_datagrams++; break;
    }
}

static void send_states(ptb_link_client *c)
{
    for (int d = 0; d < c->ndevices && atomic_load(&c->connected); d++) {
        ptb_msg m = {.h = {.type = PTT_MSG_STATE, .device = (uint8_t)d}};
        uint32_t v = ptb_slot_read(&c->state[d], &m.u.state, sizeof m.u.state);
        if (v == 0 || v == c->sent_state_version[d]) continue;
        c->sent_state_version[d] = v;
        if (send_msg(c, &m) < 0) send_failed(c);
        else c->states_sent++;
    }
}

static void *run(void *arg)
{
    ptb_link_client *c = arg;
    uint64_t now = ptb_now_ns();
    uint64_t next_hello = now, next_state = now, next_ping = now;
    while (atomic_load(&c->running)) {
        now = ptb_now_ns();
        int up = atomic_load(&c->connected);
        uint64_t next = up ? (next_state < next_ping ? next_state : next_ping) : next_hello;
        uint64_t wait = next > now ? next - now : 0;
        struct timespec ts = {(time_t)(wait / 1000000000u), (long)(wait % 1000000000u)};
        struct pollfd p = {.fd = c->fd, .events = POLLIN};
        ppoll(&p, 1, &ts, NULL);
        for (;;) {
            uint8_t buf[PTB_MAX_MSG + 1];
            ssize_t n = recv(c->fd, buf, sizeof buf, MSG_DONTWAIT);
            if (n < 0) {
                if (errno == ECONNREFUSED) mark_lost(c);
                break;
            }
            on_datagram(c, buf, (size_t)n);
        }
        now = ptb_now_ns();
        if (!atomic_load(&c->connected)) {
            if (now >= next_hello) {
                say_hello(c);
                next_hello = now + HELLO_PERIOD_NS;
            }
            next_state = next_ping = now;
            continue;
        }
        if (now >= next_state) {
            send_states(c);
            next_state += c->state_period_ns;
            if (next_state < now) next_state = now + c->state_period_ns;
        }
        if (now >= next_ping && atomic_load(&c->connected)) {
            ptb_msg m = {.h = {.type = PTT_MSG_PING}};
            m.u.ping.t1_ns = now;
            if (send_msg(c, &m) < 0) send_failed(c);
            next_ping = now + PING_PERIOD_NS;
        }
    }
    return NULL;
}

int ptb_link_client_start(ptb_link_client *c, const char *path, const char *token, int ndevices,
                          const ptb_caps *caps, double state_rate_hz, char *err, size_t errsz)
{
    memset(c, 0, sizeof *c);
    c->fd = -1;
    if (strlen(path) == 0 || strlen(path) >= sizeof c->path) {
        snprintf(err, errsz, "link: the socket path must be 1..%zu characters", sizeof c->path - 1);
        return -1;
    }
    if (strlen(token) == 0 || strlen(token) > PTB_TOKEN_LEN) {
        snprintf(err, errsz, "link: the bridge token must be 1..%d characters", PTB_TOKEN_LEN);
        return -1;
    }
    if (!(state_rate_hz >= 200 && state_rate_hz <= 1000)) {
        snprintf(err, errsz, "link: state rate %g Hz outside 200..1000", state_rate_hz);
        return -1;
    }
    if (ndevices < 1 || ndevices > PTB_MAX_DEVICES) {
        snprintf(err, errsz, "link: %d devices (1..%d)", ndevices, PTB_MAX_DEVICES);
        return -1;
    }
    snprintf(c->path, sizeof c->path, "%s", path);
    snprintf(c->token, sizeof c->token, "%s", token);
    c->ndevices = ndevices;
    memcpy(c->caps, caps, (size_t)ndevices * sizeof *caps);
    c->state_period_ns = (uint64_t)(1e9 / state_rate_hz);
    for (int d = 0; d < PTB_MAX_DEVICES; d++) {
        ptb_slot_init(&c->model[d]);
        ptb_slot_init(&c->state[d]);
    }
    c->fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    /* Autobind: the kernel gives this end a unique abstract address the server can answer. */
    struct sockaddr_un self = {.sun_family = AF_UNIX};
    if (c->fd < 0 || bind(c->fd, (struct sockaddr *)&self, sizeof(sa_family_t)) < 0) {
        snprintf(err, errsz, "link: cannot create the socket: %s", strerror(errno));
        if (c->fd >= 0) close(c->fd);
        return -1;
    }
    atomic_init(&c->running, 1);
    int rt;
    /* Below the servo, above everything else: the link is part of the haptic loop. */
    int rc = ptb_thread_create(&c->thread, run, c, 2, &rt);
    if (rc != 0) {
        close(c->fd);
        snprintf(err, errsz, "link: cannot start the link thread: %s", strerror(rc));
        return -1;
    }
    c->started = 1;
    return 0;
}

void ptb_link_client_stop(ptb_link_client *c)
{
    if (!c->started) return;
    atomic_store(&c->running, 0);
    pthread_join(c->thread, NULL);
    if (atomic_load(&c->connected)) {
        ptb_msg m = {.h = {.type = PTT_MSG_BYE}};
        (void)send_msg(c, &m);
    }
    close(c->fd);
    c->started = 0;
}

void ptb_link_client_put_state(ptb_link_client *c, int dev, const ptb_state *s)
{
    ptb_slot_write(&c->state[dev], s, sizeof *s);
}

int ptb_link_client_model(ptb_link_client *c, int dev, ptb_link_model *out, uint32_t *version)
{
    return ptb_slot_try_read(&c->model[dev], out, sizeof *out, version);
}

uint64_t ptb_link_client_rtt_count(const ptb_link_client *c)
{
    uint64_t n = 0;
    for (int i = 0; i < PTB_RTT_BINS; i++) n += c->rtt_bins[i];
    return n;
}

double ptb_link_client_rtt_ms(const ptb_link_client *c, double q)
{
    uint64_t total = ptb_link_client_rtt_count(c);
    if (total == 0) return -1;
    uint64_t want = (uint64_t)(q * (double)(total - 1)) + 1, acc = 0;
    for (int i = 0; i < PTB_RTT_BINS; i++) {
        acc += c->rtt_bins[i];
        /* The middle of the 10 us bin. */
        if (acc >= want) return (i + 0.5) * 0.01;
    }
    return PTB_RTT_BINS * 0.01;
}
