/* Clustering by deepest-first seeds, reduction to four points that span the largest area (as
 * Bullet's btPersistentManifold::sortCachedPoints and Box2D's manifold reduction aim to), and
 * nearest-neighbour matching against the previous manifold. */
#include "contact_manifold.h"

#include <string.h>

typedef struct {
    pt_vec3 pos, normal;
    double depth;
} cluster;

/* One cluster seeded by raw[seed]: absorbs the unused contacts near it whose normals agree. */
static int grow_cluster(const pt_contact_raw *raw, int nraw, int seed, const pt_manifold_params *p,
                        unsigned char *used, cluster *out)
{
    pt_vec3 sp = {0, 0, 0}, sn = {0, 0, 0};
    double sw = 0, dmax = 0;
    for (int i = 0; i < nraw; i++) {
        if (used[i] || raw[i].active != raw[seed].active) continue;
        pt_vec3 d = ptu_v3_sub(raw[i].pos, raw[seed].pos);
        if (ptu_v3_dot(d, d) > p->radius * p->radius || ptu_v3_dot(raw[i].normal, raw[seed].normal) < p->cos_angle)
            continue;
        used[i] = 1;
        /* Depth weights make a contact fade in and out continuously as triangles enter and leave. */
        double w = raw[i].depth;
        sp = ptu_v3_madd(sp, raw[i].pos, w);
        sn = ptu_v3_madd(sn, raw[i].normal, w);
        sw += w;
        if (raw[i].depth > dmax) dmax = raw[i].depth;
    }
    if (!(sw > 0)) return 0;
    *out = (cluster){ptu_v3_scale(sp, 1.0 / sw), ptu_v3_normalize(sn), dmax};
    return 1;
}

/* Seeds deepest first. A contact on a smooth seam whose triangle faces the way some face or
 * sharp-feature contact pushes belongs to the same surface and is dropped; the rest cluster on
 * their own (a body on a gentle ridge touches only seams). */
static int make_clusters(const pt_contact_raw *raw, int nraw, const pt_manifold_params *p, cluster *cl, int maxcl)
{
    unsigned char used[PT_MANIFOLD_RAW_MAX];
    if (nraw > PT_MANIFOLD_RAW_MAX) nraw = PT_MANIFOLD_RAW_MAX;
    memset(used, 0, (size_t)nraw);
    for (int i = 0; i < nraw; i++) {
        if (raw[i].active) continue;
        for (int j = 0; j < nraw && !used[i]; j++)
            if (raw[j].active && ptu_v3_dot(raw[j].normal, raw[i].face) >= p->cos_angle) used[i] = 1;
    }
    int ncl = 0;
    for (int pass = 1; pass >= 0; pass--)
        while (ncl < maxcl) {
            int seed = -1;
            for (int i = 0; i < nraw; i++)
                if (!used[i] && raw[i].active == pass && (seed < 0 || raw[i].depth > raw[seed].depth)) seed = i;
            if (seed < 0) break;
            ncl += grow_cluster(raw, nraw, seed, p, used, &cl[ncl]);
            used[seed] = 1;
        }
    return ncl;
}

static double tri_area2(pt_vec3 a, pt_vec3 b, pt_vec3 c)
{
    return ptu_v3_norm(ptu_v3_cross(ptu_v3_sub(b, a), ptu_v3_sub(c, a)));
}

/* Twice the area of the convex hull of a, b, c, d: the largest of the three quadrilaterals. */
static double quad_area2(pt_vec3 a, pt_vec3 b, pt_vec3 c, pt_vec3 d)
{
    pt_vec3 q[3][4] = {{a, b, c, d}, {a, b, d, c}, {a, d, b, c}};
    double best = 0;
    for (int k = 0; k < 3; k++) {
        pt_vec3 s = {0, 0, 0};
        for (int i = 0; i < 4; i++) s = ptu_v3_add(s, ptu_v3_cross(q[k][i], q[k][(i + 1) % 4]));
        best = fmax(best, ptu_v3_norm(s));
    }
    return best;
}

/* Picks up to PT_MANIFOLD_MAX clusters: the deepest, the farthest from it, the one that makes the
 * largest triangle, and the one that makes the largest quadrilateral with them. */
static int reduce(const cluster *cl, int ncl, int *pick)
{
    if (ncl <= PT_MANIFOLD_MAX) {
        for (int i = 0; i < ncl; i++) pick[i] = i;
        return ncl;
    }
    int k = 0;
    pick[k] = 0;
    for (int i = 1; i < ncl; i++)
        if (cl[i].depth > cl[pick[0]].depth) pick[0] = i;
    for (k = 1; k < PT_MANIFOLD_MAX; k++) {
        double best = -1;
        int bi = -1;
        for (int i = 0; i < ncl; i++) {
            int taken = 0;
            for (int j = 0; j < k; j++) taken |= pick[j] == i;
            if (taken) continue;
            double score;
            if (k == 1) score = ptu_v3_norm(ptu_v3_sub(cl[i].pos, cl[pick[0]].pos));
            else if (k == 2) score = tri_area2(cl[pick[0]].pos, cl[pick[1]].pos, cl[i].pos);
            else score = quad_area2(cl[pick[0]].pos, cl[pick[1]].pos, cl[pick[2]].pos, cl[i].pos);
            if (score > best) best = score, bi = i;
        }
        pick[k] = bi;
    }
    return PT_MANIFOLD_MAX;
}

void ptu_manifold_build(const pt_contact_raw *raw, int nraw, const pt_manifold_params *p, const pt_manifold *prev,
                        pt_vec3 pos_a, pt_quat quat_a, int *next_id, pt_manifold *out)
{
    cluster cl[PT_MANIFOLD_RAW_MAX];
    int pick[PT_MANIFOLD_MAX];
    int ncl = make_clusters(raw, nraw, p, cl, PT_MANIFOLD_RAW_MAX);
    int n = reduce(cl, ncl, pick);
    unsigned char taken[PT_MANIFOLD_MAX] = {0};
    out->n = n;
    for (int i = 0; i < n; i++) {
        const cluster *c = &cl[pick[i]];
        pt_manifold_point *q = &out->pt[i];
        q->pos = c->pos;
        q->normal = c->normal;
        q->depth = c->depth;
        q->local_a = ptu_q_unrotate(quat_a, ptu_v3_sub(c->pos, pos_a));
        int best = -1;
        double bd = p->radius * p->radius;
        for (int j = 0; prev && j < prev->n; j++) {
            if (taken[j] || ptu_v3_dot(prev->pt[j].normal, c->normal) < p->cos_angle) continue;
            pt_vec3 d = ptu_v3_sub(prev->pt[j].local_a, q->local_a);
            if (ptu_v3_dot(d, d) <= bd) bd = ptu_v3_dot(d, d), best = j;
        }
        if (best >= 0) {
            taken[best] = 1;
            q->id = prev->pt[best].id;
            q->tangent = prev->pt[best].tangent;
        } else {
            q->id = (*next_id)++;
            q->tangent = ptu_v3(0, 0, 0);
        }
    }
}
