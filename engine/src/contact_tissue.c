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

/* The body's pose and bounds, computed once per projection and then only read, by every node.
 * reach: no point inside the mesh lies farther from its surface (half the smallest extent of its
 * box: along that axis one of the two directions leaves the mesh within it). */
typedef struct {
    ccd_t ccd;
    pt_convex_pose cp;
    double lo[3], hi[3], reach;
} body_query;

static void body_query_init(const pt_tissue_body *b, body_query *q)
{
    CCD_INIT(&q->ccd);
    q->ccd.support1 = ptu_convex_ccd_support;
    q->ccd.center1 = ptu_convex_ccd_center;
    q->ccd.support2 = point_support;
    q->ccd.center2 = point_center;
    q->ccd.max_iterations = 100;
    q->ccd.mpr_tolerance = 1e-7;
    q->cp = (pt_convex_pose){b->convex, b->pos, b->quat, 0};
    q->reach = 0;
    if (b->convex) {
        ptu_convex_aabb(&q->cp, q->lo, q->hi);
        return;
    }
    /* World box of the mesh's root box: its eight corners placed by the pose. */
    const pt_bvh_node *r = &b->bvh->node[0];
    q->reach = 0.5 * fmin(r->hi[0] - r->lo[0], fmin(r->hi[1] - r->lo[1], r->hi[2] - r->lo[2])) * (1 + 1e-9);
    for (int k = 0; k < 3; k++) q->lo[k] = INFINITY, q->hi[k] = -INFINITY;
    for (int c = 0; c < 8; c++) {
        pt_vec3 v = ptu_v3(c & 1 ? r->hi[0] : r->lo[0], c & 2 ? r->hi[1] : r->lo[1], c & 4 ? r->hi[2] : r->lo[2]);
        pt_vec3 w = ptu_v3_add(b->pos, ptu_q_rotate(b->quat, v));
        double wv[3] = {w.x, w.y, w.z};
        for (int k = 0; k < 3; k++) q->lo[k] = fmin(q->lo[k], wv[k]), q->hi[k] = fmax(q->hi[k], wv[k]);
    }
}

/* Node i's world position: x0 + u, or u alone when there is no reference (x0 NULL). */
static inline pt_vec3 node_at(const double *x0, const double *u, int i)
{
    pt_vec3 v = ptu_v3_load(u + 3 * i);
    return x0 ? ptu_v3_add(ptu_v3_load(x0 + 3 * i), v) : v;
}

/* Whether node i is free and within the body's world box: the cheap test most nodes fail. The
 * six comparisons are combined without branches, which the nodes' layout would mispredict. */
static inline int candidate(const body_query *q, const unsigned char *fixed, pt_vec3 v, int i)
{
    if (fixed && fixed[i]) return 0;
    int out = (v.x < q->lo[0]) | (v.x > q->hi[0]) | (v.y < q->lo[1]) | (v.y > q->hi[1]) | (v.z < q->lo[2]) |
              (v.z > q->hi[2]);
    return !out;
}

/* Outward unit normal and depth (m) of a point inside the body; 0 when it is outside. */
static int inside(const pt_tissue_body *b, const body_query *bq, pt_vec3 x, pt_vec3 *n, double *depth)
{
    if (b->convex) {
        int exact = ptu_convex_depth(&bq->cp, x, n, depth);
        if (exact >= 0) return exact;
        if (!ptu_convex_may_contain(&bq->cp, x)) return 0;
        point_obj o = {x};
        ccd_real_t dep;
        ccd_vec3_t dir, pos;
        if (ccdMPRPenetration(&bq->cp, &o, &bq->ccd, &dep, &dir, &pos) != 0 || !(dep > 0)) return 0;
        *n = ptu_v3_normalize(ptu_v3(dir.v[0], dir.v[1], dir.v[2]));
        *depth = dep;
        return 1;
    }
    /* The mesh in its own frame: closest point, and the side from its feature's pseudonormal. */
    pt_vec3 l = ptu_q_unrotate(b->quat, ptu_v3_sub(x, b->pos));
    double q[3] = {l.x, l.y, l.z};
    if (b->sdf && ptu_sdf_lower_bound(b->sdf, q) > 0) return 0;
    pt_closest c;
    if (ptu_bvh_closest(b->bvh, b->mesh, q, bq->reach, &c) < 0) return 0;
    pt_vec3 cl = ptu_v3_load(c.point), nn = ptu_v3_load(c.normal);
    if (ptu_v3_dot(ptu_v3_sub(l, cl), nn) >= 0 || !(c.dist > 0)) return 0;
    *n = ptu_q_rotate(b->quat, ptu_v3_normalize(ptu_v3_sub(cl, l)));
    *depth = c.dist;
    return 1;
}

/* Moves node i onto the body's surface when it lies inside, and puts its push on the body into
 * *r; returns whether it did. Writes node i's displacement and *r only. */
static int project_node(const pt_tissue_contact_params *p, const pt_tissue_body *b, const body_query *q,
                        const pt_tissue_nodes *t, int i, double dt, pt_wrench *r)
{
    const pt_contact_body *mb = &b->motion;
    pt_vec3 xi = node_at(t->x0, t->u, i), n;
    double depth;
    if (!candidate(q, t->fixed, xi, i) || !inside(b, q, xi, &n, &depth)) return 0;
    pt_vec3 xs = ptu_v3_madd(xi, n, depth);
    /* Slip over the surface during the step, relative to the surface's own motion. */
    pt_vec3 surf = ptu_v3_add(mb->vel, ptu_v3_cross(mb->angvel, ptu_v3_sub(xs, mb->pos)));
    pt_vec3 rel = ptu_v3_sub(ptu_v3_sub(xs, node_at(t->x0, t->u_prev, i)), ptu_v3_scale(surf, dt));
    pt_vec3 slip = ptu_v3_madd(rel, n, -ptu_v3_dot(rel, n));
    double s = ptu_v3_norm(slip), limit = p->friction * depth;
    pt_vec3 xf = s <= limit ? ptu_v3_sub(xs, slip) : ptu_v3_madd(xs, slip, -limit / s);
    ptu_v3_store(t->u + 3 * i, t->x0 ? ptu_v3_sub(xf, ptu_v3_load(t->x0 + 3 * i)) : xf);
    /* The node was pushed by m dx / dt^2; the body feels the opposite. */
    r->force = ptu_v3_scale(ptu_v3_sub(xf, xi), -t->mass[i] * (1.0 / (dt * dt)));
    r->torque = ptu_v3_cross(ptu_v3_sub(xs, mb->pos), r->force);
    return 1;
}

static void add_reaction(pt_wrench *w, const pt_wrench *r)
{
    w->force = ptu_v3_add(w->force, r->force);
    w->torque = ptu_v3_add(w->torque, r->torque);
}

int ptu_tissue_project(const pt_tissue_contact_params *p, const pt_tissue_body *b, int nnode, double *x,
                       const double *x_prev, const double *mass, const unsigned char *fixed, double dt,
                       pt_wrench *on_body)
{
    body_query q;
    body_query_init(b, &q);
    const pt_tissue_nodes t = {nnode, NULL, x, x_prev, mass, fixed};
    int count = 0;
    for (int i = 0; i < nnode; i++) {
        pt_wrench r;
        if (!project_node(p, b, &q, &t, i, dt, &r)) continue;
        add_reaction(on_body, &r);
        count++;
    }
    return count;
}

int ptu_tissue_project_nodes(const pt_tissue_contact_params *p, const pt_tissue_body *b, const pt_tissue_nodes *t,
                             double dt, const pt_tissue_project_work *work, pt_wrench *on_body)
{
    body_query q;
    body_query_init(b, &q);
    unsigned char *projected = work->projected;
    pt_wrench *reaction = work->reaction;
    /* Nodes inside the body, the costly ones, lie together: small chunks spread them. */
#pragma omp parallel for schedule(dynamic, 64) if (t->nnode >= PT_TISSUE_PROJECT_PARALLEL_MIN_NODES)
    for (int i = 0; i < t->nnode; i++) projected[i] = project_node(p, b, &q, t, i, dt, &reaction[i]);
    /* Summed in node order, as ptu_tissue_project does, whatever thread moved each node. */
    int count = 0;
    for (int i = 0; i < t->nnode; i++) {
        if (!projected[i]) continue;
        add_reaction(on_body, &reaction[i]);
        count++;
    }
    return count;
}
