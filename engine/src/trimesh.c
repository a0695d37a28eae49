/* Triangle mesh construction: copies the arrays, drops zero-area triangles, and derives face
 * normals, angle-weighted vertex pseudonormals and edge pseudonormals (Baerentzen and Aanaes,
 * "Signed distance computation using the angle weighted pseudonormal", 2005) and active edges. */
#include "trimesh.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int fail(pt_trimesh *m, char *err, size_t errsz, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static int fail(pt_trimesh *m, char *err, size_t errsz, const char *fmt, ...)
{
    if (err && errsz) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, errsz, fmt, ap);
        va_end(ap);
    }
    ptu_trimesh_free(m);
    return -1;
}

void ptu_trimesh_free(pt_trimesh *m)
{
    free(m->vert);
    free(m->tri);
    free(m->tri_normal);
    free(m->vert_normal);
    free(m->edge_normal);
    free(m->edge_flags);
    memset(m, 0, sizeof *m);
}

static pt_vec3 vert_at(const pt_trimesh *m, int i) { return ptu_v3_load(m->vert + 3 * i); }

typedef struct { int a, b, tri, edge; } edge_rec;

static int edge_cmp(const void *pa, const void *pb)
{
    const edge_rec *x = pa, *y = pb;
    if (x->a != y->a) return x->a < y->a ? -1 : 1;
    if (x->b != y->b) return x->b < y->b ? -1 : 1;
    if (x->tri != y->tri) return x->tri < y->tri ? -1 : 1;
    return x->edge - y->edge;
}

/* Pairs the two triangles of each edge; sets edge pseudonormals and the active flag. */
static int build_edges(pt_trimesh *m, double cos_active)
{
    int ne = 3 * m->ntri;
    edge_rec *e = malloc((size_t)ne * sizeof *e);
    if (!e) return -1;
    for (int t = 0; t < m->ntri; t++)
        for (int k = 0; k < 3; k++) {
            int a = m->tri[3 * t + k], b = m->tri[3 * t + (k + 1) % 3];
            e[3 * t + k] = (edge_rec){a < b ? a : b, a < b ? b : a, t, k};
        }
    qsort(e, (size_t)ne, sizeof *e, edge_cmp);
    for (int i = 0; i < ne;) {
        int j = i;
        while (j < ne && e[j].a == e[i].a && e[j].b == e[i].b) j++;
        for (int k = i; k < j; k++) {
            int t = e[k].tri, s = e[k].edge;
            pt_vec3 n = ptu_v3_load(m->tri_normal + 3 * t);
            int active = 1;
            if (j - i == 2) {
                int o = e[k == i ? i + 1 : i].tri;
                pt_vec3 no = ptu_v3_load(m->tri_normal + 3 * o);
                /* Convex when the other triangle's far vertex lies behind this one's plane. */
                int far = 0;
                for (int q = 0; q < 3; q++) {
                    int v = m->tri[3 * o + q];
                    if (v != e[k].a && v != e[k].b) far = v;
                }
                double side = ptu_v3_dot(n, ptu_v3_sub(vert_at(m, far), vert_at(m, e[k].a)));
                active = side < 0 && ptu_v3_dot(n, no) < cos_active;
                n = ptu_v3_add(n, no);
            }
            ptu_v3_store(m->edge_normal + 9 * t + 3 * s, ptu_v3_normalize(n));
            m->edge_flags[3 * t + s] = active ? PT_EDGE_ACTIVE : 0;
        }
        i = j;
    }
    free(e);
    return 0;
}

int ptu_trimesh_init(pt_trimesh *m, const double *vert, int nvert, const int *tri, int ntri,
                     double active_edge_angle, char *err, size_t errsz)
{
    memset(m, 0, sizeof *m);
    if (nvert < 3 || ntri < 1)
        return fail(m, err, errsz, "mesh: %d vertices and %d triangles; need at least 3 and 1", nvert, ntri);
    for (int i = 0; i < 3 * nvert; i++)
        if (!isfinite(vert[i])) return fail(m, err, errsz, "mesh: vertex %d has a non-finite coordinate", i / 3);
    for (int i = 0; i < 3 * ntri; i++)
        if (tri[i] < 0 || tri[i] >= nvert)
            return fail(m, err, errsz, "mesh: triangle %d refers to vertex %d, outside 0..%d", i / 3, tri[i], nvert - 1);
    m->nvert = nvert;
    m->vert = malloc((size_t)nvert * 3 * sizeof(double));
    m->tri = malloc((size_t)ntri * 3 * sizeof(int));
    m->tri_normal = malloc((size_t)ntri * 3 * sizeof(double));
    m->vert_normal = calloc((size_t)nvert * 3, sizeof(double));
    m->edge_normal = malloc((size_t)ntri * 9 * sizeof(double));
    m->edge_flags = malloc((size_t)ntri * 3);
    if (!m->vert || !m->tri || !m->tri_normal || !m->vert_normal || !m->edge_normal || !m->edge_flags)
        return fail(m, err, errsz, "mesh: out of memory for %d triangles", ntri);
    memcpy(m->vert, vert, (size_t)nvert * 3 * sizeof(double));
    int kept = 0;
    for (int t = 0; t < ntri; t++) {
        pt_vec3 a = ptu_v3_load(vert + 3 * tri[3 * t]), b = ptu_v3_load(vert + 3 * tri[3 * t + 1]),
                c = ptu_v3_load(vert + 3 * tri[3 * t + 2]);
        pt_vec3 n = ptu_v3_cross(ptu_v3_sub(b, a), ptu_v3_sub(c, a));
        if (!(ptu_v3_norm(n) > 0)) continue;
        memcpy(m->tri + 3 * kept, tri + 3 * t, 3 * sizeof(int));
        ptu_v3_store(m->tri_normal + 3 * kept, ptu_v3_normalize(n));
        kept++;
    }
    if (kept == 0) return fail(m, err, errsz, "mesh: all %d triangles have zero area", ntri);
    m->ntri = kept;
    for (int t = 0; t < kept; t++) {
        pt_vec3 n = ptu_v3_load(m->tri_normal + 3 * t);
        for (int k = 0; k < 3; k++) {
            int v = m->tri[3 * t + k];
            pt_vec3 p = vert_at(m, v);
            pt_vec3 u = ptu_v3_normalize(ptu_v3_sub(vert_at(m, m->tri[3 * t + (k + 1) % 3]), p));
            pt_vec3 w = ptu_v3_normalize(ptu_v3_sub(vert_at(m, m->tri[3 * t + (k + 2) % 3]), p));
            double c = ptu_v3_dot(u, w);
            double ang = acos(c < -1 ? -1 : c > 1 ? 1 : c);
            ptu_v3_store(m->vert_normal + 3 * v, ptu_v3_madd(ptu_v3_load(m->vert_normal + 3 * v), n, ang));
        }
    }
    for (int v = 0; v < nvert; v++)
        ptu_v3_store(m->vert_normal + 3 * v, ptu_v3_normalize(ptu_v3_load(m->vert_normal + 3 * v)));
    if (build_edges(m, cos(active_edge_angle)) < 0)
        return fail(m, err, errsz, "mesh: out of memory for %d edges", 3 * kept);
    return 0;
}

void ptu_trimesh_bounds(const pt_trimesh *m, double lo[3], double hi[3])
{
    for (int k = 0; k < 3; k++) lo[k] = hi[k] = m->vert[k];
    for (int i = 1; i < m->nvert; i++)
        for (int k = 0; k < 3; k++) {
            double x = m->vert[3 * i + k];
            if (x < lo[k]) lo[k] = x;
            if (x > hi[k]) hi[k] = x;
        }
}
