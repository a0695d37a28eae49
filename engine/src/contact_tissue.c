/* Projection contact of tissue nodes against a rigid body. */
#include "contact_tissue.h"

typedef struct { pt_vec3 p; } point_obj;

static void point_support(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *out)
{
    (void)dir;
    const point_obj *o = obj;
    ccdVec3Set(out, o->p.x, o->p.y, o->p.z);
}

static void point_center(const void *obj, ccd_vec3_t *out)
{
    const point_obj *o = obj;
    ccdVec3Set(out, o->p.x, o->p.y, o->p.z);
}

/* Outward unit normal and depth (m) of a point inside the body; 0 when it is outside. */
/* reach: no point inside the mesh lies farther from its surface (half the smallest extent of its
 * box: along that axis one of the two directions leaves the mesh within it). */
static int inside(const pt_tissue_body *b, const ccd_t *ccd, const pt_convex_pose *cp, const double lo[3],
                  const double hi[3], double reach, pt_vec3 x, pt_vec3 *n, double *depth)
{
    for (int k = 0; k < 3; k++) {
        double v = k == 0 ? x.x : k == 1 ? x.y : x.z;
        if (v < lo[k] || v > hi[k]) return 0;
    }
    if (b->convex) {
        int exact = ptu_convex_depth(cp, x, n, depth);
        if (exact >= 0) return exact;
        if (!ptu_convex_may_contain(cp, x)) return 0;
        point_obj o = {x};
        ccd_real_t dep;
        ccd_vec3_t dir, pos;
        if (ccdMPRPenetration(cp, &o, ccd, &dep, &dir, &pos) != 0 || !(dep > 0)) return 0;
        *n = ptu_v3_normalize(ptu_v3(dir.v[0], dir.v[1], dir.v[2]));
        *depth = dep;
        return 1;
    }
    /* The mesh in its own frame: closest point, and the side from its feature's pseudonormal. */
    pt_vec3 l = ptu_q_unrotate(b->quat, ptu_v3_sub(x, b->pos));
    double q[3] = {l.x, l.y, l.z};
    if (b->sdf && ptu_sdf_lower_bound(b->sdf, q) > 0) return 0;
    pt_closest c;
    if (ptu_bvh_closest(b->bvh, b->mesh, q, reach, &c) < 0) return 0;
    pt_vec3 cl = ptu_v3_load(c.point), nn = ptu_v3_load(c.normal);
    if (ptu_v3_dot(ptu_v3_sub(l, cl), nn) >= 0 || !(c.dist > 0)) return 0;
    *n = ptu_q_rotate(b->quat, ptu_v3_normalize(ptu_v3_sub(cl, l)));
    *depth = c.dist;
    return 1;
}

int ptu_tissue_project(const pt_tissue_contact_params *p, const pt_tissue_body *b, int nnode, double *x,
                       const double *x_prev, const double *mass, const unsigned char *fixed, double dt,
                       pt_wrench *on_body)
{
    ccd_t ccd;
    CCD_INIT(&ccd);
    ccd.support1 = ptu_convex_ccd_support;
    ccd.center1 = ptu_convex_ccd_center;
    ccd.support2 = point_support;
    ccd.center2 = point_center;
    ccd.max_iterations = 100;
    ccd.mpr_tolerance = 1e-7;
    pt_convex_pose cp = {b->convex, b->pos, b->quat, 0};
    double lo[3], hi[3], reach = 0;
    if (b->convex) {
        ptu_convex_aabb(&cp, lo, hi);
    } else {
        /* World box of the mesh's root box: its eight corners placed by the pose. */
        const pt_bvh_node *r = &b->bvh->node[0];
        reach = 0.5 * fmin(r->hi[0] - r->lo[0], fmin(r->hi[1] - r->lo[1], r->hi[2] - r->lo[2])) * (1 + 1e-9);
        for (int k = 0; k < 3; k++) lo[k] = INFINITY, hi[k] = -INFINITY;
        for (int c = 0; c < 8; c++) {
            pt_vec3 v = ptu_v3(c & 1 ? r->hi[0] : r->lo[0], c & 2 ? r->hi[1] : r->lo[1], c & 4 ? r->hi[2] : r->lo[2]);
            pt_vec3 w = ptu_v3_add(b->pos, ptu_q_rotate(b->quat, v));
            double wv[3] = {w.x, w.y, w.z};
            for (int k = 0; k < 3; k++) lo[k] = fmin(lo[k], wv[k]), hi[k] = fmax(hi[k], wv[k]);
        }
    }
    const pt_contact_body *mb = &b->motion;
    int count = 0;
    double inv_dt2 = 1.0 / (dt * dt);
    for (int i = 0; i < nnode; i++) {
        if (fixed && fixed[i]) continue;
        pt_vec3 xi = ptu_v3_load(x + 3 * i), n;
        double depth;
        if (!inside(b, &ccd, &cp, lo, hi, reach, xi, &n, &depth)) continue;
        pt_vec3 xs = ptu_v3_madd(xi, n, depth);
        /* Slip over the surface during the step, relative to the surface's own motion. */
        pt_vec3 surf = ptu_v3_add(mb->vel, ptu_v3_cross(mb->angvel, ptu_v3_sub(xs, mb->pos)));
        pt_vec3 rel = ptu_v3_sub(ptu_v3_sub(xs, ptu_v3_load(x_prev + 3 * i)), ptu_v3_scale(surf, dt));
        pt_vec3 slip = ptu_v3_madd(rel, n, -ptu_v3_dot(rel, n));
        double s = ptu_v3_norm(slip), limit = p->friction * depth;
        pt_vec3 xf = s <= limit ? ptu_v3_sub(xs, slip) : ptu_v3_madd(xs, slip, -limit / s);
        ptu_v3_store(x + 3 * i, xf);
        /* The node was pushed by m dx / dt^2; the body feels the opposite. */
        pt_vec3 f = ptu_v3_scale(ptu_v3_sub(xf, xi), -mass[i] * inv_dt2);
        on_body->force = ptu_v3_add(on_body->force, f);
        on_body->torque = ptu_v3_add(on_body->torque, ptu_v3_cross(ptu_v3_sub(xs, mb->pos), f));
        count++;
    }
    return count;
}
