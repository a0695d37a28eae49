/* The "replay" backend: plays back the hand motion of a trace written by partus-bridge
 * (--trace), for one device of it (arg "path" or "path#device"), on the trace's own time base
 * starting at its first row. The forces the servo renders go nowhere: a recorded hand does
 * not respond to them. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "device.h"
#include "servo_thread.h"
#include "trace.h"

#define REPLAY_PERIOD_NS 1000000u

typedef struct {
    double t, pos[3], vel[3];
    uint32_t buttons;
} replay_row;

typedef struct {
    replay_row *rows;
    size_t n, at;
    ptb_caps caps;
    ptb_servo_thread servo;
    ptbf_servo cb;
    void *user;
} replay_dev;

static int load(replay_dev *r, const char *path, int device, char *err, size_t errsz)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errsz, "replay %s: %s", path, strerror(errno));
        return -1;
    }
    char line[512];
    if (!fgets(line, sizeof line, f) || strncmp(line, PTB_TRACE_HEADER, strlen(PTB_TRACE_HEADER)) != 0) {
        fclose(f);
        snprintf(err, errsz, "replay %s: not a partus-bridge trace (the first line must be its header)", path);
        return -1;
    }
    size_t cap = 0;
    int lineno = 1;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        replay_row row;
        int dev;
        double force[3], gain, energy, age;
        unsigned latch, buttons, seq;
        int pc;
        int got = sscanf(line, "%lf,%d,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%u,%lf,%u,%u,%lf,%d", &row.t, &dev,
                         &row.pos[0], &row.pos[1], &row.pos[2], &row.vel[0], &row.vel[1], &row.vel[2], &force[0],
                         &force[1], &force[2], &gain, &latch, &energy, &buttons, &seq, &age, &pc);
        int finite = got == 18 && isfinite(row.t) && isfinite(row.pos[0]) && isfinite(row.pos[1]) &&
                     isfinite(row.pos[2]) && isfinite(row.vel[0]) && isfinite(row.vel[1]) && isfinite(row.vel[2]);
        if (!finite || (r->n > 0 && dev == device && row.t < r->rows[r->n - 1].t)) {
            free(r->rows);
            fclose(f);
            snprintf(err, errsz, "replay %s:%d: malformed row (18 finite columns, times increasing)", path, lineno);
            return -1;
        }
        if (dev != device) continue;
        row.buttons = buttons;
        if (r->n == cap) {
            cap = cap ? 2 * cap : 4096;
            replay_row *grown = realloc(r->rows, cap * sizeof *grown);
            if (!grown) {
                free(r->rows);
                fclose(f);
                snprintf(err, errsz, "replay %s: out of memory", path);
                return -1;
            }
            r->rows = grown;
        }
        r->rows[r->n++] = row;
    }
    fclose(f);
    if (r->n == 0) {
        free(r->rows);
        snprintf(err, errsz, "replay %s: no rows for device %d", path, device);
        return -1;
    }
    return 0;
}

static int replay_open(ptb_device *d, const char *arg, char *err, size_t errsz)
{
    char path[1024];
    int device = 0;
    const char *hash = strrchr(arg, '#');
    size_t n = hash ? (size_t)(hash - arg) : strlen(arg);
    if (n == 0 || n >= sizeof path) {
        snprintf(err, errsz, "replay: expected replay:TRACE[#DEVICE]");
        return -1;
    }
    memcpy(path, arg, n);
    path[n] = 0;
    if (hash) {
        char *end;
        long v = strtol(hash + 1, &end, 10);
        if (*end || end == hash + 1 || v < 0 || v >= PTB_MAX_DEVICES) {
            snprintf(err, errsz, "replay %s: device index \"%s\" must be 0 or 1", path, hash + 1);
            return -1;
        }
        device = (int)v;
    }
    replay_dev *r = calloc(1, sizeof *r);
    if (!r) {
        snprintf(err, errsz, "replay: out of memory");
        return -1;
    }
    if (load(r, path, device, err, errsz) < 0) {
        free(r);
        return -1;
    }
    /* A recorded hand renders nothing; the limits are those of the model it came from. */
    ptb_caps *c = &r->caps;
    *c = (ptb_caps){.max_force_n = 3.3, .max_stiffness_n_per_m = 400, .max_damping_ns_per_m = 4,
                    .workspace_min_m = {-0.080, -0.060, -0.035}, .workspace_max_m = {0.080, 0.060, 0.035}};
    snprintf(c->name, sizeof c->name, "replay-%d", device);
    d->impl = r;
    return 0;
}

static void replay_caps(const ptb_device *d, ptb_caps *out) { *out = ((const replay_dev *)d->impl)->caps; }

static void replay_tick(void *user, uint64_t n)
{
    replay_dev *r = user;
    double t = r->rows[0].t + (double)n * REPLAY_PERIOD_NS * 1e-9;
    while (r->at + 1 < r->n && r->rows[r->at + 1].t <= t) r->at++;
    const replay_row *row = &r->rows[r->at];
    ptb_sample in = {.t = t - r->rows[0].t, .buttons = row->buttons, .done = r->at + 1 == r->n};
    memcpy(in.pos_m, row->pos, sizeof in.pos_m);
    memcpy(in.vel_m_s, row->vel, sizeof in.vel_m_s);
    double f[3];
    r->cb(r->user, &in, f);
}

static int replay_start(ptb_device *d, ptbf_servo cb, void *user, char *err, size_t errsz)
{
    replay_dev *r = d->impl;
    r->cb = cb;
    r->user = user;
    return ptb_servo_thread_start(&r->servo, REPLAY_PERIOD_NS, replay_tick, r, 1, err, errsz);
}

static void replay_stop(ptb_device *d) { ptb_servo_thread_stop(&((replay_dev *)d->impl)->servo); }

static double replay_late_us(const ptb_device *d, double q)
{
    return ptb_servo_thread_late_us(&((const replay_dev *)d->impl)->servo, q);
}

static void replay_close(ptb_device *d)
{
    replay_dev *r = d->impl;
    free(r->rows);
    free(r);
    d->impl = NULL;
}

const ptb_device_ops ptb_device_replay = {"replay",    replay_open,  replay_caps,   replay_start,
                                          replay_stop, replay_close, replay_late_us};
