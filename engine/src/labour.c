#include "labour.h"
#include "labour_fields.h"
#include "labour_track.h"

#include <math.h>
#include <string.h>

_Static_assert(PT_LABOUR_NEVENT == PT_NEVENT, "labour_track.h must size the event table");

static const char *const event_names[PT_NEVENT] = {
    "engagement", "descent", "flexion", "internal rotation", "extension",
    "head born", "restitution", "external rotation", "expulsion", "arrest",
};
static const char *const arrest_names[] = {"none", "arrest of descent", "transverse arrest", "persistent OP",
                                           "shoulder dystocia"};
static const struct { const char *name; double angle; } positions[PT_NPOSITION] = {
    {"LOT", 0}, {"LOA", 45}, {"OA", 90}, {"ROA", 135}, {"ROT", 180}, {"ROP", -135}, {"OP", -90}, {"LOP", -45},
};

const char *pt_event_name(int e) { return e >= 0 && e < PT_NEVENT ? event_names[e] : "unknown"; }
const char *pt_arrest_name(int r) { return r >= 0 && r <= PT_ARREST_SHOULDER_DYSTOCIA ? arrest_names[r] : "unknown"; }
const char *pt_position_name(int p) { return p >= 0 && p < PT_NPOSITION ? positions[p].name : "unknown"; }
double pt_position_angle_deg(int p) { return p >= 0 && p < PT_NPOSITION ? positions[p].angle : 0.0; }

static double wrap180(double a)
{
    a = fmod(a + 180.0, 360.0);
    if (a < 0) a += 360.0;
    return a - 180.0;
}

int pt_position_nearest(double rotation_deg)
{
    int best = 0;
    for (int p = 1; p < PT_NPOSITION; p++)
        if (fabs(wrap180(rotation_deg - positions[p].angle)) < fabs(wrap180(rotation_deg - positions[best].angle)))
            best = p;
    return best;
}

static double P(const pt_model *m, const pt_data *d, int i) { return d->param[m->labour_param_adr + i]; }

double labour_expulsion(const pt_model *m, const pt_data *d)
{
    double override = P(m, d, PT_LP_OVERRIDE);
    if (override >= 0) return override;
    double t = d->time, ramp = P(m, d, PT_LP_RAMP);
    double start = P(m, d, PT_LP_PEAK_START), max = P(m, d, PT_LP_PEAK_MAX), base = P(m, d, PT_LP_BASE);
    double peak = ramp > 0 && t < ramp ? start + (max - start) * t / ramp : max;
    double period = P(m, d, PT_LP_PERIOD), duty = P(m, d, PT_LP_DUTY);
    double phase = fmod(t, period) / period;
    /* a smooth contraction: sin^2 rise and fall over the duty part of the cycle */
    double s = phase < duty ? sin(PT_PI * phase / duty) : 0.0;
    double f = base + (peak - base) * s * s;
    if (d->event_time[PT_EV_HEAD_BORN] >= 0) f *= P(m, d, PT_LP_AFTER_HEAD);
    return f;
}

/* The direction of the push: the expulsion axis (the uterus's), turning to the fetal axis, from
 * the trunk's centre to the head's, between the two stations (linear in the station of the
 * last update): once the head is deep in the pelvis the fundus pushes it along the fetal spine. */
static pt_vec3 expulsion_direction(const pt_model *m, const pt_data *d)
{
    pt_vec3 uterine = ptu_v3_load(m->expulsion_axis);
    double from = P(m, d, PT_LP_FETAL_FROM), to = P(m, d, PT_LP_FETAL_TO), station = d->labour_out[1];
    double w = to > from ? (station - from) / (to - from) : station >= from;
    if (!(w > 0)) return uterine;
    pt_vec3 fetal = ptu_v3_sub(ptu_v3_load(&d->body_pos[3 * m->head_body]), ptu_v3_load(&d->body_pos[3 * m->trunk_body]));
    double n = ptu_v3_norm(fetal);
    if (!(n > 1e-9)) return uterine;
    w = fmin(w, 1.0);
    pt_vec3 dir = ptu_v3_add(ptu_v3_scale(uterine, 1 - w), ptu_v3_scale(fetal, w / n));
    double dn = ptu_v3_norm(dir);
    return dn > 1e-9 ? ptu_v3_scale(dir, 1 / dn) : uterine;
}

void labour_apply(rigid_system *s)
{
    const pt_model *m = s->m;
    pt_data *d = s->d;
    if (!m->has_labour) return;
    double f = labour_expulsion(m, d);
    d->labour_out[3] = f;
    int t = m->trunk_body;
    pt_quat q = ptu_q_load(&d->body_quat[4 * t]);
    pt_vec3 at = ptu_v3_add(ptu_v3_load(&d->body_pos[3 * t]), ptu_q_rotate(q, ptu_v3_load(m->expulsion_point)));
    rigid_system_force_at(s, t, at, ptu_v3_scale(expulsion_direction(m, d), f));
}

/* The farthest point of the head's ellipsoid (or sphere) along unit dir, pelvis frame. */
static pt_vec3 head_support(const pt_model *m, const pt_data *d, pt_vec3 dir)
{
    int h = m->head_body;
    pt_quat q = ptu_q_mul(ptu_q_load(&d->body_quat[4 * h]), ptu_q_load(&m->body_shape_quat[4 * h]));
    pt_vec3 c = ptu_v3_load(&d->body_pos[3 * h]);
    const double *a = &m->body_size[3 * h];
    double ax = a[0], ay = a[1], az = a[2];
    if (m->body_shape[h] == PT_SHAPE_SPHERE) ay = az = ax;
    pt_vec3 u = ptu_q_unrotate(q, dir);
    pt_vec3 au = ptu_v3(ax * u.x, ay * u.y, az * u.z);
    double n = ptu_v3_norm(au);
    if (!(n > 0)) return c;
    pt_vec3 p = ptu_v3(ax * au.x / n, ay * au.y / n, az * au.z / n);
    return ptu_v3_add(c, ptu_q_rotate(q, p));
}

/* The head's lowest point in the pelvis frame. */
static pt_vec3 leading_point(const pt_model *m, const pt_data *d) { return head_support(m, d, ptu_v3(0, -1, 0)); }

/* Occiput direction (-z of the head) in the transverse plane, deg in (-180, 180]. */
static double raw_rotation(const pt_model *m, const pt_data *d)
{
    pt_vec3 o = ptu_q_rotate(ptu_q_load(&d->body_quat[4 * m->head_body]), ptu_v3(0, 0, -1));
    return atan2(o.z, o.x) / PT_DEG;
}

void pt_labour_metrics_of(const pt_model *m, const pt_data *d, pt_labour_metrics *out)
{
    memset(out, 0, sizeof *out);
    if (!m->has_labour) return;
    out->leading_y = leading_point(m, d).y;
    out->station_cm = (m->spines_y - out->leading_y) * 100.0;
    out->rotation_deg = d->labour_track[TR_STARTED] ? d->labour_track[TR_ROT] : raw_rotation(m, d);
    out->expulsion_n = d->labour_out[3];
}

double pt_event_time(const pt_model *m, const pt_data *d, int e)
{
    (void)m;
    return e >= 0 && e < PT_NEVENT ? d->event_time[e] : -1;
}

int pt_arrest_reason(const pt_model *m, const pt_data *d)
{
    (void)m;
    return (int)d->labour_track[TR_ARREST];
}

static void happen(pt_data *d, int e)
{
    if (d->event_time[e] < 0) d->event_time[e] = d->time;
}

static int has(const pt_data *d, int e) { return d->event_time[e] >= 0; }

static int arrest_cause(const pt_model *m, const pt_data *d, double rot, double station)
{
    (void)m;
    if (has(d, PT_EV_HEAD_BORN)) return PT_ARREST_SHOULDER_DYSTOCIA;
    double r = wrap180(rot);
    if (station >= 0 && (fabs(r) < 30 || fabs(wrap180(r - 180)) < 30)) return PT_ARREST_TRANSVERSE;
    if (fabs(wrap180(r + 90)) < 30) return PT_ARREST_PERSISTENT_OP;
    return PT_ARREST_DESCENT;
}

/* Internal rotation brings the occiput forward, under the symphysis: it has come 45 degrees
 * nearer OA (90) than it started, or within 15 degrees of OA from farther. A turn towards the
 * sacrum (LOT to OP) is not one, however large. */
static int turned_towards_oa(double rot0, double rot)
{
    double from = fabs(wrap180(rot0 - 90.0)), now = fabs(wrap180(rot - 90.0));
    return from - now >= 45.0 || (from > 15.0 && now <= 15.0);
}

/* The head's angle on its trunk about neck axis k (0 flexion, 1 twist), rad: the sum over both
 * pivots of NM04. */
static double neck_angle(const pt_model *m, const pt_data *d, int k)
{
    double a = m->neck_bushing >= 0 ? d->bushing_angle[3 * m->neck_bushing + k] : 0.0;
    if (m->neck_bushing_lower >= 0) a += d->bushing_angle[3 * m->neck_bushing_lower + k];
    return a;
}

/* How far the shoulders' line (the trunk's x axis) lies from the pelvis's front-to-back axis in
 * the transverse plane, deg in [0, 90]. */
static double shoulders_off_ap(const pt_model *m, const pt_data *d)
{
    pt_vec3 s = ptu_q_rotate(ptu_q_load(&d->body_quat[4 * m->trunk_body]), ptu_v3(1, 0, 0));
    double a = fabs(atan2(s.x, s.z)) / PT_DEG;
    return a > 90 ? 180 - a : a;
}

void labour_update(const pt_model *m, pt_data *d)
{
    if (!m->has_labour) return;
    double *tr = d->labour_track;
    pt_vec3 lead = leading_point(m, d);
    double raw = raw_rotation(m, d);
    if (!tr[TR_STARTED]) {
        tr[TR_STARTED] = 1;
        tr[TR_ROT] = tr[TR_ROT0] = tr[TR_ROT_RAW] = raw;
        tr[TR_LEAD0] = tr[TR_PROGRESS_Y] = lead.y;
        tr[TR_PROGRESS_T] = d->time;
    }
    /* unwrap: rotation over a step is far below 180 degrees */
    tr[TR_ROT] += wrap180(raw - tr[TR_ROT_RAW]);
    tr[TR_ROT_RAW] = raw;
    double rot = tr[TR_ROT], station = (m->spines_y - lead.y) * 100.0;
    d->labour_out[0] = lead.y;
    d->labour_out[1] = station;
    d->labour_out[2] = rot;

    const double *hc = &d->body_pos[3 * m->head_body], *tc = &d->body_pos[3 * m->trunk_body];
    double neck_flexion = neck_angle(m, d, 0);

    if (hc[1] <= 0) happen(d, PT_EV_ENGAGEMENT);
    if (lead.y <= tr[TR_LEAD0] - 0.01) happen(d, PT_EV_DESCENT);
    if (neck_flexion >= 10 * PT_DEG) happen(d, PT_EV_FLEXION);
    if (turned_towards_oa(tr[TR_ROT0], rot) && !has(d, PT_EV_HEAD_BORN)) happen(d, PT_EV_INTERNAL_ROTATION);
    if (has(d, PT_EV_FLEXION) && neck_flexion <= -5 * PT_DEG && station >= 2) happen(d, PT_EV_EXTENSION);
    /* born: the whole head, its highest point included, is below the outlet */
    if (head_support(m, d, ptu_v3(0, 1, 0)).y < m->outlet_y && !has(d, PT_EV_HEAD_BORN)) {
        happen(d, PT_EV_HEAD_BORN);
        tr[TR_ROT_BORN] = rot;
        tr[TR_TRUNK_Y_BORN] = tc[1];
        tr[TR_TWIST_BORN] = neck_angle(m, d, 1) / PT_DEG;
    }
    /* After an internal rotation (1.2.5): restitution turns the born head back into line with
     * its shoulders, undoing 15 degrees of the twist the rotation put into the neck; external
     * rotation turns the shoulders into the outlet's front-to-back diameter (within 20 degrees
     * of it), and the head 15 degrees on with them. A head born with no twist in its neck has
     * nothing to restitute, and one that turns on with shoulders that stay across the pelvis is
     * not turning externally. */
    if (has(d, PT_EV_HEAD_BORN) && has(d, PT_EV_INTERNAL_ROTATION)) {
        if (fabs(tr[TR_TWIST_BORN]) - fabs(neck_angle(m, d, 1) / PT_DEG) >= 15) happen(d, PT_EV_RESTITUTION);
        if (shoulders_off_ap(m, d) <= 20 && fabs(rot - tr[TR_ROT_BORN]) >= 15) happen(d, PT_EV_EXTERNAL_ROTATION);
    }
    /* delivered: the trunk past the outlet after the head. A trunk whose centre was past it
     * already when the head was born went round the outside of the pelvis (behind the sacrum,
     * where no uterus holds it) and dragged the head out: that is no delivery. */
    if (has(d, PT_EV_HEAD_BORN) && tr[TR_TRUNK_Y_BORN] >= m->outlet_y && tc[1] < m->outlet_y)
        happen(d, PT_EV_EXPULSION);

    /* arrest: no 2 mm of descent for stall_s, before delivery */
    if (lead.y <= tr[TR_PROGRESS_Y] - 0.002) {
        tr[TR_PROGRESS_Y] = lead.y;
        tr[TR_PROGRESS_T] = d->time;
    } else if (!has(d, PT_EV_EXPULSION) && !has(d, PT_EV_ARREST) &&
               d->time - tr[TR_PROGRESS_T] >= P(m, d, PT_LP_STALL)) {
        happen(d, PT_EV_ARREST);
        tr[TR_ARREST] = arrest_cause(m, d, rot, station);
    }
}
