/* Procedural bony pelvis. Coordinates are laid out in the pelvis frame (cm, origin at the middle
 * of the conjugate, +y the inlet axis) and turned into the standing frame at the end.
 * - Sacrum: a tapered, boxy tube whose front midline is a cubic curve from the promontory to the
 *   sacrococcygeal joint, hollowed to the requested depth; coccyx: a small tube beyond a 2 mm gap,
 *   turned so that its tip lies at the outlet AP diameter from the symphysis.
 * - Each hip bone: one closed tube around the inner ring of the bone (symphysis, ischiopubic
 *   ramus, tuberosity, ischium, spine, sciatic notch, sacroiliac joint 2 mm from the sacrum,
 *   linea terminalis, pecten pubis), its section flaring into the iliac wing along the brim.
 *   Each control point of the path is the innermost point of its section, so the landmarks the
 *   pelvimetry finds sit on the requested diameters. */
#include "anatomy_pelvis_gen.h"
#include "fail.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "anatomy_mesh.h"
#include "partus/error.h"

#define CM 0.01
#define GAP 0.2    /* cm between sacrum and coccyx */
#define SI_GAP 0.35 /* cm between sacrum and ilium, nominal: the swept section leans into it */

static pt_vec3 v3(double x, double y, double z) { return ptu_v3(x, y, z); }
static pt_vec3 unit(double x, double y, double z) { return ptu_v3_normalize(ptu_v3(x, y, z)); }

/* The sacrum's front midline: cubic Bezier from the promontory p0 to the joint p3, leaving p0
 * downwards (in standing, down and back: the promontory juts forward) and reaching p3 curled
 * forwards; handle length h sets the depth of the hollow. */
typedef struct { pt_vec3 p[4]; } bezier;

static pt_vec3 bez_at(const bezier *b, double u)
{
    double v = 1 - u;
    pt_vec3 r = ptu_v3_scale(b->p[0], v * v * v);
    r = ptu_v3_madd(r, b->p[1], 3 * v * v * u);
    r = ptu_v3_madd(r, b->p[2], 3 * v * u * u);
    return ptu_v3_madd(r, b->p[3], u * u * u);
}

static pt_vec3 bez_tangent(const bezier *b, double u)
{
    double v = 1 - u;
    pt_vec3 r = ptu_v3_scale(ptu_v3_sub(b->p[1], b->p[0]), 3 * v * v);
    r = ptu_v3_madd(r, ptu_v3_sub(b->p[2], b->p[1]), 6 * v * u);
    return ptu_v3_normalize(ptu_v3_madd(r, ptu_v3_sub(b->p[3], b->p[2]), 3 * u * u));
}

static const pt_vec3 T0 = {0, -0.9119, 0.4104}; /* unit (0, -1, 0.45) */
static const pt_vec3 T1 = {0, -0.4104, 0.9119}; /* unit (0, -0.45, 1) */

static bezier sacral_curve(pt_vec3 p0, pt_vec3 p3, double h)
{
    return (bezier){{p0, ptu_v3_madd(p0, T0, h), ptu_v3_madd(p3, T1, -h), p3}};
}

/* Depth of the hollow: furthest point behind the chord over its middle 70%. */
static double curve_depth(const bezier *b)
{
    pt_vec3 u = ptu_v3_normalize(ptu_v3_sub(b->p[3], b->p[0]));
    pt_vec3 ant = ptu_v3_normalize(ptu_v3_madd(v3(0, 0, 1), u, -u.z));
    double len = ptu_v3_norm(ptu_v3_sub(b->p[3], b->p[0])), d = -INFINITY;
    for (int i = 0; i <= 400; i++) {
        pt_vec3 q = ptu_v3_sub(bez_at(b, i / 400.0), b->p[0]);
        double s = ptu_v3_dot(q, u) / len;
        if (s >= 0.15 && s <= 0.85) d = fmax(d, -ptu_v3_dot(q, ant));
    }
    return d;
}

/* Front normal (towards the canal) of the sacral curve, in the sagittal plane. */
static pt_vec3 front_normal(pt_vec3 t)
{
    pt_vec3 n = ptu_v3_normalize(v3(0, -t.z, t.y));
    return n.z > 0 ? n : ptu_v3_neg(n);
}

typedef struct {
    double c, k, kw; /* half conjugate (cm), sagittal and transverse scales */
    bezier sac;
    double half_width[2], thick[2]; /* sacrum at base and apex (cm) */
} layout;

static double lerp(double a, double b, double s) { return a + (b - a) * s; }

/* A point on the sacrum's lateral face at curve parameter s, a third of the way back from its
 * front (where the boxy section is still full width), plus the joint gap. */
static pt_vec3 sacral_face(const layout *L, double s)
{
    pt_vec3 p = bez_at(&L->sac, s), n = front_normal(bez_tangent(&L->sac, s));
    p = ptu_v3_madd(p, n, -0.3 * lerp(L->thick[0], L->thick[1], s));
    p.x = lerp(L->half_width[0], L->half_width[1], s) + SI_GAP;
    return p;
}

static int build_sacrum(const layout *L, anat_builder *b)
{
    enum { N = 9 };
    anat_section cs[N];
    for (int i = 0; i < N; i++) {
        double s = (double)i / (N - 1);
        pt_vec3 n = front_normal(bez_tangent(&L->sac, s));
        cs[i] = (anat_section){bez_at(&L->sac, s), n, ptu_v3_neg(n), 0.5 * lerp(L->thick[0], L->thick[1], s),
                               lerp(L->half_width[0], L->half_width[1], s)};
    }
    return anat_sweep(b, cs, N, 0, 40, 24, 0.5);
}

/* Coccyx from beyond the joint gap to a tip at distance outlet_ap from the symphysis. */
static int build_coccyx(const layout *L, pt_vec3 symph_bottom, double outlet_ap, anat_builder *b, char *err, size_t errsz)
{
    pt_vec3 t1 = bez_tangent(&L->sac, 1);
    pt_vec3 c0 = ptu_v3_madd(L->sac.p[3], t1, GAP);
    pt_vec3 w = ptu_v3_sub(c0, symph_bottom);
    double R = hypot(w.y, w.z), alpha = atan2(w.y, w.z), phi_t = atan2(t1.y, t1.z);
    double len = 3.6 * L->k, q = 0;
    /* Tip on the circle of radius len about c0, in the sagittal plane: w . u(phi) = q. */
    for (; len <= 6.0 * L->k; len += 0.1 * L->k) {
        q = (outlet_ap * outlet_ap - R * R - len * len) / (2 * len);
        if (fabs(q) <= R) break;
    }
    if (len > 6.0 * L->k)
        return ptu_fail(err, errsz, PT_ERANGE, "pelvis: outlet AP %.1f cm cannot be reached from a sacrum this shape", outlet_ap);
    double d = acos(q / R), best = 0, bestd = INFINITY;
    for (int s = -1; s <= 1; s += 2) {
        double phi = alpha + s * d, diff = remainder(phi - phi_t, 2 * PT_PI);
        if (fabs(diff) < bestd) bestd = fabs(diff), best = phi;
    }
    pt_vec3 tip = ptu_v3_madd(c0, v3(0, sin(best), cos(best)), len);
    enum { N = 4 };
    anat_section cs[N];
    for (int i = 0; i < N; i++) {
        double s = (double)i / (N - 1);
        /* A slight forward bow: the end tangent of the sacrum blended into the chord. */
        pt_vec3 p = ptu_v3_add(ptu_v3_scale(c0, 1 - s), ptu_v3_scale(tip, s));
        p = ptu_v3_madd(p, ptu_v3_normalize(ptu_v3_sub(ptu_v3_madd(c0, t1, len * s), p)), 0.15 * len * s * (1 - s));
        pt_vec3 t = ptu_v3_normalize(ptu_v3_sub(tip, c0)), n = front_normal(t);
        cs[i] = (anat_section){p, n, ptu_v3_neg(n), lerp(0.55, 0.25, s), lerp(1.1, 0.35, s)};
    }
    return anat_sweep(b, cs, N, 0, 12, 12, 0.7);
}

/* The left hip bone's ring; the right one is its mirror image. */
static int build_hip(const layout *L, const pt_pelvimetry *g, double side, anat_builder *b, pt_vec3 *symph_bottom)
{
    double c = L->c, k = L->k;
    double T = 100 * g->inlet_transverse_m, IS = 100 * g->interspinous_m, IT = 100 * g->intertuberous_m;
    double xm = 0.45 + 0.6; /* the symphyseal faces about 4 mm either side of the midline */
    pt_vec3 dsym = unit(0, -0.64, 0.77), post = unit(0, -0.77, -0.64), ant = ptu_v3_neg(post);
    pt_vec3 ps = v3(xm, 0, c), sb = ptu_v3_madd(ps, dsym, 3.0 * k);
    pt_vec3 e = unit(0, -0.98, -0.19);
    double h = 0.5 * IT / tan(0.5 * g->subpubic_angle_rad);
    pt_vec3 tub = ptu_v3_madd(sb, e, h);
    tub.x = 0.5 * IT;
    pt_vec3 ramus = ptu_v3_scale(ptu_v3_add(sb, tub), 0.5);
    pt_vec3 spine = v3(0.5 * IS, -6.5 * k, 0.8 * k);
    pt_vec3 isch = ptu_v3_scale(ptu_v3_add(tub, spine), 0.5);
    isch.x = 0.5 * fmax(IT, IS) + 0.7;
    pt_vec3 si_mid = sacral_face(L, 0.3), si_top = sacral_face(L, 0.18);
    /* The greater sciatic notch: lateral of the spine at first, then below the joint, so that the
     * ring rises straight into it. */
    pt_vec3 notch_a = v3(0.5 * IS + 1.0, -6.4 * k, -3.2 * k);
    pt_vec3 notch = v3(si_mid.x + 0.2, -5.6 * k, si_mid.z + 0.5);
    double zt = -c + PT_INLET_TRANSVERSE_FRACTION * 2 * c;
    pt_vec3 brim_l = v3(0.5 * T, -100 * PT_INLET_TRANSVERSE_BELOW_M, zt);
    pt_vec3 brim_p = v3(0.5 * (si_top.x + 0.5 * T) + 0.3, -2.7, 0.5 * (si_top.z + zt));
    pt_vec3 brim_a = v3(0.88 * 0.5 * T, -2.8, zt + 0.45 * (c - zt));
    pt_vec3 pecten = v3(0.5 * 0.5 * T, -1.1 * k, zt + 0.82 * (c - zt));
    pt_vec3 tubercle = v3(2.6, -0.5 * k, c - 0.4);
    pt_vec3 med = v3(-1, 0, 0), lat = v3(1, 0, 0);
#define TOWARDS_CENTRE(p) ptu_v3_normalize(v3(-(p).x, 0, zt - (p).z))
    anat_section cs[] = {
        {ps, post, ant, 0.8, 0.6},
        {sb, post, ant, 0.9, 0.6},
        {ramus, med, lat, 0.7, 0.45},
        {tub, med, lat, 1.3, 1.0},
        {isch, med, lat, 1.0, 0.8},
        {spine, med, lat, 0.6, 0.45},
        {notch_a, med, lat, 0.8, 0.6},
        {notch, med, lat, 0.6, 0.6},
        {si_mid, med, unit(1, 0.3, 0), 0.7, 0.8},
        {si_top, med, unit(1, 0.5, 0), 1.0, 0.7},
        {brim_p, TOWARDS_CENTRE(brim_p), unit(0.9, 1, 0), 3.0, 0.65},
        {brim_l, med, unit(0.9, 1, 0), 4.2, 0.65},
        {brim_a, TOWARDS_CENTRE(brim_a), unit(0.8, 1, 0.2), 3.2, 0.65},
        {pecten, TOWARDS_CENTRE(pecten), unit(0.1, 1, 0.4), 1.0, 0.55},
        {tubercle, TOWARDS_CENTRE(tubercle), ant, 0.9, 0.6},
    };
#undef TOWARDS_CENTRE
    int n = (int)(sizeof cs / sizeof cs[0]);
    for (int i = 0; i < n; i++) {
        cs[i].p.x *= side;
        cs[i].din.x *= side;
        cs[i].m.x *= side;
    }
    *symph_bottom = sb;
    return anat_sweep(b, cs, n, 1, 150, 22, 1.0);
}

int anat_pelvis_build(const pt_pelvimetry *g, pt_pelvis *pv, char *err, size_t errsz)
{
    layout L;
    double C = 100 * g->conjugate_m;
    L.c = 0.5 * C;
    L.k = C / 11.5;
    L.kw = 100 * g->inlet_transverse_m / 13.0;
    L.half_width[0] = 5.0 * L.kw;
    L.half_width[1] = 1.3 * L.kw;
    L.thick[0] = 4.6 * L.k;
    L.thick[1] = 1.2 * L.k;
    pt_vec3 prom = v3(0, 0, -L.c), joint = ptu_v3_add(prom, v3(0, -10.4 * L.k, 2.5 * L.k));
    /* Handle length for the requested hollow, by bisection (the depth grows with it). */
    double lo = 0.3 * L.k, hi = 9.0 * L.k, want = 100 * g->sacral_depth_m;
    bezier blo = sacral_curve(prom, joint, lo), bhi = sacral_curve(prom, joint, hi);
    if (want < curve_depth(&blo) || want > curve_depth(&bhi))
        return ptu_fail(err, errsz, PT_ERANGE, "pelvis: sacral depth %.1f cm is outside what this sacrum reaches (%.1f-%.1f cm)", want,
                    curve_depth(&blo), curve_depth(&bhi));
    for (int it = 0; it < 60; it++) {
        double mid = 0.5 * (lo + hi);
        bezier bm = sacral_curve(prom, joint, mid);
        if (curve_depth(&bm) < want) lo = mid;
        else hi = mid;
    }
    L.sac = sacral_curve(prom, joint, 0.5 * (lo + hi));

    anat_builder bones[PTT_PELVIS_NBONE] = {{0}};
    pt_vec3 sb;
    int rc = 0;
    if (build_hip(&L, g, 1, &bones[PTT_HIP_LEFT], &sb) < 0 || build_hip(&L, g, -1, &bones[PTT_HIP_RIGHT], &sb) < 0 ||
        build_sacrum(&L, &bones[PTT_SACRUM]) < 0)
        rc = ptu_fail(err, errsz, PT_ENOMEM, "pelvis: out of memory");
    if (!rc) rc = build_coccyx(&L, sb, 100 * g->outlet_ap_m, &bones[PTT_COCCYX], err, errsz);
    /* cm in the pelvis frame -> m in the standing frame. */
    double th = PELVIS_GEN_INCLINATION_DEG * PT_DEG, ct = cos(th), st = sin(th);
    for (int bi = 0; bi < PTT_PELVIS_NBONE; bi++) {
        anat_builder *bb = &bones[bi];
        for (int i = 0; i < bb->nv && !rc; i++) {
            double *v = bb->v + 3 * i, y = v[1], z = v[2];
            v[0] *= CM;
            v[1] = CM * (ct * y - st * z);
            v[2] = CM * (st * y + ct * z);
        }
        if (!rc) rc = anat_finish(bb, pv->bone[bi], err, errsz);
        else anat_builder_free(bb);
    }
    return rc;
}
