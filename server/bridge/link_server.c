#include "link_server.h"

#include <errno.h>
#include <poll.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "clock.h"
#include "seqlock.h"
#include "servo_thread.h"

struct ptb_link_server {
    ptb_link_server_def def;
    char path[sizeof(((struct sockaddr_un *)0)->sun_path)];
    char token[PTB_TOKEN_LEN + 1];
    int fd, wake;
    pthread_t thread;
    atomic_int running;
    atomic_uint session; /* 0 while no bridge is connected */
    atomic_uint arm_requests;
    ptb_slot state[PTB_MAX_DEVICES];
    ptb_slot model[PTB_MAX_DEVICES];
    /* link thread only */
    struct sockaddr_un peer;
    socklen_t peer_len;
    uint64_t last_heard_ns;
    uint32_t sent_model_version[PTB_MAX_DEVICES];
    _Atomic uint32_t state_version_base[PTB_MAX_DEVICES]; /* read by the simulation thread */
    uint32_t seq, arm_sent, next_session;
    /* info, under lock */
    pthread_mutex_t lock;
    ptb_link_server_info info;
};

_Static_assert(sizeof(ptb_model) <= PTB_SLOT_BYTES && sizeof(ptb_state) <= PTB_SLOT_BYTES, "slot too small");

static void wake_up(ptb_link_server *s)
{
    uint64_t one = 1;
    /* A full eventfd counter (EAGAIN) already means "wake up". */
    ssize_t rc = write(s->wake, &one, sizeof one);
    (void)rc;
}

ptb_link_server_def ptb_link_server_default_def(void)
{
    return (ptb_link_server_def){.model_rate_hz = 500, .peer_timeout_s = 1.0, .realtime = 1};
}

static void note_error(ptb_link_server *s, const char *msg)
{
    pthread_mutex_lock(&s->lock);
    s->info.bad_datagrams++;
    snprintf(s->info.last_error, sizeof s->info.last_error, "%s", msg);
    pthread_mutex_unlock(&s->lock);
}

static int send_to_peer(ptb_link_server *s, ptb_msg *m)
{
    uint8_t buf[PTB_MAX_MSG];
    m->h.seq = ++s->seq;
    m->h.session = atomic_load(&s->session);
    size_t n = ptb_encode(m, buf);
    ssize_t rc = sendto(s->fd, buf, n, MSG_DONTWAIT, (struct sockaddr *)&s->peer, s->peer_len);
    return rc == (ssize_t)n ? 0 : -1;
}

static void disconnect(ptb_link_server *s)
{
    atomic_store(&s->session, 0);
    pthread_mutex_lock(&s->lock);
    s->info.connected = 0;
    s->info.session = 0;
    pthread_mutex_unlock(&s->lock);
}

static void reply_to(ptb_link_server *s, const struct sockaddr_un *to, socklen_t len, ptb_msg *m)
{
    uint8_t buf[PTB_MAX_MSG];
    m->h.seq = ++s->seq;
    size_t n = ptb_encode(m, buf);
    /* Best effort: a sender that vanished needs no answer. */
    ssize_t rc = sendto(s->fd, buf, n, MSG_DONTWAIT, (const struct sockaddr *)to, len);
    (void)rc;
}

static void reject(ptb_link_server *s, const struct sockaddr_un *to, socklen_t len, int code, const char *why)
{
    ptb_msg m = {.h = {.type = PTT_MSG_REJECT}};
    m.u.reject.code = (uint32_t)code;
    snprintf(m.u.reject.message, sizeof m.u.reject.message, "%s", why);
    reply_to(s, to, len, &m);
    pthread_mutex_lock(&s->lock);
    s->info.rejected_hellos++;
    snprintf(s->info.last_error, sizeof s->info.last_error, "refused a bridge: %s", why);
    pthread_mutex_unlock(&s->lock);
}

static int same_peer(const ptb_link_server *s, const struct sockaddr_un *a, socklen_t len)
{
    return len == s->peer_len && memcmp(a, &s->peer, len) == 0;
}

static void on_hello(ptb_link_server *s, const ptb_msg *m, const struct sockaddr_un *from, socklen_t len)
{
    char why[128];
    if (strcmp(m->u.hello.token, s->token) != 0) {
        reject(s, from, len, PTT_REJECT_TOKEN, "the token is not the bridge token");
        return;
    }
    for (int d = 0; d < m->u.hello.ndevices; d++) {
        if (ptb_caps_check(&m->u.hello.caps[d], why, sizeof why) < 0) {
            reject(s, from, len, PTT_REJECT_CAPS, why);
            return;
        }
    }
    uint64_t now = ptb_now_ns();
    int busy = atomic_load(&s->session) != 0 && !same_peer(s, from, len) &&
               now - s->last_heard_ns < (uint64_t)(s->def.peer_timeout_s * 1e9);
    if (busy) {
        reject(s, from, len, PTT_REJECT_BUSY, "another bridge is connected");
        return;
    }
    /* A repeated HELLO from the connected bridge (its WELCOME was lost) keeps the session. */
    if (atomic_load(&s->session) == 0 || !same_peer(s, from, len)) {
        memcpy(&s->peer, from, len);
        s->peer_len = len;
        for (int d = 0; d < PTB_MAX_DEVICES; d++) {
            ptb_state empty;
            s->state_version_base[d] = ptb_slot_read(&s->state[d], &empty, sizeof empty);
            s->sent_model_version[d] = ptb_slot_read(&s->model[d], &(ptb_model){0}, sizeof(ptb_model));
        }
        if (++s->next_session == 0) s->next_session = 1;
        s->arm_sent = atomic_load(&s->arm_requests);
        pthread_mutex_lock(&s->lock);
        s->info.connected = 1;
        s->info.session = s->next_session;
        s->info.ndevices = m->u.hello.ndevices;
        memcpy(s->info.caps, m->u.hello.caps, sizeof s->info.caps);
        pthread_mutex_unlock(&s->lock);
        atomic_store(&s->session, s->next_session);
    }
    s->last_heard_ns = now;
    ptb_msg w = {.h = {.type = PTT_MSG_WELCOME}};
    w.u.welcome.t_ns = now;
    w.u.welcome.session = atomic_load(&s->session);
    w.u.welcome.model_rate_hz = s->def.model_rate_hz;
    send_to_peer(s, &w);
}

static void on_datagram(ptb_link_server *s, const uint8_t *buf, size_t n, const struct sockaddr_un *from,
                        socklen_t len)
{
    ptb_msg m;
    char err[128];
    uint64_t t_recv = ptb_now_ns();
    if (ptb_decode(buf, n, &m, err, sizeof err) < 0) {
        note_error(s, err);
        return;
    }
    if (m.h.type == PTT_MSG_HELLO) {
        on_hello(s, &m, from, len);
        return;
    }
    uint32_t session = atomic_load(&s->session);
    if (session == 0 || !same_peer(s, from, len) || m.h.session != session) {
        note_error(s, "datagram outside the current session");
        return;
    }
    s->last_heard_ns = t_recv;
    switch (m.h.type) {
    case PTT_MSG_STATE:
        ptb_slot_write(&s->state[m.h.device], &m.u.state, sizeof m.u.state);
        pthread_mutex_lock(&s->lock);
        s->info.states++;
        pthread_mutex_unlock(&s->lock);
        break;
    case PTT_MSG_PING: {
        ptb_msg p = {.h = {.type = PTT_MSG_PONG}};
        p.u.ping.t1_ns = m.u.ping.t1_ns;
        p.u.ping.t2_ns = t_recv;
        p.u.ping.t3_ns = ptb_now_ns();
        send_to_peer(s, &p);
        pthread_mutex_lock(&s->lock);
        s->info.pings++;
        pthread_mutex_unlock(&s->lock);
        break;
    }
    case PTT_MSG_BYE: disconnect(s); break;
    default: note_error(s, "message type not sent by a bridge"); break;
    }
}

static void send_models(ptb_link_server *s)
{
    if (atomic_load(&s->session) == 0) return;
    for (int d = 0; d < PTB_MAX_DEVICES; d++) {
        ptb_msg m = {.h = {.type = PTT_MSG_MODEL, .device = (uint8_t)d}};
        uint32_t v = ptb_slot_read(&s->model[d], &m.u.model, sizeof m.u.model);
        if (v == s->sent_model_version[d]) continue;
        s->sent_model_version[d] = v;
        if (send_to_peer(s, &m) < 0) {
            if (errno == ECONNREFUSED || errno == ENOENT) disconnect(s);
            continue;
        }
        pthread_mutex_lock(&s->lock);
        s->info.models_sent++;
        pthread_mutex_unlock(&s->lock);
    }
    uint32_t arm = atomic_load(&s->arm_requests);
    if (arm != s->arm_sent) {
        s->arm_sent = arm;
        ptb_msg a = {.h = {.type = PTT_MSG_ARM}};
        send_to_peer(s, &a);
    }
}

static void *run(void *arg)
{
    ptb_link_server *s = arg;
    struct pollfd p[2] = {{.fd = s->fd, .events = POLLIN}, {.fd = s->wake, .events = POLLIN}};
    while (atomic_load(&s->running)) {
        if (poll(p, 2, 100) < 0 && errno != EINTR) break;
        if (p[1].revents & POLLIN) {
            uint64_t v;
            /* Only the wake-up matters, not the count. */
            ssize_t rc = read(s->wake, &v, sizeof v);
            (void)rc;
        }
        for (;;) {
            uint8_t buf[PTB_MAX_MSG + 1];
            struct sockaddr_un from;
            socklen_t len = sizeof from;
            ssize_t n = recvfrom(s->fd, buf, sizeof buf, MSG_DONTWAIT, (struct sockaddr *)&from, &len);
            if (n < 0) break;
            on_datagram(s, buf, (size_t)n, &from, len);
        }
        send_models(s);
        if (atomic_load(&s->session) != 0 &&
            ptb_now_ns() - s->last_heard_ns > (uint64_t)(s->def.peer_timeout_s * 1e9))
            disconnect(s);
    }
    return NULL;
}

ptb_link_server *ptb_link_server_open(const ptb_link_server_def *def, char *err, size_t errsz)
{
    if (!def->socket_path || !*def->socket_path ||
        strlen(def->socket_path) >= sizeof(((struct sockaddr_un *)0)->sun_path)) {
        snprintf(err, errsz, "haptic link: the socket path must be 1..%zu characters",
                 sizeof(((struct sockaddr_un *)0)->sun_path) - 1);
        return NULL;
    }
    if (!def->token || !*def->token || strlen(def->token) > PTB_TOKEN_LEN) {
        snprintf(err, errsz, "haptic link: the bridge token must be 1..%d characters", PTB_TOKEN_LEN);
        return NULL;
    }
    ptb_link_server *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errsz, "haptic link: out of memory");
        return NULL;
    }
    s->def = *def;
    snprintf(s->path, sizeof s->path, "%s", def->socket_path);
    snprintf(s->token, sizeof s->token, "%s", def->token);
    s->def.socket_path = s->path;
    s->def.token = s->token;
    pthread_mutex_init(&s->lock, NULL);
    for (int d = 0; d < PTB_MAX_DEVICES; d++) {
        ptb_slot_init(&s->state[d]);
        ptb_slot_init(&s->model[d]);
    }
    s->fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    s->wake = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    struct sockaddr_un a = {.sun_family = AF_UNIX};
    memcpy(a.sun_path, s->path, strlen(s->path) + 1);
    struct stat st;
    /* A socket file left by a process that died is replaced; any other file is not touched. */
    if (lstat(s->path, &st) == 0 && S_ISSOCK(st.st_mode)) unlink(s->path);
    if (s->fd < 0 || s->wake < 0 || bind(s->fd, (struct sockaddr *)&a, sizeof a) < 0) {
        snprintf(err, errsz, "haptic link: cannot bind %s: %s", s->path, strerror(errno));
        goto fail;
    }
    chmod(s->path, 0600);
    atomic_init(&s->running, 1);
    int rt = 0;
    int rc = def->realtime ? ptb_thread_create(&s->thread, run, s, 2, &rt) : pthread_create(&s->thread, NULL, run, s);
    if (rc != 0) {
        unlink(s->path);
        snprintf(err, errsz, "haptic link: cannot start the link thread: %s", strerror(rc));
        goto fail;
    }
    return s;
fail:
    if (s->fd >= 0) close(s->fd);
    if (s->wake >= 0) close(s->wake);
    pthread_mutex_destroy(&s->lock);
    free(s);
    return NULL;
}

void ptb_link_server_close(ptb_link_server *s)
{
    if (!s) return;
    atomic_store(&s->running, 0);
    wake_up(s);
    pthread_join(s->thread, NULL);
    if (atomic_load(&s->session) != 0) {
        ptb_msg b = {.h = {.type = PTT_MSG_BYE}};
        send_to_peer(s, &b);
    }
    close(s->fd);
    close(s->wake);
    unlink(s->path);
    pthread_mutex_destroy(&s->lock);
    free(s);
}

void ptb_link_server_get_info(ptb_link_server *s, ptb_link_server_info *out)
{
    pthread_mutex_lock(&s->lock);
    *out = s->info;
    pthread_mutex_unlock(&s->lock);
}

uint32_t ptb_link_server_state(ptb_link_server *s, int dev, ptb_state *out)
{
    if (dev < 0 || dev >= PTB_MAX_DEVICES || atomic_load(&s->session) == 0) return 0;
    ptb_state tmp;
    uint32_t v = ptb_slot_read(&s->state[dev], &tmp, sizeof tmp);
    /* Versions count from the start of the session, so a state of an earlier bridge is none. */
    uint32_t since = v - s->state_version_base[dev];
    if (since == 0) return 0;
    *out = tmp;
    return since;
}

void ptb_link_server_publish(ptb_link_server *s, int dev, const ptb_model *m)
{
    if (dev < 0 || dev >= PTB_MAX_DEVICES) return;
    ptb_model copy = *m;
    if (copy.t_ns == 0) copy.t_ns = ptb_now_ns();
    ptb_slot_write(&s->model[dev], &copy, sizeof copy);
    wake_up(s);
}

void ptb_link_server_arm(ptb_link_server *s)
{
    atomic_fetch_add(&s->arm_requests, 1);
    wake_up(s);
}
