/* Convex against triangle mesh. Triangles are one-sided: a triangle whose plane has the convex's
 * centre behind it does not touch it, so a thin wall cannot push a body through itself. */
#include "contact_narrow.h"

#include <string.h>

/* A triangle for libccd, with the interior point that MPR casts its ray from. */
typedef struct { pt_vec3 v[3], center; } tri_obj;

static void tri_support(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *out)
{
    const tri_obj *t = obj;
    pt_vec3 d = {dir->v[0], dir->v[1], dir->v[2]};
    int best = 0;
    double bd = ptu_v3_dot(t->v[0], d);
    for (int i = 1; i < 3; i++) {
        double x = ptu_v3_dot(t->v[i], d);
        if (x > bd) bd = x, best = i;
    }
    ccdVec3Set(out, t->v[best].x, t->v[best].y, t->v[best].z);
}

static void tri_center(const void *obj, ccd_vec3_t *out)
{
    const tri_obj *t = obj;
    ccdVec3Set(out, t->center.x, t->center.y, t->center.z);
}

/* Barycentric inside test of a point already in the triangle's plane, with a relative margin. */
static int inside_triangle(pt_vec3 p, const tri_obj *t, pt_vec3 n)
{
    for (int k = 0; k < 3; k++) {
        pt_vec3 e = ptu_v3_sub(t->v[(k + 1) % 3], t->v[k]);
        if (ptu_v3_dot(ptu_v3_cross(e, ptu_v3_sub(p, t->v[k])), n) < -1e-12 * ptu_v3_dot(e, e)) return 0;
    }
    return 1;
}

/* Distance from p (inside a box) along -n to the box surface; box given by its pose. */
static double box_exit(const pt_convex_pose *c, pt_vec3 p, pt_vec3 n, int *inside)
{
    pt_vec3 l = ptu_q_unrotate(c->quat, ptu_v3_sub(p, c->pos));
    pt_vec3 d = ptu_q_unrotate(c->quat, ptu_v3_neg(n));
    const double *h = c->shape->size;
    double lv[3] = {l.x, l.y, l.z}, dv[3] = {d.x, d.y, d.z}, t = INFINITY;
    *inside = 1;
    for (int k = 0; k < 3; k++) {
        if (fabs(lv[k]) > h[k]) *inside = 0;
        if (dv[k] > 1e-15) t = fmin(t, (h[k] - lv[k]) / dv[k]);
        else if (dv[k] < -1e-15) t = fmin(t, (-h[k] - lv[k]) / dv[k]);
    }
    return t;
}

/* depth and pos are those of the grown shape; the contact reports the true depth and the point
 * midway between the true surfaces. */
static int push(pt_contact_raw *out, int *n, int cap, int *trunc, double margin, pt_vec3 pos, pt_vec3 nrm, double depth,
                int tri, int feature, int active, pt_vec3 face)
{
    if (*n >= cap) {
        *trunc = 1;
        return 0;
    }
    out[(*n)++] = (pt_contact_raw){ptu_v3_madd(pos, nrm, 0.5 * margin), nrm, depth - margin, tri, feature, depth,
                                   active, face};
    return 1;
}

/* Corner contacts over a face: corners (for a capsule, the lowest points of its end spheres)
 * below the plane inside the triangle, and for a box the triangle's vertices inside it. Returns
 * how many were added. */
static int corner_contacts(const pt_convex_pose *c, const tri_obj *t, pt_vec3 n, int tri, pt_contact_raw *out, int *nout,
                           int cap, int *trunc)
{
    int added = 0;
    int nc = ptu_convex_ncorner(c->shape);
    double rad = ptu_convex_corner_radius(c->shape);
    for (int i = 0; i < nc; i++) {
        pt_vec3 v = ptu_v3_add(c->pos, ptu_q_rotate(c->quat, ptu_convex_corner(c->shape, i)));
        v = ptu_v3_madd(v, n, -rad - c->margin);
        double d = ptu_v3_dot(n, ptu_v3_sub(t->v[0], v));
        if (!(d > 0) || !inside_triangle(ptu_v3_madd(v, n, d), t, n)) continue;
        added += push(out, nout, cap, trunc, c->margin, ptu_v3_madd(v, n, 0.5 * d), n, d, tri, PT_FEATURE_FACE, 1, n);
    }
    if (c->shape->type == PTT_CONVEX_BOX)
        for (int k = 0; k < 3; k++) {
            int in;
            double d = box_exit(c, ptu_v3_madd(t->v[k], n, c->margin), n, &in);
            if (!in || !(d > 0)) continue;
            added += push(out, nout, cap, trunc, c->margin, ptu_v3_madd(t->v[k], n, -0.5 * d), n, d, tri, PT_FEATURE_VERT0 + k, 1, n);
        }
    return added;
}

int ptu_collide_convex_mesh(const pt_convex_pose *c, const pt_trimesh *m, const pt_bvh *b, int *cand, int cand_cap,
                            pt_contact_raw *out, int cap, int *truncated)
{
    double lo[3], hi[3];
    int trunc = 0, nout = 0;
    ptu_convex_aabb(c, lo, hi);
    double o[3] = {c->pos.x, c->pos.y, c->pos.z};
    int ncand = ptu_bvh_query_bounded(b, m, lo, hi, o, ptu_convex_bound_radius(c->shape) + c->margin, cand, cand_cap);
    if (ncand > cand_cap) trunc = 1, ncand = cand_cap;
    ccd_t ccd;
    CCD_INIT(&ccd);
    ccd.support1 = tri_support;
    ccd.center1 = tri_center;
    ccd.support2 = ptu_convex_ccd_support;
    ccd.center2 = ptu_convex_ccd_center;
    ccd.max_iterations = 100;
    /* Depths of interest are fractions of a millimetre; libccd's default tolerance is 0.1 mm. */
    ccd.mpr_tolerance = 1e-7;
    ccd_vec3_t center;
    ptu_convex_ccd_center(c, &center);
    pt_vec3 cc = {center.v[0], center.v[1], center.v[2]};
    int corners = ptu_convex_ncorner(c->shape) > 0;
    for (int i = 0; i < ncand; i++) {
        int ti = cand[i];
        const int *vi = m->tri + 3 * ti;
        tri_obj t;
        for (int k = 0; k < 3; k++) t.v[k] = ptu_v3_load(m->vert + 3 * vi[k]);
        pt_vec3 nf = ptu_v3_load(m->tri_normal + 3 * ti);
        if (ptu_v3_dot(nf, ptu_v3_sub(cc, t.v[0])) <= 0) continue;
        /* Cheap rejections before MPR: the body wholly in front of the plane, or clear of the
         * triangle by the shape's own test. */
        pt_vec3 s = ptu_convex_support(c, ptu_v3_neg(nf));
        double df = ptu_v3_dot(nf, ptu_v3_sub(t.v[0], s));
        if (df <= 0) continue;
        if (ptu_convex_misses_triangle(c, t.v[0], t.v[1], t.v[2])) continue;
        if (corners && corner_contacts(c, &t, nf, ti, out, &nout, cap, &trunc) > 0) continue;
        /* The deepest point below the plane lies over the triangle: a face contact, exact. */
        if (inside_triangle(ptu_v3_madd(s, nf, df), &t, nf)) {
            push(out, &nout, cap, &trunc, c->margin, ptu_v3_madd(s, nf, 0.5 * df), nf, df, ti, PT_FEATURE_FACE, 1, nf);
            continue;
        }
        /* Beside it, MPR decides. Casting its ray from the triangle's point nearest the body's
         * centre makes it find the true edge or vertex normal. */
        int fc;
        t.center = ptu_closest_on_triangle(cc, t.v[0], t.v[1], t.v[2], &fc);
        ccd_real_t depth;
        ccd_vec3_t dir, pos;
        if (ccdMPRPenetration(&t, c, &ccd, &depth, &dir, &pos) != 0) continue;
        pt_vec3 nm = ptu_v3_normalize(ptu_v3(dir.v[0], dir.v[1], dir.v[2]));
        if (!(depth > 0) || ptu_v3_dot(nm, nf) <= 0) continue;
        /* The deepest point lies beside the triangle: the contact is on the edge or vertex
         * nearest to it. */
        int f;
        ptu_closest_on_triangle(s, t.v[0], t.v[1], t.v[2], &f);
        int active;
        if (f == PT_FEATURE_FACE) active = 1;
        else if (f < PT_FEATURE_VERT0) active = m->edge_flags[3 * ti + f - PT_FEATURE_EDGE0] & PT_EDGE_ACTIVE;
        else {
            /* A vertex is as sharp as the sharper of this triangle's two edges that meet there. */
            int v = f - PT_FEATURE_VERT0;
            active = (m->edge_flags[3 * ti + v] | m->edge_flags[3 * ti + (v + 2) % 3]) & PT_EDGE_ACTIVE;
        }
        push(out, &nout, cap, &trunc, c->margin, ptu_v3(pos.v[0], pos.v[1], pos.v[2]), nm, depth, ti, f, active != 0, nf);
    }
    if (truncated) *truncated = trunc;
    return nout;
}
