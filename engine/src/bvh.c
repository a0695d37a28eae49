/* AABB tree: top-down build with a binned surface-area heuristic (as in Wald, "On fast
 * construction of SAH-based bounding volume hierarchies", 2007), iterative stack queries. */
#include "bvh.h"

#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NBIN 12

typedef struct { double lo[3], hi[3]; } box;

static void box_empty(box *b)
{
    for (int k = 0; k < 3; k++) b->lo[k] = DBL_MAX, b->hi[k] = -DBL_MAX;
}

static void box_grow(box *b, const double *p)
{
    for (int k = 0; k < 3; k++) {
        if (p[k] < b->lo[k]) b->lo[k] = p[k];
        if (p[k] > b->hi[k]) b->hi[k] = p[k];
    }
}

static void box_merge(box *b, const box *o)
{
    box_grow(b, o->lo);
    box_grow(b, o->hi);
}

static double box_area(const box *b)
{
    double d[3];
    for (int k = 0; k < 3; k++) d[k] = b->hi[k] > b->lo[k] ? b->hi[k] - b->lo[k] : 0;
    return d[0] * d[1] + d[1] * d[2] + d[2] * d[0];
}

typedef struct {
    const pt_trimesh *m;
    box *tbox;       /* per triangle */
    double *cent;    /* per triangle, 3 */
    pt_bvh *b;
} builder;

static void make_leaf(builder *s, int node, int first, int count)
{
    pt_bvh_node *n = &s->b->node[node];
    box bb;
    box_empty(&bb);
    for (int i = first; i < first + count; i++) box_merge(&bb, &s->tbox[s->b->prim[i]]);
    memcpy(n->lo, bb.lo, sizeof bb.lo);
    memcpy(n->hi, bb.hi, sizeof bb.hi);
    n->first = first;
    n->count = count;
}

/* Splits prim[first .. first+count) at the cheapest bin plane; returns the split count or 0. */
static int sah_split(builder *s, int first, int count)
{
    box cb;
    box_empty(&cb);
    int *prim = s->b->prim;
    for (int i = first; i < first + count; i++) box_grow(&cb, s->cent + 3 * prim[i]);
    int axis = 0;
    for (int k = 1; k < 3; k++)
        if (cb.hi[k] - cb.lo[k] > cb.hi[axis] - cb.lo[axis]) axis = k;
    double ext = cb.hi[axis] - cb.lo[axis];
    if (!(ext > 0)) return count / 2; /* all centroids coincide: split in half */
    box bins[NBIN];
    int cnt[NBIN] = {0};
    for (int i = 0; i < NBIN; i++) box_empty(&bins[i]);
    double scale = NBIN / ext;
    for (int i = first; i < first + count; i++) {
        int t = prim[i];
        int bi = (int)((s->cent[3 * t + axis] - cb.lo[axis]) * scale);
        if (bi >= NBIN) bi = NBIN - 1;
        cnt[bi]++;
        box_merge(&bins[bi], &s->tbox[t]);
    }
    double left_area[NBIN];
    int left_cnt[NBIN];
    box acc;
    box_empty(&acc);
    int c = 0;
    for (int i = 0; i < NBIN - 1; i++) {
        box_merge(&acc, &bins[i]);
        c += cnt[i];
        left_area[i] = box_area(&acc);
        left_cnt[i] = c;
    }
    box_empty(&acc);
    c = 0;
    double best = DBL_MAX;
    int best_i = -1;
    for (int i = NBIN - 1; i > 0; i--) {
        box_merge(&acc, &bins[i]);
        c += cnt[i];
        if (left_cnt[i - 1] == 0 || c == 0) continue;
        double cost = left_area[i - 1] * left_cnt[i - 1] + box_area(&acc) * c;
        if (cost < best) best = cost, best_i = i - 1;
    }
    if (best_i < 0) return count / 2;
    /* Partition: bins 0..best_i go left. */
    int lo = first, hi = first + count - 1;
    while (lo <= hi) {
        int t = prim[lo];
        int bi = (int)((s->cent[3 * t + axis] - cb.lo[axis]) * scale);
        if (bi >= NBIN) bi = NBIN - 1;
        if (bi <= best_i) lo++;
        else {
            prim[lo] = prim[hi];
            prim[hi--] = t;
        }
    }
    return lo - first;
}

static void build_node(builder *s, int node, int first, int count, int depth)
{
    if (count <= PT_BVH_LEAF_SIZE || depth >= PT_BVH_MAX_DEPTH - 2) {
        make_leaf(s, node, first, count);
        return;
    }
    int nl = sah_split(s, first, count);
    if (nl <= 0 || nl >= count) nl = count / 2;
    int left = s->b->nnode;
    s->b->nnode += 2;
    build_node(s, left, first, nl, depth + 1);
    build_node(s, left + 1, first + nl, count - nl, depth + 1);
    pt_bvh_node *n = &s->b->node[node], *l = &s->b->node[left], *r = &s->b->node[left + 1];
    for (int k = 0; k < 3; k++) {
        n->lo[k] = l->lo[k] < r->lo[k] ? l->lo[k] : r->lo[k];
        n->hi[k] = l->hi[k] > r->hi[k] ? l->hi[k] : r->hi[k];
    }
    n->first = left;
    n->count = 0;
}

int ptu_bvh_build(pt_bvh *b, const pt_trimesh *m, char *err, size_t errsz)
{
    memset(b, 0, sizeof *b);
    int n = m->ntri;
    builder s = {m, malloc((size_t)n * sizeof(box)), malloc((size_t)n * 3 * sizeof(double)), b};
    b->node = malloc((size_t)(2 * n) * sizeof *b->node);
    b->prim = malloc((size_t)n * sizeof(int));
    if (!s.tbox || !s.cent || !b->node || !b->prim || n < 1) {
        if (err && errsz) snprintf(err, errsz, "bvh: cannot build over %d triangles (out of memory or empty)", n);
        free(s.tbox);
        free(s.cent);
        ptu_bvh_free(b);
        return -1;
    }
    for (int t = 0; t < n; t++) {
        box_empty(&s.tbox[t]);
        for (int k = 0; k < 3; k++) box_grow(&s.tbox[t], m->vert + 3 * m->tri[3 * t + k]);
        for (int k = 0; k < 3; k++) s.cent[3 * t + k] = 0.5 * (s.tbox[t].lo[k] + s.tbox[t].hi[k]);
        b->prim[t] = t;
    }
    b->nprim = n;
    b->nnode = 1;
    build_node(&s, 0, 0, n, 0);
    free(s.tbox);
    free(s.cent);
    return 0;
}

void ptu_bvh_free(pt_bvh *b)
{
    free(b->node);
    free(b->prim);
    memset(b, 0, sizeof *b);
}

static int overlaps(const pt_bvh_node *n, const double lo[3], const double hi[3])
{
    return n->lo[0] <= hi[0] && n->hi[0] >= lo[0] && n->lo[1] <= hi[1] && n->hi[1] >= lo[1] &&
           n->lo[2] <= hi[2] && n->hi[2] >= lo[2];
}

static int tri_overlaps(const pt_trimesh *m, int t, const double lo[3], const double hi[3])
{
    const double *a = m->vert + 3 * m->tri[3 * t], *b = m->vert + 3 * m->tri[3 * t + 1], *c = m->vert + 3 * m->tri[3 * t + 2];
    /* Comparisons rather than fmin/fmax, which are library calls here (vertices are finite). */
    for (int k = 0; k < 3; k++)
        if ((a[k] < lo[k] && b[k] < lo[k] && c[k] < lo[k]) || (a[k] > hi[k] && b[k] > hi[k] && c[k] > hi[k])) return 0;
    return 1;
}

static double box_dist2(const pt_bvh_node *n, const double p[3]);

/* Node test of both queries: the box, and the sphere when radius is finite. */
static int node_hit(const pt_bvh_node *n, const double lo[3], const double hi[3], const double *c, double r2)
{
    return overlaps(n, lo, hi) && (!c || box_dist2(n, c) <= r2);
}

static int tri_near(const pt_trimesh *m, int t, const double *c, double r2)
{
    int f;
    const int *v = m->tri + 3 * t;
    pt_vec3 p = ptu_v3_load(c);
    pt_vec3 q = ptu_closest_on_triangle(p, ptu_v3_load(m->vert + 3 * v[0]), ptu_v3_load(m->vert + 3 * v[1]),
                                        ptu_v3_load(m->vert + 3 * v[2]), &f);
    pt_vec3 d = ptu_v3_sub(q, p);
    return ptu_v3_dot(d, d) <= r2;
}

static int query(const pt_bvh *b, const pt_trimesh *m, const double lo[3], const double hi[3], const double *c,
                 double r2, int *out, int cap)
{
    int stack[PT_BVH_MAX_DEPTH * 2], sp = 0, found = 0;
    if (b->nnode == 0 || !node_hit(&b->node[0], lo, hi, c, r2)) return 0;
    stack[sp++] = 0;
    while (sp) {
        const pt_bvh_node *n = &b->node[stack[--sp]];
        if (n->count) {
            for (int i = n->first; i < n->first + n->count; i++) {
                if (!tri_overlaps(m, b->prim[i], lo, hi) || (c && !tri_near(m, b->prim[i], c, r2))) continue;
                if (found < cap) out[found] = b->prim[i];
                found++;
            }
            continue;
        }
        /* Right child first on the stack so that left subtrees come out first. */
        if (node_hit(&b->node[n->first + 1], lo, hi, c, r2)) stack[sp++] = n->first + 1;
        if (node_hit(&b->node[n->first], lo, hi, c, r2)) stack[sp++] = n->first;
    }
    return found;
}

int ptu_bvh_query(const pt_bvh *b, const pt_trimesh *m, const double lo[3], const double hi[3], int *out, int cap)
{
    return query(b, m, lo, hi, NULL, 0, out, cap);
}

int ptu_bvh_query_bounded(const pt_bvh *b, const pt_trimesh *m, const double lo[3], const double hi[3],
                          const double center[3], double radius, int *out, int cap)
{
    return query(b, m, lo, hi, center, radius * radius, out, cap);
}

/* Ericson, Real-Time Collision Detection, 5.1.5, with the Voronoi region reported. */
pt_vec3 ptu_closest_on_triangle(pt_vec3 p, pt_vec3 a, pt_vec3 b, pt_vec3 c, int *feature)
{
    pt_vec3 ab = ptu_v3_sub(b, a), ac = ptu_v3_sub(c, a), ap = ptu_v3_sub(p, a);
    double d1 = ptu_v3_dot(ab, ap), d2 = ptu_v3_dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return *feature = PT_FEATURE_VERT0, a;
    pt_vec3 bp = ptu_v3_sub(p, b);
    double d3 = ptu_v3_dot(ab, bp), d4 = ptu_v3_dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return *feature = PT_FEATURE_VERT0 + 1, b;
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return *feature = PT_FEATURE_EDGE0, ptu_v3_madd(a, ab, d1 / (d1 - d3));
    pt_vec3 cp = ptu_v3_sub(p, c);
    double d5 = ptu_v3_dot(ab, cp), d6 = ptu_v3_dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return *feature = PT_FEATURE_VERT0 + 2, c;
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return *feature = PT_FEATURE_EDGE0 + 2, ptu_v3_madd(a, ac, d2 / (d2 - d6));
    double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
        return *feature = PT_FEATURE_EDGE0 + 1, ptu_v3_madd(b, ptu_v3_sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6)));
    double den = 1.0 / (va + vb + vc);
    *feature = PT_FEATURE_FACE;
    return ptu_v3_add(a, ptu_v3_add(ptu_v3_scale(ab, vb * den), ptu_v3_scale(ac, vc * den)));
}

static double box_dist2(const pt_bvh_node *n, const double p[3])
{
    double d2 = 0;
    for (int k = 0; k < 3; k++) {
        double d = p[k] < n->lo[k] ? n->lo[k] - p[k] : p[k] > n->hi[k] ? p[k] - n->hi[k] : 0;
        d2 += d * d;
    }
    return d2;
}

int ptu_bvh_closest(const pt_bvh *b, const pt_trimesh *m, const double p[3], double max_dist, pt_closest *out)
{
    int stack[PT_BVH_MAX_DEPTH * 2], sp = 0;
    double best = max_dist * max_dist;
    pt_vec3 q = ptu_v3_load(p);
    out->tri = -1;
    out->dist = max_dist;
    if (b->nnode == 0 || box_dist2(&b->node[0], p) > best) return -1;
    stack[sp++] = 0;
    while (sp) {
        const pt_bvh_node *n = &b->node[stack[--sp]];
        if (box_dist2(n, p) > best) continue;
        if (n->count) {
            for (int i = n->first; i < n->first + n->count; i++) {
                int t = b->prim[i], f;
                const int *v = m->tri + 3 * t;
                pt_vec3 c = ptu_closest_on_triangle(q, ptu_v3_load(m->vert + 3 * v[0]), ptu_v3_load(m->vert + 3 * v[1]),
                                                    ptu_v3_load(m->vert + 3 * v[2]), &f);
                pt_vec3 d = ptu_v3_sub(q, c);
                double d2 = ptu_v3_dot(d, d);
                if (d2 < best || (d2 == best && out->tri < 0)) {
                    best = d2;
                    out->tri = t;
                    out->feature = f;
                    ptu_v3_store(out->point, c);
                }
            }
            continue;
        }
        int l = n->first, r = n->first + 1;
        double dl = box_dist2(&b->node[l], p), dr = box_dist2(&b->node[r], p);
        /* Nearer child on top of the stack, so it is searched first and prunes the other. */
        if (dl <= dr) {
            if (dr <= best) stack[sp++] = r;
            if (dl <= best) stack[sp++] = l;
        } else {
            if (dl <= best) stack[sp++] = l;
            if (dr <= best) stack[sp++] = r;
        }
    }
    if (out->tri < 0) return -1;
    out->dist = sqrt(best);
    int t = out->tri, f = out->feature;
    const double *nrm = f == PT_FEATURE_FACE  ? m->tri_normal + 3 * t
                        : f < PT_FEATURE_VERT0 ? m->edge_normal + 9 * t + 3 * (f - PT_FEATURE_EDGE0)
                                               : m->vert_normal + 3 * m->tri[3 * t + f - PT_FEATURE_VERT0];
    memcpy(out->normal, nrm, 3 * sizeof(double));
    return t;
}
