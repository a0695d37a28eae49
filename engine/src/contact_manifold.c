/* Manifolds that persist: each point of the previous step seeds a cluster at its place on body a,
 * so a contact keeps its id, its friction spring and its membership from step to step; contacts
 * no old point claims start new clusters, deepest first. Within a cluster, depth-weighted means
 * make a contact fade in and out continuously as triangles enter and leave it. Beyond
 * PT_MANIFOLD_MAX clusters the deepest is kept and then those farthest from the points kept
 * (spreading the support, as Bullet's and Box2D's manifold reductions aim to). */
#include "contact_manifold.h"

#include <string.h>

typedef struct {
    pt_vec3 pos, normal, sp, sn, tangent;
    double depth, weight;
    int id;
} cluster;

static void absorb(cluster *c, const pt_contact_raw *r)
{
    if (c->weight == 0 || r->depth > c->depth) c->depth = r->depth;
    c->sp = ptu_v3_madd(c->sp, r->pos, r->weight);
    c->sn = ptu_v3_madd(c->sn, r->normal, r->weight);
    c->weight += r->weight;
}

static int agrees(pt_vec3 pos, pt_vec3 normal, const pt_contact_raw *r, const pt_manifold_params *p, double *d2)
{
    pt_vec3 d = ptu_v3_sub(r->pos, pos);
    *d2 = ptu_v3_dot(d, d);
    return *d2 <= p->radius * p->radius && ptu_v3_dot(r->normal, normal) >= p->cos_angle;
}

/* A contact on a smooth seam whose triangle faces the way some face or sharp-feature contact
 * pushes belongs to that surface and is dropped; the rest count (a body on a gentle ridge
 * touches only seams). */
static void drop_covered_seams(const pt_contact_raw *raw, int nraw, const pt_manifold_params *p, unsigned char *used)
{
    for (int i = 0; i < nraw; i++) {
        if (raw[i].active) continue;
        for (int j = 0; j < nraw && !used[i]; j++)
            if (raw[j].active && ptu_v3_dot(raw[j].normal, raw[i].face) >= p->cos_angle) used[i] = 1;
    }
}

static int make_clusters(const pt_contact_raw *raw, int nraw, const pt_manifold_params *p, const pt_manifold *prev,
                         pt_vec3 pos_a, pt_quat quat_a, int *next_id, cluster *cl)
{
    unsigned char used[PT_MANIFOLD_RAW_MAX];
    memset(used, 0, (size_t)nraw);
    drop_covered_seams(raw, nraw, p, used);
    int ncl = 0;
    /* Old points first: each raw contact joins the nearest one that agrees with it. */
    int nprev = prev ? prev->n : 0;
    pt_vec3 seed[PT_MANIFOLD_MAX];
    for (int j = 0; j < nprev; j++) {
        seed[j] = ptu_v3_add(pos_a, ptu_q_rotate(quat_a, prev->pt[j].local_a));
        cl[j] = (cluster){.id = prev->pt[j].id, .tangent = prev->pt[j].tangent, .normal = prev->pt[j].normal};
    }
    for (int i = 0; i < nraw && nprev; i++) {
        if (used[i]) continue;
        int best = -1;
        double bd = 0, d2;
        for (int j = 0; j < nprev; j++)
            if (agrees(seed[j], prev->pt[j].normal, &raw[i], p, &d2) && (best < 0 || d2 < bd)) best = j, bd = d2;
        if (best < 0) continue;
        used[i] = 1;
        absorb(&cl[best], &raw[i]);
    }
    for (int j = 0; j < nprev; j++)
        if (cl[j].weight > 0) cl[ncl++] = cl[j];
    /* Then new clusters, seeded deepest first: face and sharp-feature contacts, then seams. */
    for (int pass = 1; pass >= 0; pass--)
        for (;;) {
            int s = -1;
            for (int i = 0; i < nraw; i++)
                if (!used[i] && raw[i].active == pass && (s < 0 || raw[i].depth > raw[s].depth)) s = i;
            if (s < 0) break;
            cluster c = {.id = -1};
            double d2;
            for (int i = 0; i < nraw; i++)
                if (!used[i] && raw[i].active == pass && agrees(raw[s].pos, raw[s].normal, &raw[i], p, &d2)) {
                    used[i] = 1;
                    absorb(&c, &raw[i]);
                }
            used[s] = 1;
            if (c.weight > 0) cl[ncl++] = c;
        }
    for (int i = 0; i < ncl; i++) {
        cl[i].pos = ptu_v3_scale(cl[i].sp, 1.0 / cl[i].weight);
        cl[i].normal = ptu_v3_normalize(cl[i].sn);
        if (cl[i].id < 0) cl[i].id = (*next_id)++;
    }
    return ncl;
}

static int reduce(const cluster *cl, int ncl, int *pick)
{
    if (ncl <= PT_MANIFOLD_MAX) {
        for (int i = 0; i < ncl; i++) pick[i] = i;
        return ncl;
    }
    double mind[PT_MANIFOLD_RAW_MAX];
    int first = 0;
    for (int i = 1; i < ncl; i++)
        if (cl[i].depth > cl[first].depth) first = i;
    pick[0] = first;
    for (int i = 0; i < ncl; i++) mind[i] = ptu_v3_norm(ptu_v3_sub(cl[i].pos, cl[first].pos));
    for (int k = 1; k < PT_MANIFOLD_MAX; k++) {
        int bi = -1;
        for (int i = 0; i < ncl; i++)
            if (mind[i] > 0 && (bi < 0 || mind[i] > mind[bi])) bi = i;
        if (bi < 0) return k;
        pick[k] = bi;
        for (int i = 0; i < ncl; i++) mind[i] = fmin(mind[i], ptu_v3_norm(ptu_v3_sub(cl[i].pos, cl[bi].pos)));
    }
    return PT_MANIFOLD_MAX;
}

void ptu_manifold_build(const pt_contact_raw *raw, int nraw, const pt_manifold_params *p, const pt_manifold *prev,
                        pt_vec3 pos_a, pt_quat quat_a, int *next_id, pt_manifold *out)
{
    cluster cl[PT_MANIFOLD_RAW_MAX + PT_MANIFOLD_MAX];
    int pick[PT_MANIFOLD_MAX];
    if (nraw > PT_MANIFOLD_RAW_MAX) nraw = PT_MANIFOLD_RAW_MAX;
    int ncl = make_clusters(raw, nraw, p, prev, pos_a, quat_a, next_id, cl);
    int n = reduce(cl, ncl, pick);
    out->n = n;
    for (int i = 0; i < n; i++) {
        const cluster *c = &cl[pick[i]];
        pt_manifold_point *q = &out->pt[i];
        q->pos = c->pos;
        q->normal = c->normal;
        q->depth = c->depth;
        q->local_a = ptu_q_unrotate(quat_a, ptu_v3_sub(c->pos, pos_a));
        q->tangent = c->tangent;
        q->id = c->id;
    }
}
