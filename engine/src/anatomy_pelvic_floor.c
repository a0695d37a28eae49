/* The levator ani as one sheet: a strip whose first grid parameter runs along the attachment rim
 * from the right pubic bone back to the coccyx and forward to the left pubic bone, and whose
 * second runs from that rim in to the edge of the urogenital hiatus. Both ends of the strip lie
 * on the back of the pubic bone, so the hiatus is closed in front by the symphysis. The rim is a
 * curve from the coccyx to the ischial spine and along the pelvic sidewall at the level of the
 * arcus tendineus (a line from the pubis to the spine bowed out towards the wall), moved sideways
 * onto the wall wherever a ray from the midline finds bone near it; where the wall has a hole
 * (the obturator region of the procedural pelvis) the rim spans it and is free. The hiatus is a
 * rounded slit in the plane through the back of the pubis and a point 5.5 cm along the
 * pubococcygeal line (lower symphysis to coccyx tip) and 1.5 cm below it, the usual H and M lines
 * of pelvic-floor imaging at rest. Where a ledge of bone reaches into the sheet as laid out, the
 * sheet is moved off it along its normal. */
#include "anatomy_tissue_kinds.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "anatomy_mesh.h"
#include "fail.h"
#include "partus/error.h"

#define NDENSE 512
#define HIATUS_PCL_M 0.055      /* along the pubococcygeal line from the lower symphysis */
#define HIATUS_BELOW_M 0.015    /* below that line */
#define HIATUS_HALF_WIDTH_M 0.019
#define HIATUS_CORNER_M 0.015   /* half-width where the hiatus meets the pubis */
#define PUBIC_RIM_M 0.027       /* lateral end of the pubic origin */
#define PUBIC_LEVEL 0.3         /* of the way down the symphysis, top to bottom */
#define WALL_BOW_M 0.015        /* sidewall bowed out from the pubis-spine line */
#define WALL_REACH_M 0.012      /* a wall further than this from the bowed line is a hole */
#define THICK_M 0.009
#define THIN_M 0.003            /* at the attachments */
#define ATTACH_GAP_M 0.003      /* rim centre off the bone */
#define CLEAR_M 0.001           /* nodes off the bone, at least */
#define PUBIC_GAP_M 0.004       /* the pubic origin off the bone, along the rays that found it */

typedef struct {
    const anat_bones *b;
    /* [0] right (-x), [1] left: the rim, the hiatus edge (coccyx or hiatus apex to the pubis, by
     * arc length) and the pubic origin (from the rim's end to the hiatus corner) */
    pt_vec3 rim[2][NDENSE + 1], hia[2][NDENSE + 1], pub[2][NDENSE + 1];
} floor_geom;

static double smooth01(double x)
{
    x = fmin(1, fmax(0, x));
    return x * x * (3 - 2 * x);
}

static pt_vec3 lerp3(pt_vec3 a, pt_vec3 b, double t) { return ptu_v3_add(ptu_v3_scale(a, 1 - t), ptu_v3_scale(b, t)); }

static pt_vec3 snap(const anat_bones *b, pt_vec3 p) { return anat_snap_to_bone(b, p, ATTACH_GAP_M, 0.004, 0.012); }

/* Resampled by arc length and smoothed (ends kept) into out[0..NDENSE]. */
static void finish_curve(pt_vec3 *dense, int n, pt_vec3 *out)
{
    anat_resample(dense, n, out, NDENSE);
    for (int it = 0; it < 8; it++) {
        pt_vec3 prev = out[0];
        for (int i = 1; i < NDENSE; i++) {
            pt_vec3 cur = out[i];
            out[i] = ptu_v3_add(ptu_v3_scale(cur, 0.5), ptu_v3_scale(ptu_v3_add(prev, out[i + 1]), 0.25));
            prev = cur;
        }
    }
}

/* The first bone hit from o along unit d; 0 or -1 for none. */
static int ray_to_bone(const pt_pelvis *pv, pt_vec3 o, pt_vec3 d, pt_vec3 *hit)
{
    double best = INFINITY, t;
    for (int k = 0; k < PTT_PELVIS_NBONE; k++)
        if (anat_ray_first(pv->bone[k], o, d, &t) == 0 && t < best) best = t;
    if (!isfinite(best)) return -1;
    *hit = ptu_v3_madd(o, d, best);
    return 0;
}

/* The pubic origin of one side: rays fanned in the transverse plane PUBIC_LEVEL of the way down
 * the symphysis, from 4 cm behind it, onto the back of the bone, from lateral offset
 * PUBIC_RIM_M in to HIATUS_CORNER_M. */
static int pubic_origin(const pt_pelvis *pv, double sg, pt_vec3 *out)
{
    const pt_pelvis_landmarks *l = &pv->lm;
    pt_vec3 p = lerp3(l->symph_top, l->symph_bottom, PUBIC_LEVEL), o = ptu_v3(0, p.y, p.z - 0.04);
    enum { NS = 720 };
    pt_vec3 hit[NS + 1], pts[NS + 1];
    double xs[NS + 1];
    for (int i = 0; i <= NS; i++) {
        double a = 0.5 * PT_PI * i / NS * 0.95;
        xs[i] = ray_to_bone(pv, o, ptu_v3(sg * sin(a), 0, cos(a)), &hit[i]) == 0 ? fabs(hit[i].x) : NAN;
    }
    /* Walk from the lateral end inwards over the hits that continue the bone surface. */
    int n = 0, i = NS;
    while (i >= 0 && !(xs[i] <= PUBIC_RIM_M)) i--;
    for (; i >= 0 && !(xs[i] < HIATUS_CORNER_M); i--) {
        if (isnan(xs[i]) || (n > 0 && ptu_v3_norm(ptu_v3_sub(hit[i], pts[n - 1])) > 0.004)) return -1;
        if (n == 0 || ptu_v3_norm(ptu_v3_sub(hit[i], pts[n - 1])) > 1e-4) pts[n++] = hit[i];
    }
    /* Off the bone back along the rays. */
    for (int j = 0; j < n; j++) {
        pt_vec3 d = ptu_v3_normalize(ptu_v3_sub(pts[j], o));
        pts[j] = ptu_v3_madd(pts[j], d, -PUBIC_GAP_M);
    }
    if (n < 8) return -1;
    finish_curve(pts, n, out);
    return 0;
}

/* Moves the sidewall part of the rim (p[0] at the spine .. p[n-1] at the pubis) sideways onto
 * the wall where a ray from the midline finds bone within WALL_REACH_M of it, by an offset
 * smoothed along the curve (so the rim stays smooth where the wall has holes). */
static void wall_offsets(const pt_pelvis *pv, double sg, pt_vec3 *p, int n)
{
    double *off = malloc(sizeof(double) * (size_t)n * 3), *tmp = off + n, *raw = off + 2 * n;
    if (!off) return;
    int last = -1;
    for (int i = 0; i < n; i++) {
        pt_vec3 h;
        raw[i] = NAN;
        if (i == 0 || i == n - 1) raw[i] = 0;
        else if (ray_to_bone(pv, ptu_v3(0, p[i].y, p[i].z), ptu_v3(sg, 0, 0), &h) == 0 &&
                 fabs(h.x) - ATTACH_GAP_M - fabs(p[i].x) < WALL_REACH_M)
            raw[i] = fabs(h.x) - ATTACH_GAP_M - fabs(p[i].x);
        off[i] = raw[i];
        if (isnan(off[i])) continue;
        for (int j = last + 1; j < i; j++) off[j] = off[last] + (off[i] - off[last]) * (j - last) / (i - last);
        last = i;
    }
    /* Three passes of a moving average 1.5 cm wide, ends held; never beyond the wall. */
    int half = (int)(0.0075 * (n - 1) / fmax(1e-3, ptu_v3_norm(ptu_v3_sub(p[n - 1], p[0]))));
    for (int pass = 0; pass < 3 && half > 0; pass++) {
        for (int i = 0; i < n; i++) {
            double sum = 0;
            int c = 0;
            for (int j = i - half; j <= i + half; j++)
                if (j >= 0 && j < n) sum += off[j], c++;
            tmp[i] = sum / c;
        }
        for (int i = 1; i < n - 1; i++) off[i] = fmin(tmp[i] * fmin(1, fmin(i, n - 1 - i) / (double)half), isnan(raw[i]) ? INFINITY : raw[i]);
    }
    for (int i = 1; i < n - 1; i++) p[i].x += sg * off[i];
    free(off);
}

/* The hiatus's front centre (between the corners of the pubic origins) and its posterior apex. */
static int hiatus_ends(const pt_pelvis *pv, floor_geom *g, pt_vec3 *front, pt_vec3 *post, char *err, size_t errsz)
{
    const pt_pelvis_landmarks *l = &pv->lm;
    for (int side = 0; side < 2; side++)
        if (pubic_origin(pv, side ? 1 : -1, g->pub[side]) < 0)
            return ptu_fail(err, errsz, PT_ERANGE, "pelvic floor: no continuous bone behind the %s pubis for the origin",
                            side ? "left" : "right");
    pt_vec3 pcl = ptu_v3_normalize(ptu_v3_sub(l->coccyx_tip, l->symph_bottom));
    pt_vec3 down = ptu_v3_normalize(ptu_v3_cross(pcl, ptu_v3(1, 0, 0)));
    if (down.y > 0) down = ptu_v3_neg(down);
    *post = ptu_v3_madd(ptu_v3_madd(l->symph_bottom, pcl, HIATUS_PCL_M), down, HIATUS_BELOW_M);
    post->x = 0;
    *front = ptu_v3_scale(ptu_v3_add(g->pub[0][NDENSE], g->pub[1][NDENSE]), 0.5);
    front->x = 0;
    return 0;
}

int pt_anatomy_hiatus(const pt_pelvis *pv, pt_vec3 *centre, pt_vec3 *axis, pt_vec3 *normal, char *err, size_t errsz)
{
    floor_geom *g = calloc(1, sizeof *g);
    if (!g) return ptu_fail(err, errsz, PT_ENOMEM, "pelvic floor: out of memory");
    pt_vec3 front, post;
    int rc = hiatus_ends(pv, g, &front, &post, err, errsz);
    free(g);
    if (rc) return rc;
    *centre = ptu_v3_scale(ptu_v3_add(front, post), 0.5);
    *axis = ptu_v3_normalize(ptu_v3_sub(post, front));
    *normal = ptu_v3_normalize(ptu_v3_cross(*axis, ptu_v3(1, 0, 0)));
    return 0;
}

static int build_curves(const pt_pelvis *pv, floor_geom *g, char *err, size_t errsz)
{
    const pt_pelvis_landmarks *l = &pv->lm;
    const anat_bones *b = g->b;
    pt_vec3 front, post;
    int rc = hiatus_ends(pv, g, &front, &post, err, errsz);
    if (rc) return rc;
    enum { NB = 200, NC = 300, ND = NB + NC };
    pt_vec3 *dense = malloc(sizeof(pt_vec3) * (ND + 1));
    if (!dense) return ptu_fail(err, errsz, PT_ENOMEM, "pelvic floor: out of memory");
    pt_vec3 ex = ptu_v3(1, 0, 0);
    pt_vec3 tip = snap(b, l->coccyx_tip);
    tip.x = 0;
    pt_vec3 eh = ptu_v3_sub(post, front);
    double len = ptu_v3_norm(eh), xw = 0.45 * len;
    eh = ptu_v3_scale(eh, 1 / len);
    pt_vec3 el = ptu_v3_normalize(ptu_v3_madd(ex, eh, -eh.x));
    for (int side = 0; side < 2; side++) {
        double sg = side ? 1 : -1;
        pt_vec3 spine = snap(b, side ? l->spine_l : l->spine_r), pubis = g->pub[side][0];
        int k = 0;
        for (int i = 0; i < NB; i++) dense[k++] = lerp3(tip, spine, (double)i / NB);
        for (int i = 0; i <= NC; i++) {
            double t = (double)i / NC;
            /* Bowed out most a third of the way along, arriving at the pubis without turning inwards. */
            double bow = WALL_BOW_M * 6.75 * t * (1 - t) * (1 - t);
            dense[k++] = ptu_v3_madd(lerp3(spine, pubis, t), ex, sg * bow);
        }
        wall_offsets(pv, sg, dense + NB, NC + 1);
        finish_curve(dense, ND + 1, g->rim[side]);
        /* The hiatus edge: a quarter ellipse round the back, then narrowing to the pubis. */
        enum { NP = 200, NF = 200 };
        k = 0;
        for (int i = 0; i < NP; i++) {
            double ph = 0.5 * PT_PI * i / NP;
            dense[k++] = ptu_v3_madd(ptu_v3_madd(front, eh, xw + (len - xw) * cos(ph)), el, sg * HIATUS_HALF_WIDTH_M * sin(ph));
        }
        double corner = fabs(g->pub[side][NDENSE].x);
        for (int i = 0; i <= NF; i++) {
            double x = xw * (1 - (double)i / NF);
            double w = corner + (HIATUS_HALF_WIDTH_M - corner) * sin(0.5 * PT_PI * x / xw);
            dense[k++] = ptu_v3_madd(ptu_v3_madd(front, eh, x), el, sg * w);
        }
        dense[k - 1] = g->pub[side][NDENSE];
        anat_resample(dense, k, g->hia[side], NDENSE);
    }
    free(dense);
    return 0;
}

static double thickness(double u, double v)
{
    return THIN_M + (THICK_M - THIN_M) * smooth01(v / 0.25) * smooth01((1 - fabs(2 * u - 1)) / 0.25);
}

/* The sheet's surface as laid out: between the rim and the hiatus edge, at strip parameter u and
 * rim-to-hiatus parameter v. */
static pt_vec3 laid_surface(const floor_geom *g, double u, double v)
{
    int side = u >= 0.5;
    double s = fabs(2 * u - 1);
    pt_vec3 r = anat_curve_at(g->rim[side], NDENSE, s), h = anat_curve_at(g->hia[side], NDENSE, s);
    pt_vec3 p = lerp3(r, h, v);
    /* Towards the pubic ends the sheet is laid onto the back of the bone. */
    double ramp = smooth01((s - 0.8) / 0.2);
    pt_vec3 e = anat_curve_at(g->pub[side], NDENSE, v);
    return ptu_v3_madd(p, ptu_v3_sub(e, lerp3(g->pub[side][0], g->pub[side][NDENSE], v)), ramp);
}

/* Its normal seen at the scale of a few centimetres (a wide difference quotient): a direction
 * that turns slowly, so the tall cells of a single-layer sheet do not shear over where the
 * surface bends. */
static pt_vec3 wide_normal(const floor_geom *g, double u, double v)
{
    const double du = 0.05, dv = 0.25;
    double u0 = fmax(0, u - du), u1 = fmin(1, u + du), v0 = fmax(0, v - dv), v1 = fmin(1, v + dv);
    pt_vec3 su = ptu_v3_sub(laid_surface(g, u1, v), laid_surface(g, u0, v));
    pt_vec3 sv = ptu_v3_sub(laid_surface(g, u, v1), laid_surface(g, u, v0));
    return ptu_v3_normalize(ptu_v3_cross(su, sv));
}

/* The mid-surface: the laid surface moved along that normal, away from any bone closer than half
 * the thickness and the clearance (a ledge of bone that the straight layout passes through). */
static pt_vec3 mid_surface(const floor_geom *g, double u, double v, pt_vec3 n)
{
    pt_vec3 p = laid_surface(g, u, v), c, bn;
    double r = 0.5 * thickness(u, v) + CLEAR_M;
    for (int it = 0; it < 8; it++) {
        double d = anat_bone_distance(g->b, p, r, &c, &bn);
        if (!(d < r)) break;
        double along = ptu_v3_dot(bn, n);
        double step = (r - d) / fmax(0.3, fabs(along));
        p = ptu_v3_madd(p, n, along < 0 ? -step : step);
    }
    return p;
}

/* Through the thickness the nodes are offset along the wide normal. */
static pt_vec3 floor_map(double u, double v, double w, void *user)
{
    const floor_geom *g = user;
    pt_vec3 n = wide_normal(g, u, v);
    return ptu_v3_madd(mid_surface(g, u, v, n), n, (w - 0.5) * thickness(u, v));
}

int anat_pelvic_floor(const pt_pelvis *pv, const anat_bones *b, int full, pt_tetmesh *mesh, int **cand, int *ncand,
                      char *err, size_t errsz)
{
    /* Full: 132 x 24 cells of six tetrahedra, one through the thickness, as the thesis's mesh
     * (18,788 elements on 6,577 nodes: about three elements per node, a single layer). */
    int nu = full ? 132 : 44, nv = full ? 24 : 8;
    floor_geom *g = calloc(1, sizeof *g);
    if (!g) return ptu_fail(err, errsz, PT_ENOMEM, "pelvic floor: out of memory");
    g->b = b;
    int rc = build_curves(pv, g, err, errsz);
    if (!rc) rc = anat_mapped_grid(mesh, nu, nv, 1, PTT_SPLIT6, 0, floor_map, g, err, errsz);
    free(g);
    if (rc) return rc;
    *cand = malloc(sizeof(int) * (size_t)(2 * (nu + 1) + 4 * (nv + 1)));
    if (!*cand) {
        pt_tetmesh_free(mesh);
        return ptu_fail(err, errsz, PT_ENOMEM, "pelvic floor: out of memory");
    }
    int n = 0;
    for (int k = 0; k <= 1; k++) {
        for (int i = 0; i <= nu; i++) (*cand)[n++] = anat_grid_node(nu, nv, 0, i, 0, k);
        for (int j = 1; j <= nv; j++) {
            (*cand)[n++] = anat_grid_node(nu, nv, 0, 0, j, k);
            (*cand)[n++] = anat_grid_node(nu, nv, 0, nu, j, k);
        }
    }
    *ncand = n;
    return 0;
}
