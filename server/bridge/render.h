/* What the servo does at each tick: renders the newest local force model sent by the server,
 * blending from the previous one, with the device's force, stiffness and damping limits, a
 * passivity observer and controller that keeps the net energy given to the hand at or below
 * zero, and a watchdog that ramps the force out when the model goes stale and holds it at zero
 * (latched) after a long silence, a lost link, a non-finite number or a device error, until
 * re-armed. Pure: no clock, no I/O; times are seconds of the caller's monotonic clock. */
#ifndef PTB_RENDER_H
#define PTB_RENDER_H

#include <stdint.h>

#include "protocol.h"

typedef struct {
    double max_force_n;           /* |F| never exceeds this */
    double max_stiffness_n_per_m; /* largest eigenvalue of K is scaled down to this */
    double max_damping_ns_per_m;  /* largest eigenvalue of B likewise */
    double stale_s;      /* model age at which the force starts to ramp out (and models arriving
                            older than this are rejected) */
    double ramp_s;       /* length of the ramp out, and of the ramp in after arming */
    double latch_s;      /* model age past which the output latches to zero */
    double future_s;     /* models stamped further ahead than this are rejected */
    double blend_min_s;  /* blend length bounds; the blend follows the model interval */
    double blend_max_s;
    double energy_max_j; /* cap of the observer's stored-energy reserve */
    int passivity;       /* 1: passivity observer and controller on */
} ptb_render_def;

/* Defaults for a device: its limits, 100 ms stale, 50 ms ramp, 250 ms latch, blending over one
 * model interval within 1..20 ms, a reserve cap of max force times 0.15 m, observer on. */
ptb_render_def ptb_render_default_def(const ptb_caps *caps);

/* A model in the form the servo evaluates: F = c - K x - B v. */
typedef struct {
    double c[3];
    double k[6];
    double b[6];
} ptb_lin;

typedef enum {
    PTT_MODEL_TAKEN = 0,
    PTT_MODEL_OLD = 1,     /* not newer than the one in use: ignored */
    PTT_MODEL_STALE = 2,   /* older than stale_s on arrival, or from the future: ignored */
    PTT_MODEL_INVALID = 3, /* K or B not positive semi-definite: ignored */
    PTT_MODEL_NAN = 4,     /* a non-finite number: ignored and the output latched */
} ptt_model_verdict;

typedef struct {
    double t;        /* now */
    double pos_m[3]; /* device position and velocity, device frame */
    double vel_m_s[3];
    int link_ok;      /* 0 once the link to the server is lost */
    int device_fault; /* nonzero: the device reported an error */
} ptb_render_in;

typedef struct {
    double force_n[3]; /* to command */
    double gain;       /* watchdog and arming factor applied, 0..1 */
    uint32_t latch;    /* ptt_latch bits, 0 while rendering */
    double age_s;      /* age of the model in use (-1: none yet) */
    double energy_j;   /* observer reserve after this tick */
    int pc_active;     /* 1 when the passivity controller changed the force */
} ptb_render_out;

typedef struct {
    ptb_render_def def;
    int have_model;
    uint32_t model_seq;
    double model_t;   /* when the model in use was valid (simulation instant, local clock) */
    double switch_t;  /* when it was taken */
    double arrive_t;  /* previous arrival, for the blend length */
    double blend_s;
    ptb_lin from, to;
    uint32_t latch;
    double armed_t;
    double energy_j;
    int have_prev;
    double prev_t, prev_pos[3], prev_force[3];
    /* counters */
    uint64_t taken, rejected_old, rejected_stale, rejected_invalid, rejected_nan, pc_ticks;
} ptb_render;

void ptb_render_init(ptb_render *r, const ptb_render_def *def);

/* Offers a model (seq from its header, model_t its time converted to the local clock) at
 * time now. Returns a ptt_model_verdict; only PTT_MODEL_TAKEN changes what is rendered. */
int ptb_render_offer(ptb_render *r, const ptb_model *m, uint32_t seq, double model_t, double now);

/* Clears the latch and ramps the force back in, when the model in use is fresh and the link
 * is up; returns 0, or -1 (nothing changed) otherwise. */
int ptb_render_arm(ptb_render *r, double now, int link_ok);

/* One servo tick. */
void ptb_render_tick(ptb_render *r, const ptb_render_in *in, ptb_render_out *out);

/* The model converted and limited as the servo uses it (exposed for tests). */
void ptb_render_linearise(const ptb_render_def *def, const ptb_model *m, ptb_lin *out);

#endif
