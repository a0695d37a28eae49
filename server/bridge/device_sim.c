/* The "sim" backend: a deterministic virtual device. Its time is the tick count times the
 * servo period, so a script gives the same samples on every run; in force mode the stylus
 * (mass, hand damping) moves under the scripted hand force plus the force the servo renders. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "device.h"
#include "script.h"
#include "servo_thread.h"

#define SIM_PERIOD_NS 1000000u

typedef struct {
    ptb_script script;
    ptb_servo_thread servo;
    ptbf_servo cb;
    void *user;
    double pos[3], vel[3];
} sim_dev;

static int sim_open(ptb_device *d, const char *arg, char *err, size_t errsz)
{
    sim_dev *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errsz, "sim device: out of memory");
        return -1;
    }
    if (ptb_script_load(&s->script, arg, err, errsz) < 0) {
        free(s);
        return -1;
    }
    memcpy(s->pos, s->script.start_m, sizeof s->pos);
    d->impl = s;
    return 0;
}

static void sim_caps(const ptb_device *d, ptb_caps *out) { *out = ((const sim_dev *)d->impl)->script.caps; }

static void sim_tick(void *user, uint64_t n)
{
    sim_dev *s = user;
    const ptb_script *sc = &s->script;
    double dt = SIM_PERIOD_NS * 1e-9;
    ptb_sample in = {.t = (double)n * dt};
    if (sc->mode == PTT_SCRIPT_PATH) {
        ptb_script_path(sc, in.t, s->pos, s->vel);
    }
    memcpy(in.pos_m, s->pos, sizeof s->pos);
    memcpy(in.vel_m_s, s->vel, sizeof s->vel);
    in.buttons = ptb_script_buttons(sc, in.t);
    in.fault = in.t >= sc->fault_t;
    in.done = in.t >= ptb_script_end(sc);
    double f[3] = {0, 0, 0};
    s->cb(s->user, &in, f);
    if (sc->mode == PTT_SCRIPT_FORCE) {
        /* Semi-implicit Euler over one tick under hand force + device force - hand damping. */
        double fh[3];
        ptb_script_force(sc, in.t, fh);
        for (int a = 0; a < 3; a++) {
            double acc = (fh[a] + f[a] - sc->damping_ns_per_m * s->vel[a]) / sc->mass_kg;
            s->vel[a] += dt * acc;
            s->pos[a] += dt * s->vel[a];
        }
    }
}

static int sim_start(ptb_device *d, ptbf_servo cb, void *user, char *err, size_t errsz)
{
    sim_dev *s = d->impl;
    s->cb = cb;
    s->user = user;
    return ptb_servo_thread_start(&s->servo, SIM_PERIOD_NS, sim_tick, s, 1, err, errsz);
}

static void sim_stop(ptb_device *d) { ptb_servo_thread_stop(&((sim_dev *)d->impl)->servo); }

static double sim_late_us(const ptb_device *d, double q)
{
    return ptb_servo_thread_late_us(&((const sim_dev *)d->impl)->servo, q);
}

static void sim_close(ptb_device *d)
{
    free(d->impl);
    d->impl = NULL;
}

const ptb_device_ops ptb_device_sim = {"sim", sim_open, sim_caps, sim_start, sim_stop, sim_close, sim_late_us};
