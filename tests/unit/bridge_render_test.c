/* The servo's force rendering against hand-computed values: the force and stiffness limits,
 * the watchdog's ramp and latch times, model rejection, re-arming, blending, and the
 * passivity controller against an environment that is active by construction. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "render.h"
#include "script.h"

static ptb_render_def touch_def(void)
{
    ptb_caps c;
    ptb_caps_preset("touch", &c);
    return ptb_render_default_def(&c);
}

static ptb_model spring(double k, double ax, double ay, double az)
{
    return (ptb_model){.anchor_m = {ax, ay, az}, .k_n_per_m = {k, k, k, 0, 0, 0}};
}

static ptb_render_out tick_at(ptb_render *r, double t, double x, double y, double z)
{
    ptb_render_in in = {.t = t, .pos_m = {x, y, z}, .link_ok = 1};
    ptb_render_out out;
    ptb_render_tick(r, &in, &out);
    return out;
}

static double norm3(const double *f) { return sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]); }

/* A renderer holding one spring taken at t = 0 and already ramped in. */
static void armed_with(ptb_render *r, const ptb_render_def *def, ptb_model m)
{
    ptb_render_init(r, def);
    CHECK_EQ_INT(ptb_render_offer(r, &m, 1, 0.0, 0.0), PTT_MODEL_TAKEN);
}

static void force_clamped_even_at_1e6(void)
{
    ptb_render_def def = touch_def();
    def.passivity = 0;
    ptb_render r;
    armed_with(&r, &def, spring(1e6, 0, 0, 0));
    /* 10 cm from the anchor: 1e6 N/m would be 1e5 N; the device's limit 400 N/m, 40 N; clamp 3.3 N. */
    ptb_render_out o = tick_at(&r, 0.06, 0.1, 0, 0);
    CHECK_NEAR(norm3(o.force_n), 3.3, 1e-12);
    CHECK(o.force_n[0] < 0);
    /* 1 mm away: under the clamp, so the stiffness limit shows: 400 N/m * 1 mm. */
    o = tick_at(&r, 0.061, 0, -0.001, 0);
    CHECK_NEAR(o.force_n[1], 0.4, 1e-12);
    /* A stiffness matrix with an eigenvalue of 1e6 along (1,1,0)/sqrt2 is scaled as a whole. */
    ptb_model m = {.k_n_per_m = {5e5, 5e5, 0, 5e5, 0, 0}};
    CHECK_EQ_INT(ptb_render_offer(&r, &m, 2, 0.062, 0.062), PTT_MODEL_TAKEN);
    o = tick_at(&r, 0.1, 0.001, 0.001, 0);
    /* K' = 400 * (d d^T): K' (1,1,0) mm = 400 * sqrt2 mm along d, i.e. 0.4 N on each axis */
    CHECK_NEAR(o.force_n[0], -0.4, 1e-9);
    CHECK_NEAR(o.force_n[1], -0.4, 1e-9);
    /* Damping is limited the same way: 1e4 N*s/m against 4 N*s/m at 0.1 m/s is 0.4 N. */
    ptb_model b = {.b_ns_per_m = {1e4, 1e4, 1e4, 0, 0, 0}};
    CHECK_EQ_INT(ptb_render_offer(&r, &b, 3, 0.1, 0.1), PTT_MODEL_TAKEN);
    ptb_render_in in = {.t = 0.15, .vel_m_s = {0, 0, 0.1}, .link_ok = 1};
    ptb_render_tick(&r, &in, &o);
    CHECK_NEAR(o.force_n[2], -0.4, 1e-12);
}

static void watchdog_ramps_then_latches(void)
{
    ptb_render_def def = touch_def();
    def.passivity = 0;
    ptb_render r;
    armed_with(&r, &def, spring(100, 0, 0, 0));
    /* At x = 1 cm the spring gives -1 N; the gain follows the model's age. */
    CHECK_NEAR(tick_at(&r, 0.060, 0.01, 0, 0).force_n[0], -1.0, 1e-12);
    CHECK_NEAR(tick_at(&r, 0.100, 0.01, 0, 0).force_n[0], -1.0, 1e-12);
    ptb_render_out o = tick_at(&r, 0.125, 0.01, 0, 0);
    CHECK_NEAR(o.gain, 0.5, 1e-9);
    CHECK_NEAR(o.force_n[0], -0.5, 1e-9);
    CHECK_EQ_INT(o.latch, 0);
    o = tick_at(&r, 0.150, 0.01, 0, 0);
    CHECK_NEAR(o.force_n[0], 0.0, 1e-12);
    CHECK_EQ_INT(tick_at(&r, 0.249, 0.01, 0, 0).latch, 0);
    o = tick_at(&r, 0.251, 0.01, 0, 0);
    CHECK_EQ_INT(o.latch, PTT_LATCH_STALE);
    /* A fresh model is taken but does not unlatch the output. */
    ptb_model m = spring(100, 0, 0, 0);
    CHECK_EQ_INT(ptb_render_offer(&r, &m, 2, 0.300, 0.300), PTT_MODEL_TAKEN);
    CHECK_NEAR(tick_at(&r, 0.301, 0.01, 0, 0).force_n[0], 0.0, 0);
    /* Arming brings it back, ramped in over 50 ms. */
    CHECK_EQ_INT(ptb_render_arm(&r, 0.302, 1), 0);
    o = tick_at(&r, 0.327, 0.01, 0, 0);
    CHECK_EQ_INT(o.latch, 0);
    CHECK_NEAR(o.gain, 0.5, 1e-9);
    CHECK_NEAR(tick_at(&r, 0.360, 0.01, 0, 0).force_n[0], -1.0, 1e-12);
}

static void arm_needs_a_fresh_model_and_a_link(void)
{
    ptb_render_def def = touch_def();
    ptb_render r;
    armed_with(&r, &def, spring(100, 0, 0, 0));
    tick_at(&r, 0.3, 0, 0, 0);
    CHECK_EQ_INT(r.latch, PTT_LATCH_STALE);
    CHECK_EQ_INT(ptb_render_arm(&r, 0.3, 1), -1); /* the model is 300 ms old */
    ptb_model m = spring(100, 0, 0, 0);
    ptb_render_offer(&r, &m, 2, 0.31, 0.31);
    CHECK_EQ_INT(ptb_render_arm(&r, 0.31, 0), -1); /* no link */
    CHECK_EQ_INT(r.latch, PTT_LATCH_STALE);
    CHECK_EQ_INT(ptb_render_arm(&r, 0.31, 1), 0);
    CHECK_EQ_INT(r.latch, 0);
}

static void link_loss_device_error_and_nan_latch(void)
{
    ptb_render_def def = touch_def();
    ptb_render r;
    armed_with(&r, &def, spring(100, 0, 0, 0));
    ptb_render_in in = {.t = 0.06, .pos_m = {0.01, 0, 0}, .link_ok = 0};
    ptb_render_out o;
    ptb_render_tick(&r, &in, &o);
    CHECK_EQ_INT(o.latch, PTT_LATCH_LINK);
    CHECK_NEAR(norm3(o.force_n), 0, 0);

    armed_with(&r, &def, spring(100, 0, 0, 0));
    in = (ptb_render_in){.t = 0.06, .pos_m = {0.01, 0, 0}, .link_ok = 1, .device_fault = 1};
    ptb_render_tick(&r, &in, &o);
    CHECK_EQ_INT(o.latch, PTT_LATCH_DEVICE);
    CHECK_NEAR(norm3(o.force_n), 0, 0);

    armed_with(&r, &def, spring(100, 0, 0, 0));
    in = (ptb_render_in){.t = 0.06, .pos_m = {NAN, 0, 0}, .link_ok = 1};
    ptb_render_tick(&r, &in, &o);
    CHECK_EQ_INT(o.latch, PTT_LATCH_NAN);
    CHECK_NEAR(norm3(o.force_n), 0, 0);

    armed_with(&r, &def, spring(100, 0, 0, 0));
    CHECK_NEAR(tick_at(&r, 0.06, 0.01, 0, 0).force_n[0], -1, 1e-12);
    ptb_model bad = spring(100, 0, 0, 0);
    bad.b_ns_per_m[4] = NAN;
    CHECK_EQ_INT(ptb_render_offer(&r, &bad, 2, 0.061, 0.061), PTT_MODEL_NAN);
    o = tick_at(&r, 0.062, 0.01, 0, 0);
    CHECK_EQ_INT(o.latch, PTT_LATCH_NAN);
    CHECK_NEAR(norm3(o.force_n), 0, 0);
    CHECK_EQ_INT(r.rejected_nan, 1);
    CHECK_EQ_INT(r.model_seq, 1); /* the NaN model was never used */
}

static void stale_old_future_and_invalid_models_ignored(void)
{
    ptb_render_def def = touch_def();
    def.passivity = 0;
    ptb_render r;
    ptb_render_init(&r, &def);
    ptb_model m = spring(100, 0, 0, 0);
    CHECK_EQ_INT(ptb_render_offer(&r, &m, 1, 0.0, 0.101), PTT_MODEL_STALE);
    CHECK_EQ_INT(ptb_render_offer(&r, &m, 1, 0.2, 0.101), PTT_MODEL_STALE);
    CHECK_NEAR(norm3(tick_at(&r, 0.102, 0.01, 0, 0).force_n), 0, 0);
    CHECK_EQ_INT(r.rejected_stale, 2);
    CHECK_EQ_INT(ptb_render_offer(&r, &m, 5, 0.1, 0.102), PTT_MODEL_TAKEN);
    ptb_model other = spring(300, 0, 0, 0);
    CHECK_EQ_INT(ptb_render_offer(&r, &other, 5, 0.103, 0.103), PTT_MODEL_OLD);
    CHECK_EQ_INT(ptb_render_offer(&r, &other, 4, 0.103, 0.103), PTT_MODEL_OLD);
    ptb_model neg = spring(-10, 0, 0, 0);
    CHECK_EQ_INT(ptb_render_offer(&r, &neg, 6, 0.103, 0.103), PTT_MODEL_INVALID);
    CHECK_EQ_INT(r.latch, 0);
    /* Still the 100 N/m spring (ramped in at t = 0.102 over 50 ms). */
    CHECK_NEAR(tick_at(&r, 0.16, 0.01, 0, 0).force_n[0], -1.0, 1e-12);
    /* Sequence numbers wrap: 0 follows 0xffffffff. */
    ptb_render_init(&r, &def);
    CHECK_EQ_INT(ptb_render_offer(&r, &m, 0xfffffffeu, 0.2, 0.2), PTT_MODEL_TAKEN);
    CHECK_EQ_INT(ptb_render_offer(&r, &m, 0xffffffffu, 0.201, 0.201), PTT_MODEL_TAKEN);
    CHECK_EQ_INT(ptb_render_offer(&r, &other, 0, 0.202, 0.202), PTT_MODEL_TAKEN);
    CHECK_EQ_INT(ptb_render_offer(&r, &other, 0xffffffffu, 0.203, 0.203), PTT_MODEL_OLD);
}

static void blends_from_the_old_model_to_the_new(void)
{
    ptb_render_def def = touch_def();
    def.passivity = 0;
    ptb_render r;
    armed_with(&r, &def, spring(100, 0, 0, 0));
    /* Models every 5 ms: the blend follows that interval. */
    ptb_model a = spring(100, 0, 0, 0);
    ptb_render_offer(&r, &a, 2, 0.1, 0.1);
    ptb_model b = spring(100, 0.01, 0, 0); /* anchor moved 1 cm: force at x = 0 goes 0 -> +1 N */
    ptb_render_offer(&r, &b, 3, 0.105, 0.105);
    CHECK_NEAR(tick_at(&r, 0.105, 0, 0, 0).force_n[0], 0.0, 1e-12);
    CHECK_NEAR(tick_at(&r, 0.1075, 0, 0, 0).force_n[0], 0.5, 1e-9);
    CHECK_NEAR(tick_at(&r, 0.110, 0, 0, 0).force_n[0], 1.0, 1e-12);
    /* A model arriving mid-blend continues from where the blend had got to. */
    ptb_model c = spring(100, -0.01, 0, 0);
    ptb_render_offer(&r, &c, 4, 0.110, 0.110); /* blend over 5 ms, +1 N -> -1 N */
    ptb_model d = spring(100, 0.03, 0, 0);
    ptb_render_offer(&r, &d, 5, 0.112, 0.112); /* 2 ms later: blend over 2 ms */
    /* At 0.112 the c-blend was 40% along, from +1 to -1 N: +0.2 N; then on to +3 N. */
    CHECK_NEAR(tick_at(&r, 0.112, 0, 0, 0).force_n[0], 0.2, 1e-9);
    CHECK_NEAR(tick_at(&r, 0.113, 0, 0, 0).force_n[0], 1.6, 1e-9);
    CHECK_NEAR(tick_at(&r, 0.114, 0, 0, 0).force_n[0], 3.0, 1e-9);
}

/* Net work the rendered force does on a hand moving along x(t) = A sin(2 pi f t) against a
 * spring the "server" evaluates from the position `lag` ticks ago and sends as a pure force. */
static double delayed_spring_work(int passivity, int lag, int *pc_ticks)
{
    ptb_render_def def = touch_def();
    def.passivity = passivity;
    ptb_render r;
    ptb_render_init(&r, &def);
    double dt = 0.001, A = 0.02, f = 2.0, k = 150, work = 0, prev_x = 0, prev_f = 0;
    double hist[64] = {0};
    int n = 4000;
    for (int i = 0; i < n; i++) {
        double t = i * dt;
        double x = A * sin(2 * M_PI * f * t), v = A * 2 * M_PI * f * cos(2 * M_PI * f * t);
        hist[i % 64] = x;
        double x_old = i >= lag ? hist[(i - lag) % 64] : 0;
        ptb_model m = {.force_n = {-k * x_old, 0, 0}};
        ptb_render_offer(&r, &m, (uint32_t)i + 1, t, t);
        ptb_render_in in = {.t = t, .pos_m = {x, 0, 0}, .vel_m_s = {v, 0, 0}, .link_ok = 1};
        ptb_render_out o;
        ptb_render_tick(&r, &in, &o);
        if (i > 0) work += prev_f * (x - prev_x);
        prev_x = x;
        prev_f = o.force_n[0];
    }
    *pc_ticks = (int)r.pc_ticks;
    return work;
}

static void passivity_bounds_the_energy_given(void)
{
    int pc_off, pc_on;
    double w_off = delayed_spring_work(0, 5, &pc_off);
    double w_on = delayed_spring_work(1, 5, &pc_on);
    /* The delayed spring gives the hand energy on every cycle: k A^2 pi sin(2 pi f lag dt) per
     * cycle, about 11 mJ over 8 cycles here (less the ramp-in). */
    double expect = 8 * 150 * 0.02 * 0.02 * M_PI * sin(2 * M_PI * 2.0 * 0.005);
    CHECK_MSG(w_off > 0.5 * expect, "without the observer the work is %g J (analytic %g J)", w_off, expect);
    CHECK_MSG(w_on <= 1e-9, "with the observer the hand gained %g J", w_on);
    CHECK_EQ_INT(pc_off, 0);
    CHECK(pc_on > 0);
}

static void passivity_leaves_a_resting_hand_alone(void)
{
    /* A static offset force on a hand at rest does no work, so the controller keeps out of it. */
    ptb_render_def def = touch_def();
    ptb_render r;
    ptb_render_init(&r, &def);
    ptb_model m = {.force_n = {0, 2.0, 0}};
    ptb_render_offer(&r, &m, 1, 0, 0);
    ptb_render_out o;
    for (int i = 0; i < 100; i++) o = tick_at(&r, i * 0.001, 0, 0, 0);
    CHECK_NEAR(o.force_n[1], 2.0, 1e-12);
    CHECK_EQ_INT(r.pc_ticks, 0);
}

CHECK_MAIN("bridge_render", CASE(force_clamped_even_at_1e6), CASE(watchdog_ramps_then_latches),
           CASE(arm_needs_a_fresh_model_and_a_link), CASE(link_loss_device_error_and_nan_latch),
           CASE(stale_old_future_and_invalid_models_ignored), CASE(blends_from_the_old_model_to_the_new),
           CASE(passivity_bounds_the_energy_given), CASE(passivity_leaves_a_resting_hand_alone))
