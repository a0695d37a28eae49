/* Streaming benchmark: a real partusd on loopback and real libwebsockets clients.
 *   stream.bytes_per_s_per_viewer.<scenario>  one viewer at 30 Hz, WebSocket payload bytes/s
 *   stream.fps                                frames/s one viewer receives
 *   stream.cmd_rtt_ms.p50 / .p99              get_state round trips through the sim thread
 *   stream.rtf_ratio.<N>_viewers              real-time factor of a flat-out sim with N viewers
 *                                             over that with one viewer, measured side by side:
 *                                             the N viewers alternate between watching the sim and
 *                                             watching a paused second session (no frames)
 *   stream.rtf_realtime.500_viewers           achieved real-time factor at time scale 1 while
 *                                             500 viewers watch (1 = it keeps real time)
 *   stream.net_cpu_us_per_frame.<N>_viewers   CPU time of partusd's network thread per frame
 *                                             delivered to a viewer (independent of other load)
 * Scenarios measured: neck_bench, tissue_demo (a sphere on soft tissue: poses, metrics and tissue
 * keyframes / deltas) and labour (the default labour scene, labour-lot.json). */
#include "partus/proto.h"

#include <jansson.h>
#include <libwebsockets.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define MAX_CONNS 600

typedef struct {
    struct lws *wsi;
    int established, closed;
    uint64_t bytes, frames;
    ptp_buf rx;
    char *out[16];
    int nout;
} bconn;

static struct lws_context *ctx;
static bconn *conns[MAX_CONNS]; /* the viewers of the fan-out measurement */
static int nconns;
static json_t *last_reply;   /* the admin connection's latest reply */
static bconn *admin;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void send_text(bconn *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void send_text(bconn *c, const char *fmt, ...)
{
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (c->nout < 16) c->out[c->nout++] = strdup(buf);
    lws_callback_on_writable(c->wsi);
}

static int callback(struct lws *wsi, enum lws_callback_reasons reason, void *user, void *in, size_t len)
{
    bconn *c = user ? user : lws_get_opaque_user_data(wsi);
    switch (reason) {
    case LWS_CALLBACK_CLIENT_ESTABLISHED:
        c->established = 1;
        break;
    case LWS_CALLBACK_CLIENT_RECEIVE:
        c->bytes += len;
        if (ptp_buf_reserve(&c->rx, len) != 0) return -1;
        memcpy(c->rx.data + c->rx.len, in, len);
        c->rx.len += len;
        if (!lws_is_final_fragment(wsi) || lws_remaining_packet_payload(wsi)) break;
        if (lws_frame_is_binary(wsi)) {
            ptp_header h;
            if (ptp_header_read(c->rx.data, c->rx.len, &h) == 0 && h.chunk_offset + h.chunk_len == h.total_len)
                c->frames++;
        } else if (c == admin) {
            json_t *o = json_loadb((const char *)c->rx.data, c->rx.len, 0, NULL);
            if (o && json_object_get(o, "id")) {
                json_decref(last_reply);
                last_reply = o;
            } else {
                json_decref(o);
            }
        }
        c->rx.len = 0;
        break;
    case LWS_CALLBACK_CLIENT_WRITEABLE:
        if (c->nout) {
            size_t n = strlen(c->out[0]);
            unsigned char buf[LWS_PRE + 512];
            memcpy(buf + LWS_PRE, c->out[0], n);
            free(c->out[0]);
            memmove(c->out, c->out + 1, sizeof c->out[0] * (size_t)--c->nout);
            if (lws_write(wsi, buf + LWS_PRE, n, LWS_WRITE_TEXT) < (int)n) return -1;
            if (c->nout) lws_callback_on_writable(wsi);
        }
        break;
    case LWS_CALLBACK_CLIENT_CONNECTION_ERROR:
    case LWS_CALLBACK_CLIENT_CLOSED:
        if (c) c->closed = 1;
        break;
    default:
        break;
    }
    return 0;
}

static void pump(double seconds)
{
    double end = now() + seconds;
    while (now() < end) lws_service(ctx, 0);
}

static bconn *start_connect(int port, const char *token)
{
    bconn *c = calloc(1, sizeof *c);
    char path[128];
    snprintf(path, sizeof path, "/?token=%s", token);
    struct lws_client_connect_info ci;
    memset(&ci, 0, sizeof ci);
    ci.context = ctx;
    ci.address = "127.0.0.1";
    ci.port = port;
    ci.path = path;
    ci.host = ci.origin = ci.address;
    ci.protocol = PTP_SUBPROTOCOL;
    ci.opaque_user_data = c;
    ci.pwsi = &c->wsi;
    if (!lws_client_connect_via_info(&ci)) {
        free(c);
        return NULL;
    }
    return c;
}

/* Opens n more viewers at once and waits until they are all established. */
static int add_viewers(int port, const char *token, int n)
{
    bconn *fresh[MAX_CONNS];
    int k = 0;
    for (int i = 0; i < n && nconns + k < MAX_CONNS; i++)
        if ((fresh[k] = start_connect(port, token))) k++;
    double end = now() + 30;
    for (int done = 0; !done && now() < end;) {
        lws_service(ctx, 0);
        done = 1;
        for (int i = 0; i < k; i++) done &= fresh[i]->established || fresh[i]->closed;
    }
    int ok = 0;
    for (int i = 0; i < k; i++)
        if (fresh[i]->established) conns[nconns++] = fresh[i], ok++;
    return ok;
}

static bconn *connect_client(int port, const char *token)
{
    bconn *c = start_connect(port, token);
    double end = now() + 10;
    while (c && !c->established && !c->closed && now() < end) lws_service(ctx, 0);
    return c && c->established ? c : NULL;
}

/* One admin request; returns its result (borrowed until the next call) or NULL. */
static json_t *call(const char *op, const char *args, double *rtt_ms)
{
    static int id;
    id++;
    json_decref(last_reply);
    last_reply = NULL;
    double t0 = now();
    send_text(admin, "{\"id\":%d,\"op\":\"%s\",\"args\":%s}", id, op, args ? args : "{}");
    while (now() - t0 < 10) {
        lws_service(ctx, 0);
        if (last_reply && json_integer_value(json_object_get(last_reply, "id")) == id) break;
    }
    if (rtt_ms) *rtt_ms = 1e3 * (now() - t0);
    if (!last_reply || !json_is_true(json_object_get(last_reply, "ok"))) {
        fprintf(stderr, "stream_bench: %s failed\n", op);
        return NULL;
    }
    return json_object_get(last_reply, "result");
}

/* CPU seconds (user + system) a thread of a process has used. */
static double thread_cpu_s(pid_t pid, pid_t tid)
{
    char path[64], buf[1024];
    snprintf(path, sizeof path, "/proc/%d/task/%d/stat", (int)pid, (int)tid);
    FILE *f = fopen(path, "r");
    if (!f) return 0;
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    const char *p = strrchr(buf, ')'); /* fields after the command name; utime is field 14 */
    unsigned long long ut = 0, st = 0;
    if (!p || sscanf(p + 2, "%*c %*d %*d %*d %*d %*d %*u %*u %*u %*u %*u %llu %llu", &ut, &st) != 2) return 0;
    return (double)(ut + st) / (double)sysconf(_SC_CLK_TCK);
}

static uint64_t frames_received(void)
{
    uint64_t n = 0;
    for (int i = 0; i < nconns; i++) n += conns[i]->frames;
    return n;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median of the session's reported real-time factor over a few windows. */
static double rtf(unsigned session)
{
    double v[7];
    char args[64];
    snprintf(args, sizeof args, "{\"session\":%u}", session);
    pump(1.0);
    for (int i = 0; i < 7; i++) {
        pump(0.55);
        json_t *r = call("get_state", args, NULL);
        v[i] = r ? json_number_value(json_object_get(r, "rtf")) : 0;
    }
    qsort(v, 7, sizeof v[0], cmp_double);
    return v[3];
}

static void bytes_per_viewer(int port, const char *token, unsigned session, const char *key)
{
    bconn *v = connect_client(port, token);
    if (!v) return;
    char sub[96];
    snprintf(sub, sizeof sub, "{\"id\":1,\"op\":\"subscribe\",\"args\":{\"session\":%u,\"rate_hz\":30}}", session);
    send_text(v, "%s", sub);
    pump(1.0);
    uint64_t b0 = v->bytes, f0 = v->frames;
    double t0 = now();
    pump(4.0);
    double dt = now() - t0;
    printf("stream.bytes_per_s_per_viewer.%s %.1f\n", key, (double)(v->bytes - b0) / dt);
    if (strcmp(key, "neck_bench") == 0) printf("stream.fps %.2f\n", (double)(v->frames - f0) / dt);
    fflush(stdout);
    lws_set_timeout(v->wsi, PENDING_TIMEOUT_USER_OK, LWS_TO_KILL_ASYNC);
    pump(0.2);
}

/* Bytes per viewer of another scenario, in a session of its own while it runs. */
static void other_scenario(int port, const char *file, const char *key)
{
    char a[96];
    snprintf(a, sizeof a, "{\"scenario\":\"%s\"}", file);
    json_t *r = call("load_scenario", a, NULL);
    if (!r) return;
    unsigned s = (unsigned)json_integer_value(json_object_get(r, "session"));
    snprintf(a, sizeof a, "{\"session\":%u}", s);
    call("start", a, NULL);
    bytes_per_viewer(port, "bench-viewer-token", s, key);
    call("close_session", a, NULL);
}

int main(void)
{
    const char *build = getenv("PARTUS_BUILD") ? getenv("PARTUS_BUILD") : "build";
    const char *root = getenv("PARTUS_ROOT") ? getenv("PARTUS_ROOT") : ".";
    char dir[] = "/tmp/stream-bench-XXXXXX", cfg[256], exe[1024];
    if (!mkdtemp(dir)) return 1;
    snprintf(cfg, sizeof cfg, "%s/partusd.json", dir);
    FILE *f = fopen(cfg, "w");
    fprintf(f, "{\"port\":0,\"bind\":\"127.0.0.1\",\"scenario_dir\":\"%s/assets/scenarios\",\"web_root\":\"%s\","
               "\"frame_rate_hz\":30,\"anonymous_role\":null,\"limits\":{\"max_connections\":2000,"
               "\"commands_per_s\":100000,\"commands_burst\":100000},\"tokens\":["
               "{\"token\":\"bench-viewer-token\",\"role\":\"viewer\"},"
               "{\"token\":\"bench-admin-token\",\"role\":\"instructor\"}]}\n", root, dir);
    fclose(f);
    snprintf(exe, sizeof exe, "%s/partusd", build);
    int out[2];
    if (pipe(out) != 0) return 1;
    pid_t pid = fork();
    if (pid == 0) {
        dup2(out[1], 1);
        close(out[0]);
        execl(exe, exe, "--config", cfg, "--scenario", "neck-bench.json", (char *)NULL);
        _exit(127);
    }
    close(out[1]);
    /* the loopback viewers stand in for clients on other machines: they get the CPU the
     * daemon leaves, so what is measured is what the daemon's own threads cost the sim */
    if (nice(10) == -1) perror("stream_bench: nice");
    char line[512] = "";
    FILE *pf = fdopen(out[0], "r");
    int port = 0;
    if (!fgets(line, sizeof line, pf) || !strstr(line, "listening") || sscanf(strrchr(line, ':') + 1, "%d", &port) != 1) {
        fprintf(stderr, "stream_bench: partusd did not start: %s\n", line);
        return 1;
    }

    static struct lws_protocols protocols[] = {{PTP_SUBPROTOCOL, callback, 0, 65536, 0, NULL, 0}, {NULL, NULL, 0, 0, 0, NULL, 0}};
    struct lws_context_creation_info info;
    memset(&info, 0, sizeof info);
    info.port = CONTEXT_PORT_NO_LISTEN;
    info.protocols = protocols;
    info.fd_limit_per_thread = 4 * MAX_CONNS;
    lws_set_log_level(LLL_ERR, NULL);
    ctx = lws_create_context(&info);
    admin = ctx ? connect_client(port, "bench-admin-token") : NULL;
    if (!admin) {
        fprintf(stderr, "stream_bench: cannot connect\n");
        kill(pid, SIGTERM);
        return 1;
    }

    bytes_per_viewer(port, "bench-viewer-token", 1, "neck_bench");
    other_scenario(port, "labour-lot.json", "labour");
    other_scenario(port, "tissue-demo.json", "tissue_demo");

    double rtt[300];
    for (int i = 0; i < 300; i++) call("get_state", "{\"session\":1}", &rtt[i]);
    qsort(rtt, 300, sizeof rtt[0], cmp_double);
    printf("stream.cmd_rtt_ms.p50 %.3f\nstream.cmd_rtt_ms.p99 %.3f\n", rtt[150], rtt[296]);
    fflush(stdout);

    /* flat out: the sim's real-time factor is its throughput, which viewers must not take */
    call("set_param", "{\"path\":\"time_scale\",\"value\":10000}", NULL);
    json_t *parking = call("load_scenario", "{\"scenario\":\"neck-bench.json\"}", NULL);
    unsigned park = parking ? (unsigned)json_integer_value(json_object_get(parking, "session")) : 0;
    bconn *first = connect_client(port, "bench-viewer-token");
    if (!first || !park) return 1;
    send_text(first, "{\"id\":1,\"op\":\"subscribe\",\"args\":{\"session\":1}}");
    static const int counts[] = {10, 100, 500};
    for (int k = 0; k < 3; k++) {
        add_viewers(port, "bench-viewer-token", counts[k] - 1 - nconns);
        int n = nconns;
        double with_n[2], with_1[2], cpu = 0;
        uint64_t frames = 0;
        for (int round = 0; round < 2; round++) {
            for (int i = 0; i < nconns; i++) send_text(conns[i], "{\"id\":1,\"op\":\"subscribe\",\"args\":{\"session\":1}}");
            double c0 = thread_cpu_s(pid, pid);
            uint64_t f0 = frames_received();
            with_n[round] = rtf(1);
            cpu += thread_cpu_s(pid, pid) - c0;
            frames += frames_received() - f0;
            for (int i = 0; i < nconns; i++)
                send_text(conns[i], "{\"id\":1,\"op\":\"subscribe\",\"args\":{\"session\":%u}}", park);
            with_1[round] = rtf(1);
        }
        double ratio = (with_n[0] + with_n[1]) / (with_1[0] + with_1[1]);
        printf("stream.rtf_ratio.%d_viewers %.4f\n", counts[k], ratio);
        if (frames) printf("stream.net_cpu_us_per_frame.%d_viewers %.2f\n", counts[k], 1e6 * cpu / (double)frames);
        fflush(stdout);
        fprintf(stderr, "stream_bench: %d viewers: flat-out rtf %.1f %.1f, with one viewer %.1f %.1f\n", n + 1,
                with_n[0], with_n[1], with_1[0], with_1[1]);
    }
    call("set_param", "{\"path\":\"time_scale\",\"value\":1}", NULL);
    for (int i = 0; i < nconns; i++) send_text(conns[i], "{\"id\":1,\"op\":\"subscribe\",\"args\":{\"session\":1}}");
    printf("stream.rtf_realtime.%d_viewers %.4f\n", nconns + 1, rtf(1));

    lws_context_destroy(ctx);
    kill(pid, SIGTERM);
    int status;
    waitpid(pid, &status, 0);
    fclose(pf);
    char rm[300];
    snprintf(rm, sizeof rm, "rm -rf %s", dir);
    return system(rm) == 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : 1;
}
