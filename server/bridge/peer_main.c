/* partus-bridge-peer: a stand-alone server end of the haptic link with analytic models, to
 * check a bridge and its devices without partusd (and to test them):
 *   spring        a local model: K = k I about an anchor, rendered by the servo;
 *   force-spring  the same spring computed here from the last state and sent as a pure force,
 *                 so its feel lags by the round trip (an active, non-passive environment);
 *   neck          a head turning about the foramen magnum against a rotational spring-damper
 *                 with the trunk held, grasped through a virtual coupling (coupling.h).
 * The simulation runs at 1 kHz on absolute deadlines; models go out at --rate. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "clock.h"
#include "coupling.h"
#include "link_server.h"
#include "partus/math.h"
#include "script.h"
#include "servo_thread.h"

typedef enum { MODEL_SPRING, MODEL_FORCE_SPRING, MODEL_NECK } model_kind;

typedef struct {
    model_kind kind;
    double k, anchor[3];
    double rate_hz, duration_s, stamp_age_s, nan_at_s, arm_at_s, silent_at_s;
    /* neck */
    double neck_k, neck_c, inertia, grasp0[PTB_MAX_DEVICES][3], coupling_k, coupling_b;
    double scene_min[3], scene_max[3];
    int have_scene_box;
    const char *log_path;
} peer_opts;

typedef struct {
    peer_opts o;
    ptb_link_server *link;
    FILE *log;
    uint64_t every;   /* simulation ticks per model */
    int arm_sent;
    int ndev; /* devices of the connected bridge, 0 until it says */
    ptb_workspace ws[PTB_MAX_DEVICES];
    ptb_coupling cp[PTB_MAX_DEVICES];
    /* neck state */
    pt_quat q;
    pt_vec3 w;
} peer;

static volatile sig_atomic_t g_stop;
static void on_signal(int sig) { (void)sig; g_stop = 1; }

static void publish(peer *p, int dev, ptb_model *m, uint64_t state_t_ns, double t)
{
    m->t_ns = ptb_now_ns() - (uint64_t)(p->o.stamp_age_s * 1e9);
    m->state_t_ns = state_t_ns;
    /* a NaN model for 20 ms: the server's latest-wins slot may overwrite any single model
       before it is sent, so one NaN model alone would not always reach the bridge */
    if (t >= p->o.nan_at_s && t < p->o.nan_at_s + 0.02) m->k_n_per_m[0] = NAN;
    ptb_link_server_publish(p->link, dev, m);
}

/* Workspace and coupling of each device, once the bridge has said what its devices are. */
static int setup_devices(peer *p)
{
    ptb_link_server_info info;
    ptb_link_server_get_info(p->link, &info);
    if (!info.connected) return 0;
    for (int d = 0; d < info.ndevices; d++) {
        double lo[3], hi[3];
        for (int i = 0; i < 3; i++) {
            /* Default scene box: the device's box, centred on its grasp point. */
            double half = 0.5 * (info.caps[d].workspace_max_m[i] - info.caps[d].workspace_min_m[i]);
            lo[i] = p->o.have_scene_box ? p->o.scene_min[i] : p->o.grasp0[d][i] - half;
            hi[i] = p->o.have_scene_box ? p->o.scene_max[i] : p->o.grasp0[d][i] + half;
        }
        char err[128];
        if (ptb_workspace_fit(&p->ws[d], &info.caps[d], lo, hi, ptu_m3_identity(), err, sizeof err) < 0) {
            fprintf(stderr, "partus-bridge-peer: %s\n", err);
            g_stop = 1;
            return 0;
        }
        p->cp[d] = ptb_coupling_for_device(&p->ws[d], &info.caps[d]);
        if (p->o.coupling_k > 0) p->cp[d].k_n_per_m = p->o.coupling_k;
        if (p->o.coupling_b >= 0) p->cp[d].b_ns_per_m = p->o.coupling_b;
    }
    p->ndev = info.ndevices;
    return 1;
}

/* The head: rotation q about the pivot (scene origin), angular velocity w, pushed through the
 * coupling of every device. */
static void neck_step(peer *p, const ptb_state *st, const int *have, double dt, ptb_model *m)
{
    pt_vec3 tau_c = ptu_v3(0, 0, 0), fsum = ptu_v3(0, 0, 0);
    for (int d = 0; d < p->ndev; d++) {
        pt_vec3 r = ptu_q_rotate(p->q, ptu_v3_load(p->o.grasp0[d]));
        pt_vec3 gv = ptu_v3_cross(p->w, r);
        double grasp[3], grasp_vel[3], f[3] = {0, 0, 0}, proxy[3], proxy_vel[3];
        ptu_v3_store(grasp, r);
        ptu_v3_store(grasp_vel, gv);
        if (have[d] && !st[d].latch) {
            ptb_workspace_to_scene(&p->ws[d], st[d].pos_m, proxy);
            ptb_workspace_vel_to_scene(&p->ws[d], st[d].vel_m_s, proxy_vel);
            ptb_coupling_force(&p->cp[d], proxy, proxy_vel, grasp, grasp_vel, f);
        }
        tau_c = ptu_v3_add(tau_c, ptu_v3_cross(r, ptu_v3_load(f)));
        fsum = ptu_v3_add(fsum, ptu_v3_load(f));
        ptb_coupling_model(&p->cp[d], &p->ws[d], grasp, grasp_vel, &m[d]);
    }
    pt_vec3 theta = ptu_q_log(p->q);
    pt_vec3 tau_k = ptu_v3_scale(theta, -p->o.neck_k);
    /* Semi-implicit Euler with the damping taken implicitly (stable for any damping). */
    pt_vec3 w = ptu_v3_madd(p->w, ptu_v3_add(tau_c, tau_k), dt / p->o.inertia);
    p->w = ptu_v3_scale(w, 1.0 / (1.0 + dt * p->o.neck_c / p->o.inertia));
    p->q = ptu_q_integrate(p->q, p->w, dt);
    if (p->log)
        fprintf(p->log, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", ptb_now_s(), theta.x, theta.y, theta.z,
                tau_k.x, tau_k.y, tau_k.z, fsum.x, fsum.y, fsum.z);
}

static void tick(void *user, uint64_t n)
{
    peer *p = user;
    double dt = 0.001, t = (double)n * dt;
    if (!p->ndev && !setup_devices(p)) return;
    ptb_state st[PTB_MAX_DEVICES];
    int have[PTB_MAX_DEVICES] = {0};
    ptb_model m[PTB_MAX_DEVICES];
    memset(st, 0, sizeof st);
    memset(m, 0, sizeof m);
    for (int d = 0; d < p->ndev; d++) have[d] = ptb_link_server_state(p->link, d, &st[d]) != 0;
    if (p->o.kind == MODEL_NECK) neck_step(p, st, have, dt, m);
    if (!p->arm_sent && t >= p->o.arm_at_s) {
        ptb_link_server_arm(p->link);
        p->arm_sent = 1;
    }
    if (n % p->every != 0 || t >= p->o.silent_at_s) return;
    for (int d = 0; d < p->ndev; d++) {
        if (p->o.kind == MODEL_SPRING) {
            memcpy(m[d].anchor_m, p->o.anchor, sizeof m[d].anchor_m);
            m[d].k_n_per_m[0] = m[d].k_n_per_m[1] = m[d].k_n_per_m[2] = p->o.k;
        } else if (p->o.kind == MODEL_FORCE_SPRING) {
            if (!have[d]) continue;
            for (int i = 0; i < 3; i++) m[d].force_n[i] = -p->o.k * (st[d].pos_m[i] - p->o.anchor[i]);
        }
        publish(p, d, &m[d], have[d] ? st[d].t_ns : 0, t);
    }
}

static int parse_vec(const char *s, double *v, int n)
{
    for (int i = 0; i < n; i++) {
        char *end;
        errno = 0;
        v[i] = strtod(s, &end);
        if (end == s || errno || !isfinite(v[i]) || (i < n - 1 ? *end != ',' : *end != 0)) return -1;
        s = end + 1;
    }
    return 0;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: partus-bridge-peer --socket PATH --token TOKEN [options]\n"
            "  --model spring|force-spring|neck   (default spring)\n"
            "  --k N/M --anchor X,Y,Z             spring stiffness and anchor (device frame, m)\n"
            "  --rate HZ                          models per second, 1..1000 (default 500)\n"
            "  --neck-k NM/RAD --neck-c NMS/RAD --inertia KGM2 --grasp X,Y,Z [--grasp2 X,Y,Z]\n"
            "                                     grasp points of devices 0 and 1 on the head (m, pivot at 0)\n"
            "  --coupling-k N/M --coupling-b NS/M --scene-box X0,Y0,Z0,X1,Y1,Z1\n"
            "  --stamp-age-ms MS   stamp every model this much in the past\n"
            "  --nan-at S          send models holding a NaN for 20 ms from S seconds\n"
            "  --arm-at S          ask the bridge to re-arm at S seconds\n"
            "  --silent-at S       stop sending models at S seconds\n"
            "  --duration S        exit after S seconds\n"
            "  --log FILE          neck, each step: CLOCK_MONOTONIC s, head angle xyz (rad), neck torque xyz (N m),\n"
            "                      coupling force on the head xyz (N)\n");
}

int main(int argc, char **argv)
{
    static peer p;
    peer_opts *o = &p.o;
    *o = (peer_opts){.kind = MODEL_SPRING, .k = 200, .rate_hz = 500, .nan_at_s = INFINITY, .arm_at_s = INFINITY,
                     .silent_at_s = INFINITY, .neck_k = 1.404, .neck_c = 0.05, .inertia = 2.0e-3,
                     .grasp0 = {{0, 0.1, 0}, {0, 0.1, 0}}, .coupling_b = -1};
    ptb_link_server_def def = ptb_link_server_default_def();
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        double x = 0;
        if (strcmp(a, "--help") == 0) {
            usage(stdout);
            return 0;
        }
        if (!v) {
            fprintf(stderr, "partus-bridge-peer: %s needs a value\n", a);
            return 1;
        }
        i++;
        int is_vec = strcmp(a, "--anchor") == 0 || strcmp(a, "--grasp") == 0 || strcmp(a, "--grasp2") == 0 ||
                     strcmp(a, "--scene-box") == 0;
        int is_text = strcmp(a, "--socket") == 0 || strcmp(a, "--token") == 0 || strcmp(a, "--model") == 0 ||
                      strcmp(a, "--log") == 0;
        if (!is_vec && !is_text) {
            char *end;
            errno = 0;
            x = strtod(v, &end);
            if (end == v || *end || errno || !isfinite(x)) {
                fprintf(stderr, "partus-bridge-peer: %s \"%s\" is not a number\n", a, v);
                return 1;
            }
        }
        if (strcmp(a, "--socket") == 0) def.socket_path = v;
        else if (strcmp(a, "--token") == 0) def.token = v;
        else if (strcmp(a, "--log") == 0) o->log_path = v;
        else if (strcmp(a, "--model") == 0) {
            if (strcmp(v, "spring") == 0) o->kind = MODEL_SPRING;
            else if (strcmp(v, "force-spring") == 0) o->kind = MODEL_FORCE_SPRING;
            else if (strcmp(v, "neck") == 0) o->kind = MODEL_NECK;
            else {
                fprintf(stderr, "partus-bridge-peer: --model must be spring, force-spring or neck\n");
                return 1;
            }
        } else if (strcmp(a, "--anchor") == 0 || strcmp(a, "--grasp") == 0 || strcmp(a, "--grasp2") == 0) {
            double *dst = a[2] == 'a' ? o->anchor : strcmp(a, "--grasp") == 0 ? o->grasp0[0] : o->grasp0[1];
            if (parse_vec(v, dst, 3) < 0) {
                fprintf(stderr, "partus-bridge-peer: %s \"%s\" must be X,Y,Z\n", a, v);
                return 1;
            }
        } else if (strcmp(a, "--scene-box") == 0) {
            double b[6];
            if (parse_vec(v, b, 6) < 0) {
                fprintf(stderr, "partus-bridge-peer: --scene-box \"%s\" must be X0,Y0,Z0,X1,Y1,Z1\n", v);
                return 1;
            }
            memcpy(o->scene_min, b, sizeof o->scene_min);
            memcpy(o->scene_max, b + 3, sizeof o->scene_max);
            o->have_scene_box = 1;
        } else if (strcmp(a, "--k") == 0 && x >= 0) o->k = x;
        else if (strcmp(a, "--rate") == 0 && x >= 1 && x <= 1000) o->rate_hz = x;
        else if (strcmp(a, "--duration") == 0 && x > 0) o->duration_s = x;
        else if (strcmp(a, "--stamp-age-ms") == 0 && x >= 0) o->stamp_age_s = x * 1e-3;
        else if (strcmp(a, "--nan-at") == 0 && x >= 0) o->nan_at_s = x;
        else if (strcmp(a, "--arm-at") == 0 && x >= 0) o->arm_at_s = x;
        else if (strcmp(a, "--silent-at") == 0 && x >= 0) o->silent_at_s = x;
        else if (strcmp(a, "--neck-k") == 0 && x >= 0) o->neck_k = x;
        else if (strcmp(a, "--neck-c") == 0 && x >= 0) o->neck_c = x;
        else if (strcmp(a, "--inertia") == 0 && x > 0) o->inertia = x;
        else if (strcmp(a, "--coupling-k") == 0 && x > 0) o->coupling_k = x;
        else if (strcmp(a, "--coupling-b") == 0 && x >= 0) o->coupling_b = x;
        else {
            fprintf(stderr, "partus-bridge-peer: bad option or value: %s %s\n", a, v);
            usage(stderr);
            return 1;
        }
    }
    p.every = (uint64_t)lround(1000.0 / o->rate_hz);
    if (p.every == 0) p.every = 1;
    p.q = ptu_q_identity();
    char err[256];
    p.link = ptb_link_server_open(&def, err, sizeof err);
    if (!p.link) {
        fprintf(stderr, "partus-bridge-peer: %s\n", err);
        return 1;
    }
    if (o->log_path) {
        p.log = fopen(o->log_path, "w");
        if (!p.log) {
            fprintf(stderr, "partus-bridge-peer: %s: %s\n", o->log_path, strerror(errno));
            ptb_link_server_close(p.link);
            return 1;
        }
        fprintf(p.log, "t_s,theta_x,theta_y,theta_z,torque_x,torque_y,torque_z,fx_n,fy_n,fz_n\n");
    }
    struct sigaction sa = {.sa_handler = on_signal};
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    ptb_servo_thread sim;
    if (ptb_servo_thread_start(&sim, 1000000u, tick, &p, 1, err, sizeof err) < 0) {
        fprintf(stderr, "partus-bridge-peer: %s\n", err);
        ptb_link_server_close(p.link);
        return 1;
    }
    fprintf(stderr, "partus-bridge-peer: listening on %s\n", def.socket_path);
    uint64_t t0 = ptb_now_ns();
    while (!g_stop && (o->duration_s <= 0 || (double)(ptb_now_ns() - t0) * 1e-9 < o->duration_s)) {
        struct timespec pause = {0, 10 * 1000 * 1000};
        nanosleep(&pause, NULL);
    }
    ptb_servo_thread_stop(&sim);
    ptb_link_server_info info;
    ptb_link_server_get_info(p.link, &info);
    fprintf(stderr, "partus-bridge-peer: %llu states, %llu models sent, %llu bad datagrams%s%s\n",
            (unsigned long long)info.states, (unsigned long long)info.models_sent,
            (unsigned long long)info.bad_datagrams, info.last_error[0] ? ", last: " : "", info.last_error);
    ptb_link_server_close(p.link);
    if (p.log) fclose(p.log);
    return 0;
}
