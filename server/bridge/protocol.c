#include "protocol.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define HEADER_LEN 16

/* Body length of each message type; 0 marks an unknown type. */
static size_t body_len(int type)
{
    switch (type) {
    case PTT_MSG_HELLO: return 8 + PTB_TOKEN_LEN + 8 + PTB_MAX_DEVICES * (PTB_NAME_LEN + 9 * 8);
    case PTT_MSG_WELCOME: return 16;
    case PTT_MSG_REJECT: return 4 + PTB_TEXT_LEN;
    case PTT_MSG_STATE: return 8 + 9 * 8 + 16;
    case PTT_MSG_MODEL: return 16 + 21 * 8;
    case PTT_MSG_PING:
    case PTT_MSG_PONG: return 24;
    case PTT_MSG_ARM: return 0;
    case PTT_MSG_BYE: return 4;
    default: return 0;
    }
}

static int known_type(int type) { return type >= PTT_MSG_HELLO && type <= PTT_MSG_BYE; }

typedef struct { uint8_t *p; } wcur;
typedef struct { const uint8_t *p; } rcur;

static void w_u8(wcur *c, uint8_t v) { *c->p++ = v; }
static void w_u32(wcur *c, uint32_t v)
{
    for (int i = 0; i < 4; i++) *c->p++ = (uint8_t)(v >> (8 * i));
}
static void w_u64(wcur *c, uint64_t v)
{
    for (int i = 0; i < 8; i++) *c->p++ = (uint8_t)(v >> (8 * i));
}
static void w_f64(wcur *c, double d)
{
    uint64_t v;
    memcpy(&v, &d, 8);
    w_u64(c, v);
}
static void w_f64n(wcur *c, const double *d, int n)
{
    for (int i = 0; i < n; i++) w_f64(c, d[i]);
}
/* Fixed-width text field: the string, NUL-padded (and always NUL-terminated on decode). */
static void w_text(wcur *c, const char *s, size_t width)
{
    size_t n = strnlen(s, width);
    memcpy(c->p, s, n);
    memset(c->p + n, 0, width - n);
    c->p += width;
}

static uint8_t r_u8(rcur *c) { return *c->p++; }
static uint32_t r_u32(rcur *c)
{
    uint32_t v = 0;
    for (int i = 0; i < 4; i++) v |= (uint32_t)*c->p++ << (8 * i);
    return v;
}
static uint64_t r_u64(rcur *c)
{
    uint64_t v = 0;
    for (int i = 0; i < 8; i++) v |= (uint64_t)*c->p++ << (8 * i);
    return v;
}
static double r_f64(rcur *c)
{
    uint64_t v = r_u64(c);
    double d;
    memcpy(&d, &v, 8);
    return d;
}
static void r_f64n(rcur *c, double *d, int n)
{
    for (int i = 0; i < n; i++) d[i] = r_f64(c);
}
static void r_text(rcur *c, char *s, size_t width)
{
    memcpy(s, c->p, width);
    s[width] = 0;
    c->p += width;
}

size_t ptb_encode(const ptb_msg *m, uint8_t *buf)
{
    wcur c = {buf};
    w_u32(&c, PTB_MAGIC);
    w_u8(&c, PTB_VERSION);
    w_u8(&c, m->h.type);
    w_u8(&c, m->h.device);
    w_u8(&c, m->h.flags);
    w_u32(&c, m->h.seq);
    w_u32(&c, m->h.session);
    switch (m->h.type) {
    case PTT_MSG_HELLO:
        w_u64(&c, m->u.hello.t_ns);
        w_text(&c, m->u.hello.token, PTB_TOKEN_LEN);
        w_u8(&c, m->u.hello.ndevices);
        for (int i = 0; i < 7; i++) w_u8(&c, 0);
        for (int d = 0; d < PTB_MAX_DEVICES; d++) {
            const ptb_caps *k = &m->u.hello.caps[d];
            w_text(&c, k->name, PTB_NAME_LEN);
            w_f64(&c, k->max_force_n);
            w_f64(&c, k->max_stiffness_n_per_m);
            w_f64(&c, k->max_damping_ns_per_m);
            w_f64n(&c, k->workspace_min_m, 3);
            w_f64n(&c, k->workspace_max_m, 3);
        }
        break;
    case PTT_MSG_WELCOME:
        w_u64(&c, m->u.welcome.t_ns);
        w_u32(&c, m->u.welcome.session);
        w_u32(&c, m->u.welcome.model_rate_hz);
        break;
    case PTT_MSG_REJECT:
        w_u32(&c, m->u.reject.code);
        w_text(&c, m->u.reject.message, PTB_TEXT_LEN);
        break;
    case PTT_MSG_STATE:
        w_u64(&c, m->u.state.t_ns);
        w_f64n(&c, m->u.state.pos_m, 3);
        w_f64n(&c, m->u.state.vel_m_s, 3);
        w_f64n(&c, m->u.state.force_n, 3);
        w_u32(&c, m->u.state.buttons);
        w_u32(&c, m->u.state.latch);
        w_u32(&c, m->u.state.model_seq);
        w_u32(&c, 0);
        break;
    case PTT_MSG_MODEL:
        w_u64(&c, m->u.model.t_ns);
        w_u64(&c, m->u.model.state_t_ns);
        w_f64n(&c, m->u.model.anchor_m, 3);
        w_f64n(&c, m->u.model.anchor_vel_m_s, 3);
        w_f64n(&c, m->u.model.force_n, 3);
        w_f64n(&c, m->u.model.k_n_per_m, 6);
        w_f64n(&c, m->u.model.b_ns_per_m, 6);
        break;
    case PTT_MSG_PING:
    case PTT_MSG_PONG:
        w_u64(&c, m->u.ping.t1_ns);
        w_u64(&c, m->u.ping.t2_ns);
        w_u64(&c, m->u.ping.t3_ns);
        break;
    case PTT_MSG_BYE: w_u32(&c, m->u.bye_reason); break;
    default: break;
    }
    return (size_t)(c.p - buf);
}

int ptb_decode(const uint8_t *buf, size_t len, ptb_msg *m, char *err, size_t errsz)
{
    if (len < HEADER_LEN) {
        snprintf(err, errsz, "datagram of %zu bytes is shorter than the %d-byte header", len, HEADER_LEN);
        return -1;
    }
    rcur c = {buf};
    uint32_t magic = r_u32(&c);
    if (magic != PTB_MAGIC) {
        snprintf(err, errsz, "bad magic 0x%08x (expected 0x%08x, \"PTHB\")", magic, PTB_MAGIC);
        return -1;
    }
    int version = r_u8(&c);
    if (version != PTB_VERSION) {
        snprintf(err, errsz, "protocol version %d is not supported (this side speaks %d)", version, PTB_VERSION);
        return -1;
    }
    memset(m, 0, sizeof *m);
    m->h.type = r_u8(&c);
    m->h.device = r_u8(&c);
    m->h.flags = r_u8(&c);
    m->h.seq = r_u32(&c);
    m->h.session = r_u32(&c);
    if (!known_type(m->h.type)) {
        snprintf(err, errsz, "unknown message type %d", m->h.type);
        return -1;
    }
    size_t want = HEADER_LEN + body_len(m->h.type);
    if (len != want) {
        snprintf(err, errsz, "message type %d must be %zu bytes, got %zu", m->h.type, want, len);
        return -1;
    }
    if ((m->h.type == PTT_MSG_STATE || m->h.type == PTT_MSG_MODEL) && m->h.device >= PTB_MAX_DEVICES) {
        snprintf(err, errsz, "device index %d out of range 0..%d", m->h.device, PTB_MAX_DEVICES - 1);
        return -1;
    }
    switch (m->h.type) {
    case PTT_MSG_HELLO:
        m->u.hello.t_ns = r_u64(&c);
        r_text(&c, m->u.hello.token, PTB_TOKEN_LEN);
        m->u.hello.ndevices = r_u8(&c);
        c.p += 7;
        for (int d = 0; d < PTB_MAX_DEVICES; d++) {
            ptb_caps *k = &m->u.hello.caps[d];
            r_text(&c, k->name, PTB_NAME_LEN - 1);
            c.p += 1;
            k->max_force_n = r_f64(&c);
            k->max_stiffness_n_per_m = r_f64(&c);
            k->max_damping_ns_per_m = r_f64(&c);
            r_f64n(&c, k->workspace_min_m, 3);
            r_f64n(&c, k->workspace_max_m, 3);
        }
        if (m->u.hello.ndevices < 1 || m->u.hello.ndevices > PTB_MAX_DEVICES) {
            snprintf(err, errsz, "HELLO announces %d devices (allowed 1..%d)", m->u.hello.ndevices, PTB_MAX_DEVICES);
            return -1;
        }
        break;
    case PTT_MSG_WELCOME:
        m->u.welcome.t_ns = r_u64(&c);
        m->u.welcome.session = r_u32(&c);
        m->u.welcome.model_rate_hz = r_u32(&c);
        break;
    case PTT_MSG_REJECT:
        m->u.reject.code = r_u32(&c);
        r_text(&c, m->u.reject.message, PTB_TEXT_LEN);
        break;
    case PTT_MSG_STATE:
        m->u.state.t_ns = r_u64(&c);
        r_f64n(&c, m->u.state.pos_m, 3);
        r_f64n(&c, m->u.state.vel_m_s, 3);
        r_f64n(&c, m->u.state.force_n, 3);
        m->u.state.buttons = r_u32(&c);
        m->u.state.latch = r_u32(&c);
        m->u.state.model_seq = r_u32(&c);
        break;
    case PTT_MSG_MODEL:
        m->u.model.t_ns = r_u64(&c);
        m->u.model.state_t_ns = r_u64(&c);
        r_f64n(&c, m->u.model.anchor_m, 3);
        r_f64n(&c, m->u.model.anchor_vel_m_s, 3);
        r_f64n(&c, m->u.model.force_n, 3);
        r_f64n(&c, m->u.model.k_n_per_m, 6);
        r_f64n(&c, m->u.model.b_ns_per_m, 6);
        break;
    case PTT_MSG_PING:
    case PTT_MSG_PONG:
        m->u.ping.t1_ns = r_u64(&c);
        m->u.ping.t2_ns = r_u64(&c);
        m->u.ping.t3_ns = r_u64(&c);
        break;
    case PTT_MSG_BYE: m->u.bye_reason = r_u32(&c); break;
    default: break;
    }
    return 0;
}

void ptb_sym3_mulv(const double s[6], const double x[3], double y[3])
{
    y[0] = s[0] * x[0] + s[3] * x[1] + s[5] * x[2];
    y[1] = s[3] * x[0] + s[1] * x[1] + s[4] * x[2];
    y[2] = s[5] * x[0] + s[4] * x[1] + s[2] * x[2];
}

/* Closed form for symmetric 3x3 (the trigonometric solution of the characteristic cubic). */
void ptb_sym3_eigenvalues(const double s[6], double ev[3])
{
    double a = s[0], b = s[1], c = s[2], d = s[3], e = s[4], f = s[5];
    double p1 = d * d + e * e + f * f;
    double q = (a + b + c) / 3.0;
    double p2 = (a - q) * (a - q) + (b - q) * (b - q) + (c - q) * (c - q) + 2.0 * p1;
    if (p2 <= 1e-300 * (1.0 + q * q)) {
        ev[0] = ev[1] = ev[2] = q;
        return;
    }
    double p = sqrt(p2 / 6.0);
    /* B = (A - qI) / p; r = det(B) / 2 */
    double ba = (a - q) / p, bb = (b - q) / p, bc = (c - q) / p, bd = d / p, be = e / p, bf = f / p;
    double det = ba * (bb * bc - be * be) - bd * (bd * bc - be * bf) + bf * (bd * be - bb * bf);
    double r = det / 2.0;
    double phi = r <= -1 ? M_PI / 3.0 : r >= 1 ? 0.0 : acos(r) / 3.0;
    double e1 = q + 2.0 * p * cos(phi);
    double e3 = q + 2.0 * p * cos(phi + 2.0 * M_PI / 3.0);
    double e2 = 3.0 * q - e1 - e3;
    ev[0] = e3;
    ev[1] = e2;
    ev[2] = e1;
}

static int all_finite(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}

/* Negative eigenvalues down to this fraction of the largest are rounding, not a bad matrix. */
#define PSD_TOL 1e-9

static int psd(const double s[6])
{
    double ev[3];
    ptb_sym3_eigenvalues(s, ev);
    double scale = fabs(ev[2]) > fabs(ev[0]) ? fabs(ev[2]) : fabs(ev[0]);
    return ev[0] >= -PSD_TOL * scale;
}

int ptb_model_check(const ptb_model *m, char *err, size_t errsz)
{
    if (!all_finite(m->anchor_m, 3) || !all_finite(m->anchor_vel_m_s, 3) || !all_finite(m->force_n, 3) ||
        !all_finite(m->k_n_per_m, 6) || !all_finite(m->b_ns_per_m, 6)) {
        snprintf(err, errsz, "model holds a non-finite number");
        return -1;
    }
    if (!psd(m->k_n_per_m)) {
        snprintf(err, errsz, "model stiffness is not positive semi-definite");
        return -1;
    }
    if (!psd(m->b_ns_per_m)) {
        snprintf(err, errsz, "model damping is not positive semi-definite");
        return -1;
    }
    return 0;
}

int ptb_caps_check(const ptb_caps *k, char *err, size_t errsz)
{
    if (!(k->max_force_n > 0 && k->max_force_n <= 50)) {
        snprintf(err, errsz, "device \"%s\": max force %g N outside (0, 50]", k->name, k->max_force_n);
        return -1;
    }
    if (!(k->max_stiffness_n_per_m >= 0 && k->max_stiffness_n_per_m <= 1e5)) {
        snprintf(err, errsz, "device \"%s\": max stiffness %g N/m outside [0, 1e5]", k->name, k->max_stiffness_n_per_m);
        return -1;
    }
    if (!(k->max_damping_ns_per_m >= 0 && k->max_damping_ns_per_m <= 1e3)) {
        snprintf(err, errsz, "device \"%s\": max damping %g N*s/m outside [0, 1e3]", k->name, k->max_damping_ns_per_m);
        return -1;
    }
    for (int i = 0; i < 3; i++) {
        double lo = k->workspace_min_m[i], hi = k->workspace_max_m[i];
        if (!(isfinite(lo) && isfinite(hi) && hi > lo && hi - lo <= 2.0)) {
            snprintf(err, errsz, "device \"%s\": workspace axis %d [%g, %g] m is empty or over 2 m", k->name, i, lo, hi);
            return -1;
        }
    }
    return 0;
}
