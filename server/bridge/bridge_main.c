/* partus-bridge: drives up to two haptic devices from a Partus server. Each device's servo
 * (1 kHz) renders the newest local force model from the server; a link thread exchanges
 * device states and models with the server over a UNIX datagram socket. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "clock.h"
#include "device.h"
#include "link_client.h"
#include "render.h"
#include "trace.h"

typedef struct {
    int index;
    ptb_device dev;
    ptb_caps caps;
    ptb_render render;
    ptb_link_client *link;
    ptb_trace *trace;
    uint32_t model_version;
    unsigned arm_seen;
    unsigned nan_seen;
    double arm_until; /* an arm request keeps trying until then */
    atomic_int done;
    /* servo thread only; read after stop */
    uint64_t ticks;
    double max_force_n;
    uint32_t latch;
} servo_ctx;

static volatile sig_atomic_t g_stop, g_arm;

static void on_signal(int sig)
{
    if (sig == SIGUSR1) g_arm++;
    else g_stop = 1;
}

static void servo(void *user, const ptb_sample *in, double force_n[3])
{
    servo_ctx *s = user;
    uint64_t now_ns = ptb_now_ns();
    double now = (double)now_ns * 1e-9;
    ptb_link_model lm;
    uint32_t v;
    if (ptb_link_client_model(s->link, s->index, &lm, &v) == 0 && v != s->model_version) {
        s->model_version = v;
        ptb_render_offer(&s->render, &lm.m, lm.seq, lm.t_local_s, now);
    }
    unsigned nan = atomic_load_explicit(&s->link->nan_models[s->index], memory_order_relaxed);
    if (nan != s->nan_seen) {
        s->nan_seen = nan;
        ptb_render_latch(&s->render, PTT_LATCH_NAN);
    }
    int link_ok = !atomic_load_explicit(&s->link->lost, memory_order_relaxed);
    unsigned arm = atomic_load_explicit(&s->link->arm_requests, memory_order_relaxed) + (unsigned)g_arm;
    if (arm != s->arm_seen) {
        s->arm_seen = arm;
        s->arm_until = now + 1.0;
    }
    if (s->arm_until > now && ptb_render_arm(&s->render, now, link_ok) == 0) s->arm_until = 0;

    ptb_render_in ri = {.t = now, .link_ok = link_ok, .device_fault = in->fault};
    memcpy(ri.pos_m, in->pos_m, sizeof ri.pos_m);
    memcpy(ri.vel_m_s, in->vel_m_s, sizeof ri.vel_m_s);
    ptb_render_out ro;
    ptb_render_tick(&s->render, &ri, &ro);
    memcpy(force_n, ro.force_n, sizeof ro.force_n);

    double f2 = ro.force_n[0] * ro.force_n[0] + ro.force_n[1] * ro.force_n[1] + ro.force_n[2] * ro.force_n[2];
    if (f2 > s->max_force_n * s->max_force_n) s->max_force_n = sqrt(f2);
    s->ticks++;
    s->latch = ro.latch;
    if (in->done) atomic_store_explicit(&s->done, 1, memory_order_relaxed);

    ptb_state st = {.t_ns = now_ns, .buttons = in->buttons, .latch = ro.latch, .model_seq = s->render.model_seq};
    memcpy(st.pos_m, in->pos_m, sizeof st.pos_m);
    memcpy(st.quat_xyzw, in->quat_xyzw, sizeof st.quat_xyzw);
    memcpy(st.vel_m_s, in->vel_m_s, sizeof st.vel_m_s);
    memcpy(st.force_n, ro.force_n, sizeof st.force_n);
    ptb_link_client_put_state(s->link, s->index, &st);
    if (s->trace) {
        ptb_trace_row row = {.t = now, .gain = ro.gain, .energy = ro.energy_j,
                             .age = ro.age_s, .latch = ro.latch, .buttons = in->buttons,
                             .model_seq = s->render.model_seq, .device = s->index, .pc = ro.pc_active};
        memcpy(row.pos, in->pos_m, sizeof row.pos);
        memcpy(row.vel, in->vel_m_s, sizeof row.vel);
        memcpy(row.force, ro.force_n, sizeof row.force);
        ptb_trace_push(s->trace, &row);
    }
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: partus-bridge --socket PATH --device SPEC [--device SPEC] [options]\n"
            "  --socket PATH       the server's haptic socket (partusd: its haptic_socket setting)\n"
            "  --token TOKEN       the bridge-role token (or the environment's PARTUS_BRIDGE_TOKEN)\n"
            "  --device SPEC       openhaptics[:NAME] | sim:SCRIPT | replay:TRACE[#DEVICE]; at most two\n"
            "  --state-rate HZ     device states sent per second, 200..1000 (default 1000)\n"
            "  --force-limit N     lower the force clamp below the device's peak\n"
            "  --no-passivity      turn the passivity observer and controller off\n"
            "  --trace FILE        write every servo tick as CSV\n"
            "  --stats FILE        write counters and timing as 'key value' lines at exit\n"
            "  --duration S        stop after S seconds\n"
            "  --exit-when-done    stop when every scripted or replayed device has ended\n"
            "A latched servo (stale model, lost link, NaN, device error) is re-armed by the server's\n"
            "ARM message or by SIGUSR1.\n");
}

static int parse_double(const char *s, double *out)
{
    char *end;
    errno = 0;
    *out = strtod(s, &end);
    return (end == s || *end || errno) ? -1 : 0;
}

static void write_stats(const char *path, servo_ctx *ctx, int n, const ptb_link_client *link, uint64_t dropped)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "partus-bridge: stats %s: %s\n", path, strerror(errno));
        return;
    }
    for (int d = 0; d < n; d++) {
        const ptb_render *r = &ctx[d].render;
        fprintf(f, "bridge.d%d.ticks %llu\n", d, (unsigned long long)ctx[d].ticks);
        fprintf(f, "bridge.d%d.max_force_n %.9g\n", d, ctx[d].max_force_n);
        fprintf(f, "bridge.d%d.latch %u\n", d, ctx[d].latch);
        fprintf(f, "bridge.d%d.models_taken %llu\n", d, (unsigned long long)r->taken);
        fprintf(f, "bridge.d%d.rejected_old %llu\n", d, (unsigned long long)r->rejected_old);
        fprintf(f, "bridge.d%d.rejected_stale %llu\n", d, (unsigned long long)r->rejected_stale);
        fprintf(f, "bridge.d%d.rejected_invalid %llu\n", d, (unsigned long long)r->rejected_invalid);
        fprintf(f, "bridge.d%d.rejected_nan %llu\n", d, (unsigned long long)r->rejected_nan);
        fprintf(f, "bridge.d%d.passivity_ticks %llu\n", d, (unsigned long long)r->pc_ticks);
        double p50 = ctx[d].dev.ops->late_us(&ctx[d].dev, 0.5), p99 = ctx[d].dev.ops->late_us(&ctx[d].dev, 0.99);
        if (p99 >= 0) {
            fprintf(f, "bridge.d%d.servo_late_us.p50 %g\n", d, p50);
            fprintf(f, "bridge.d%d.servo_late_us.p99 %g\n", d, p99);
            fprintf(f, "bridge.d%d.servo_late_us.max %g\n", d, ctx[d].dev.ops->late_us(&ctx[d].dev, 1.0));
        }
    }
    fprintf(f, "link.models %llu\n", (unsigned long long)link->models);
    fprintf(f, "link.models_out_of_order %llu\n", (unsigned long long)link->models_out_of_order);
    fprintf(f, "link.bad_datagrams %llu\n", (unsigned long long)link->bad_datagrams);
    fprintf(f, "link.states_sent %llu\n", (unsigned long long)link->states_sent);
    fprintf(f, "link.states_dropped %llu\n", (unsigned long long)link->states_dropped);
    fprintf(f, "link.lost %llu\n", (unsigned long long)link->links_lost);
    fprintf(f, "link.clock_offset_ns %lld\n", (long long)link->offset_ns);
    fprintf(f, "link.rtt_samples %llu\n", (unsigned long long)ptb_link_client_rtt_count(link));
    if (ptb_link_client_rtt_count(link) > 0) {
        fprintf(f, "link.rtt_ms.p50 %g\n", ptb_link_client_rtt_ms(link, 0.5));
        fprintf(f, "link.rtt_ms.p99 %g\n", ptb_link_client_rtt_ms(link, 0.99));
        fprintf(f, "link.rtt_ms.max %g\n", ptb_link_client_rtt_ms(link, 1.0));
    }
    fprintf(f, "trace.dropped %llu\n", (unsigned long long)dropped);
    fclose(f);
}

int main(int argc, char **argv)
{
    const char *socket_path = NULL, *token = getenv("PARTUS_BRIDGE_TOKEN"), *trace_path = NULL, *stats_path = NULL;
    const char *specs[PTB_MAX_DEVICES];
    int ndev = 0, passivity = 1, exit_when_done = 0;
    double state_rate = 1000, duration = 0, force_limit = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        int takes = 1;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--no-passivity") == 0) {
            passivity = 0, takes = 0;
        } else if (strcmp(a, "--exit-when-done") == 0) {
            exit_when_done = 1, takes = 0;
        } else if (!v) {
            fprintf(stderr, "partus-bridge: %s needs a value\n", a);
            return 1;
        } else if (strcmp(a, "--socket") == 0) {
            socket_path = v;
        } else if (strcmp(a, "--token") == 0) {
            token = v;
        } else if (strcmp(a, "--device") == 0) {
            if (ndev == PTB_MAX_DEVICES) {
                fprintf(stderr, "partus-bridge: at most %d devices\n", PTB_MAX_DEVICES);
                return 1;
            }
            specs[ndev++] = v;
        } else if (strcmp(a, "--trace") == 0) {
            trace_path = v;
        } else if (strcmp(a, "--stats") == 0) {
            stats_path = v;
        } else if (strcmp(a, "--state-rate") == 0) {
            if (parse_double(v, &state_rate) < 0) {
                fprintf(stderr, "partus-bridge: --state-rate \"%s\" is not a number\n", v);
                return 1;
            }
        } else if (strcmp(a, "--duration") == 0) {
            if (parse_double(v, &duration) < 0 || duration < 0) {
                fprintf(stderr, "partus-bridge: --duration \"%s\" must be a number of seconds >= 0\n", v);
                return 1;
            }
        } else if (strcmp(a, "--force-limit") == 0) {
            if (parse_double(v, &force_limit) < 0 || !(force_limit > 0)) {
                fprintf(stderr, "partus-bridge: --force-limit \"%s\" must be a force in N > 0\n", v);
                return 1;
            }
        } else {
            fprintf(stderr, "partus-bridge: unknown option %s\n", a);
            usage(stderr);
            return 1;
        }
        i += takes;
    }
    if (!socket_path || ndev == 0) {
        usage(stderr);
        return 1;
    }
    if (!token) {
        fprintf(stderr, "partus-bridge: no token (--token or PARTUS_BRIDGE_TOKEN)\n");
        return 1;
    }

    char err[256];
    static servo_ctx ctx[PTB_MAX_DEVICES];
    static ptb_link_client link;
    static ptb_trace trace;
    ptb_caps caps[PTB_MAX_DEVICES];
    int opened = 0, rc = 1;
    for (; opened < ndev; opened++) {
        servo_ctx *s = &ctx[opened];
        if (ptb_device_open_spec(&s->dev, specs[opened], err, sizeof err) < 0) {
            fprintf(stderr, "partus-bridge: %s\n", err);
            goto close_devices;
        }
        s->dev.ops->caps(&s->dev, &s->caps);
        if (force_limit > 0 && force_limit < s->caps.max_force_n) s->caps.max_force_n = force_limit;
        caps[opened] = s->caps;
        ptb_render_def def = ptb_render_default_def(&s->caps);
        def.passivity = passivity;
        ptb_render_init(&s->render, &def);
        s->index = opened;
        s->link = &link;
    }
    if (trace_path && ptb_trace_open(&trace, trace_path, err, sizeof err) < 0) {
        fprintf(stderr, "partus-bridge: %s\n", err);
        goto close_devices;
    }
    if (ptb_link_client_start(&link, socket_path, token, ndev, caps, state_rate, err, sizeof err) < 0) {
        fprintf(stderr, "partus-bridge: %s\n", err);
        goto close_trace;
    }
    struct sigaction sa = {.sa_handler = on_signal};
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGUSR1, &sa, NULL);

    uint64_t t0 = ptb_now_ns();
    int started = 0;
    for (; started < ndev; started++) {
        ctx[started].trace = trace_path ? &trace : NULL;
        if (ctx[started].dev.ops->start(&ctx[started].dev, servo, &ctx[started], err, sizeof err) < 0) {
            fprintf(stderr, "partus-bridge: device %d: %s\n", started, err);
            goto stop_devices;
        }
    }
    for (int d = 0; d < ndev; d++)
        fprintf(stderr, "partus-bridge: device %d \"%s\": %.2f N, %.0f N/m, %.1f N*s/m\n", d, caps[d].name,
                caps[d].max_force_n, caps[d].max_stiffness_n_per_m, caps[d].max_damping_ns_per_m);
    int was_connected = 0;
    rc = 0;
    while (!g_stop) {
        struct timespec pause = {0, 10 * 1000 * 1000};
        nanosleep(&pause, NULL);
        int up = atomic_load(&link.connected);
        if (up != was_connected) {
            fprintf(stderr, "partus-bridge: link %s\n", up ? "up" : "lost");
            was_connected = up;
        }
        if (atomic_load(&link.rejected)) {
            fprintf(stderr, "partus-bridge: the server refused the bridge: %s\n", link.reject_message);
            rc = 2;
            break;
        }
        if (duration > 0 && (double)(ptb_now_ns() - t0) * 1e-9 >= duration) break;
        if (exit_when_done) {
            int all = 1;
            for (int d = 0; d < ndev; d++) all = all && atomic_load(&ctx[d].done);
            if (all) break;
        }
    }
stop_devices:
    for (int d = 0; d < started; d++) ctx[d].dev.ops->stop(&ctx[d].dev);
    if (started < ndev) rc = 1;
    ptb_link_client_stop(&link);
close_trace:;
    uint64_t dropped = trace_path ? ptb_trace_close(&trace) : 0;
    if (stats_path && rc != 1) write_stats(stats_path, ctx, ndev, &link, dropped);
close_devices:
    for (int d = 0; d < opened; d++) ctx[d].dev.ops->close(&ctx[d].dev);
    return rc;
}
