#include "render.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

ptb_render_def ptb_render_default_def(const ptb_caps *caps)
{
    return (ptb_render_def){
        .max_force_n = caps->max_force_n,
        .max_stiffness_n_per_m = caps->max_stiffness_n_per_m,
        .max_damping_ns_per_m = caps->max_damping_ns_per_m,
        .stale_s = 0.100,
        .ramp_s = 0.050,
        .latch_s = 0.250,
        .future_s = 0.050,
        .blend_min_s = 0.001,
        .blend_max_s = 0.020,
        .energy_max_j = caps->max_force_n * 0.15,
        .passivity = 1,
    };
}

void ptb_render_init(ptb_render *r, const ptb_render_def *def)
{
    memset(r, 0, sizeof *r);
    r->def = *def;
    r->armed_t = -INFINITY;
}

/* s scaled so that its largest eigenvalue is at most limit. */
static void limit_sym(const double in[6], double limit, double out[6])
{
    double ev[3];
    ptb_sym3_eigenvalues(in, ev);
    double s = ev[2] > limit ? (limit > 0 ? limit / ev[2] : 0.0) : 1.0;
    for (int i = 0; i < 6; i++) out[i] = in[i] * s;
}

void ptb_render_linearise(const ptb_render_def *def, const ptb_model *m, ptb_lin *out)
{
    limit_sym(m->k_n_per_m, def->max_stiffness_n_per_m, out->k);
    limit_sym(m->b_ns_per_m, def->max_damping_ns_per_m, out->b);
    double ka[3], bv[3];
    ptb_sym3_mulv(out->k, m->anchor_m, ka);
    ptb_sym3_mulv(out->b, m->anchor_vel_m_s, bv);
    for (int i = 0; i < 3; i++) out->c[i] = m->force_n[i] + ka[i] + bv[i];
}

static void lin_mix(const ptb_lin *a, const ptb_lin *b, double w, ptb_lin *out)
{
    for (int i = 0; i < 3; i++) out->c[i] = (1 - w) * a->c[i] + w * b->c[i];
    for (int i = 0; i < 6; i++) {
        out->k[i] = (1 - w) * a->k[i] + w * b->k[i];
        out->b[i] = (1 - w) * a->b[i] + w * b->b[i];
    }
}

static double blend_weight(const ptb_render *r, double now)
{
    if (r->blend_s <= 0) return 1.0;
    double w = (now - r->switch_t) / r->blend_s;
    return w < 0 ? 0 : w > 1 ? 1 : w;
}

_Static_assert(offsetof(ptb_model, b_ns_per_m) - offsetof(ptb_model, anchor_m) == 15 * sizeof(double),
               "ptb_model numbers must be contiguous");

int ptb_render_offer(ptb_render *r, const ptb_model *m, uint32_t seq, double model_t, double now)
{
    const double *nums = &m->anchor_m[0];
    int finite = isfinite(model_t);
    /* anchor, anchor_vel, force, k, b are 21 consecutive doubles in ptb_model. */
    for (int i = 0; i < 21; i++) finite = finite && isfinite(nums[i]);
    if (!finite) {
        r->rejected_nan++;
        r->latch |= PTT_LATCH_NAN;
        return PTT_MODEL_NAN;
    }
    char why[96];
    if (ptb_model_check(m, why, sizeof why) < 0) {
        r->rejected_invalid++;
        return PTT_MODEL_INVALID;
    }
    if (r->have_model && (int32_t)(seq - r->model_seq) <= 0) {
        r->rejected_old++;
        return PTT_MODEL_OLD;
    }
    double age = now - model_t;
    if (age > r->def.stale_s || age < -r->def.future_s) {
        r->rejected_stale++;
        return PTT_MODEL_STALE;
    }
    ptb_lin next;
    ptb_render_linearise(&r->def, m, &next);
    if (r->have_model) {
        /* Start the new blend from wherever the current one has got to. */
        ptb_lin cur;
        lin_mix(&r->from, &r->to, blend_weight(r, now), &cur);
        r->from = cur;
        double interval = now - r->arrive_t;
        r->blend_s = interval < r->def.blend_min_s ? r->def.blend_min_s
                   : interval > r->def.blend_max_s ? r->def.blend_max_s : interval;
    } else {
        r->from = next;
        r->blend_s = 0;
        r->armed_t = now;
    }
    r->to = next;
    r->have_model = 1;
    r->model_seq = seq;
    r->model_t = model_t;
    r->switch_t = now;
    r->arrive_t = now;
    r->taken++;
    return PTT_MODEL_TAKEN;
}

int ptb_render_arm(ptb_render *r, double now, int link_ok)
{
    if (!link_ok || !r->have_model || now - r->model_t > r->def.stale_s) return -1;
    r->latch = 0;
    r->armed_t = now;
    r->energy_j = 0;
    return 0;
}

static int finite3(const double *v) { return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]); }
static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void clamp_norm(double f[3], double max)
{
    double n = sqrt(dot3(f, f));
    if (n > max) {
        double s = max / n;
        for (int i = 0; i < 3; i++) f[i] *= s;
    }
}

void ptb_render_tick(ptb_render *r, const ptb_render_in *in, ptb_render_out *out)
{
    const ptb_render_def *d = &r->def;
    memset(out, 0, sizeof *out);
    int finite_in = finite3(in->pos_m) && finite3(in->vel_m_s);
    if (!finite_in) r->latch |= PTT_LATCH_NAN;
    if (in->device_fault) r->latch |= PTT_LATCH_DEVICE;
    if (!in->link_ok && r->have_model) r->latch |= PTT_LATCH_LINK;

    /* Observer: the work the last commanded force did on the hand over the last interval. */
    double dt = 0.001;
    if (r->have_prev && finite_in) {
        double dx[3] = {in->pos_m[0] - r->prev_pos[0], in->pos_m[1] - r->prev_pos[1], in->pos_m[2] - r->prev_pos[2]};
        r->energy_j -= dot3(r->prev_force, dx);
        if (r->energy_j > d->energy_max_j) r->energy_j = d->energy_max_j;
        if (in->t - r->prev_t > 0) dt = in->t - r->prev_t;
    }

    double f[3] = {0, 0, 0};
    out->age_s = r->have_model ? in->t - r->model_t : -1;
    if (r->have_model && out->age_s > d->latch_s) r->latch |= PTT_LATCH_STALE;
    if (r->have_model && !r->latch) {
        double age = out->age_s;
        double gw = age <= d->stale_s ? 1.0 : age >= d->stale_s + d->ramp_s ? 0.0 : 1.0 - (age - d->stale_s) / d->ramp_s;
        double ga = d->ramp_s > 0 ? (in->t - r->armed_t) / d->ramp_s : 1.0;
        ga = ga < 0 ? 0 : ga > 1 ? 1 : ga;
        out->gain = gw * ga;
        ptb_lin l;
        lin_mix(&r->from, &r->to, blend_weight(r, in->t), &l);
        double kx[3], bv[3];
        ptb_sym3_mulv(l.k, in->pos_m, kx);
        ptb_sym3_mulv(l.b, in->vel_m_s, bv);
        for (int i = 0; i < 3; i++) f[i] = l.c[i] - kx[i] - bv[i];
        clamp_norm(f, d->max_force_n);
        for (int i = 0; i < 3; i++) f[i] *= out->gain;
        if (d->passivity) {
            /* Controller: take out of the force, along the velocity, whatever would give the
             * hand more energy over the coming interval than the reserve holds. */
            double vv = dot3(in->vel_m_s, in->vel_m_s);
            double give = dot3(f, in->vel_m_s) * dt;
            if (r->energy_j - give < 0 && vv > 1e-12) {
                double beta = (give - r->energy_j) / (vv * dt);
                for (int i = 0; i < 3; i++) f[i] -= beta * in->vel_m_s[i];
                clamp_norm(f, d->max_force_n);
                out->pc_active = 1;
                r->pc_ticks++;
            }
        }
        if (!finite3(f)) {
            r->latch |= PTT_LATCH_NAN;
            f[0] = f[1] = f[2] = 0;
        }
    }
    out->latch = r->latch;
    if (r->latch) out->gain = 0;
    memcpy(out->force_n, f, sizeof f);
    out->energy_j = r->energy_j;
    r->have_prev = finite_in;
    r->prev_t = in->t;
    if (finite_in) memcpy(r->prev_pos, in->pos_m, sizeof r->prev_pos);
    memcpy(r->prev_force, f, sizeof f);
}
