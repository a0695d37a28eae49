/* Mesh helpers for the anatomy builders (see anatomy_mesh.h). */
#include "anatomy_mesh.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "partus/error.h"

void anat_builder_free(anat_builder *b)
{
    free(b->v);
    free(b->t);
    memset(b, 0, sizeof *b);
}

static int grow(void **p, int *cap, int need, size_t elem)
{
    if (need <= *cap) return 0;
    int nc = *cap ? *cap : 256;
    while (nc < need) nc *= 2;
    void *q = realloc(*p, (size_t)nc * elem);
    if (!q) return -1;
    *p = q;
    *cap = nc;
    return 0;
}

int anat_add_vert(anat_builder *b, pt_vec3 p)
{
    if (b->failed || grow((void **)&b->v, &b->capv, b->nv + 1, 3 * sizeof(double)) < 0) {
        b->failed = 1;
        return 0;
    }
    ptu_v3_store(b->v + 3 * b->nv, p);
    return b->nv++;
}

void anat_add_tri(anat_builder *b, int i, int j, int k)
{
    if (b->failed || grow((void **)&b->t, &b->capt, b->nt + 1, 3 * sizeof(int)) < 0) {
        b->failed = 1;
        return;
    }
    b->t[3 * b->nt] = i;
    b->t[3 * b->nt + 1] = j;
    b->t[3 * b->nt + 2] = k;
    b->nt++;
}

void anat_append(anat_builder *b, const anat_builder *o)
{
    int base = b->nv;
    for (int i = 0; i < o->nv; i++) anat_add_vert(b, ptu_v3_load(o->v + 3 * i));
    for (int i = 0; i < o->nt; i++) anat_add_tri(b, base + o->t[3 * i], base + o->t[3 * i + 1], base + o->t[3 * i + 2]);
}

int anat_finish(anat_builder *b, pt_trimesh *m, char *err, size_t errsz)
{
    int rc;
    if (b->failed) {
        if (err && errsz) snprintf(err, errsz, "out of memory building a mesh");
        rc = PT_ENOMEM;
    } else {
        rc = ptu_trimesh_init(m, b->v, b->nv, b->t, b->nt, PT_TRIMESH_ACTIVE_EDGE_ANGLE, err, errsz);
        if (rc < 0) rc = PT_EINVAL;
    }
    anat_builder_free(b);
    return rc;
}

typedef struct { long long k[3]; int i; } weld_key;

static int weld_cmp(const void *pa, const void *pb)
{
    const weld_key *a = pa, *b = pb;
    for (int d = 0; d < 3; d++)
        if (a->k[d] != b->k[d]) return a->k[d] < b->k[d] ? -1 : 1;
    return a->i - b->i;
}

int anat_weld(double *v, int nv, int *t, int *nt, double tol)
{
    weld_key *key = malloc((size_t)(nv ? nv : 1) * sizeof *key);
    int *remap = malloc((size_t)(nv ? nv : 1) * sizeof *remap);
    if (!key || !remap) {
        free(key);
        free(remap);
        return -1;
    }
    for (int i = 0; i < nv; i++) {
        for (int d = 0; d < 3; d++) key[i].k[d] = llround(v[3 * i + d] / tol);
        key[i].i = i;
    }
    qsort(key, (size_t)nv, sizeof *key, weld_cmp);
    /* First pass: every vertex maps to the first of its run; runs keep the order of first use. */
    for (int a = 0; a < nv;) {
        int b = a;
        while (b < nv && !memcmp(key[b].k, key[a].k, sizeof key[a].k)) remap[key[b++].i] = key[a].i;
        a = b;
    }
    int *newidx = malloc((size_t)(nv ? nv : 1) * sizeof *newidx);
    if (!newidx) {
        free(key);
        free(remap);
        return -1;
    }
    int n = 0;
    for (int i = 0; i < nv; i++) {
        if (remap[i] == i) {
            newidx[i] = n;
            memmove(v + 3 * n, v + 3 * i, 3 * sizeof(double));
            n++;
        }
    }
    int m = 0;
    for (int f = 0; f < *nt; f++) {
        int a = newidx[remap[t[3 * f]]], b = newidx[remap[t[3 * f + 1]]], c = newidx[remap[t[3 * f + 2]]];
        if (a == b || b == c || a == c) continue;
        t[3 * m] = a;
        t[3 * m + 1] = b;
        t[3 * m + 2] = c;
        m++;
    }
    *nt = m;
    free(key);
    free(remap);
    free(newidx);
    return n;
}

typedef struct { int a, b, dir; } half_edge;

static int half_cmp(const void *pa, const void *pb)
{
    const half_edge *x = pa, *y = pb;
    if (x->a != y->a) return x->a < y->a ? -1 : 1;
    if (x->b != y->b) return x->b < y->b ? -1 : 1;
    return x->dir - y->dir;
}

void anat_edge_defects(const pt_trimesh *m, int *boundary, int *nonmanifold)
{
    int ne = 3 * m->ntri;
    half_edge *e = malloc((size_t)(ne ? ne : 1) * sizeof *e);
    *boundary = *nonmanifold = 0;
    if (!e) {
        *boundary = *nonmanifold = -1;
        return;
    }
    for (int f = 0; f < m->ntri; f++)
        for (int k = 0; k < 3; k++) {
            int a = m->tri[3 * f + k], b = m->tri[3 * f + (k + 1) % 3];
            e[3 * f + k] = (half_edge){a < b ? a : b, a < b ? b : a, a < b};
        }
    qsort(e, (size_t)ne, sizeof *e, half_cmp);
    for (int i = 0; i < ne;) {
        int j = i;
        while (j < ne && e[j].a == e[i].a && e[j].b == e[i].b) j++;
        int n = j - i;
        /* A manifold, consistently oriented edge is used once in each direction. */
        if (n == 1) (*boundary)++;
        else if (n > 2 || e[i].dir == e[i + 1].dir) (*nonmanifold)++;
        i = j;
    }
    free(e);
}

static pt_vec3 vtx(const pt_trimesh *m, int t, int k) { return ptu_v3_load(m->vert + 3 * m->tri[3 * t + k]); }

double anat_volume(const pt_trimesh *m)
{
    double v = 0;
    for (int t = 0; t < m->ntri; t++) v += ptu_v3_dot(vtx(m, t, 0), ptu_v3_cross(vtx(m, t, 1), vtx(m, t, 2))) / 6.0;
    return v;
}

void anat_mass_properties(const pt_trimesh *m, double *volume, pt_vec3 *centroid, double inertia[9])
{
    /* Tetrahedra from the origin to each triangle: second moment V/20 (sum p p^T + s s^T). */
    double vol = 0, c[3] = {0, 0, 0}, cov[9] = {0};
    for (int t = 0; t < m->ntri; t++) {
        pt_vec3 p[3] = {vtx(m, t, 0), vtx(m, t, 1), vtx(m, t, 2)};
        double v = ptu_v3_dot(p[0], ptu_v3_cross(p[1], p[2])) / 6.0;
        pt_vec3 s = ptu_v3_add(ptu_v3_add(p[0], p[1]), p[2]);
        double sa[3] = {s.x, s.y, s.z};
        vol += v;
        for (int d = 0; d < 3; d++) c[d] += v * sa[d] / 4.0;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double acc = sa[i] * sa[j];
                for (int k = 0; k < 3; k++) {
                    double pk[3] = {p[k].x, p[k].y, p[k].z};
                    acc += pk[i] * pk[j];
                }
                cov[3 * i + j] += v / 20.0 * acc;
            }
    }
    for (int d = 0; d < 3; d++) c[d] = vol != 0 ? c[d] / vol : 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) cov[3 * i + j] -= vol * c[i] * c[j];
    double tr = cov[0] + cov[4] + cov[8];
    for (int i = 0; i < 9; i++) inertia[i] = -cov[i];
    for (int i = 0; i < 3; i++) inertia[4 * i] += tr;
    *volume = vol;
    *centroid = ptu_v3(c[0], c[1], c[2]);
}

int anat_ray_first(const pt_trimesh *m, pt_vec3 o, pt_vec3 d, double *tout)
{
    double best = INFINITY;
    for (int t = 0; t < m->ntri; t++) {
        /* Moller-Trumbore, both faces. */
        pt_vec3 a = vtx(m, t, 0), e1 = ptu_v3_sub(vtx(m, t, 1), a), e2 = ptu_v3_sub(vtx(m, t, 2), a);
        pt_vec3 pv = ptu_v3_cross(d, e2);
        double det = ptu_v3_dot(e1, pv);
        if (fabs(det) < 1e-300) continue;
        double inv = 1.0 / det;
        pt_vec3 s = ptu_v3_sub(o, a);
        double u = ptu_v3_dot(s, pv) * inv;
        if (u < 0 || u > 1) continue;
        pt_vec3 q = ptu_v3_cross(s, e1);
        double w = ptu_v3_dot(d, q) * inv;
        if (w < 0 || u + w > 1) continue;
        double tt = ptu_v3_dot(e2, q) * inv;
        if (tt >= 0 && tt < best) best = tt;
    }
    if (!isfinite(best)) return -1;
    *tout = best;
    return 0;
}

int anat_transform(pt_trimesh *m, const double R[9], pt_vec3 t, char *err, size_t errsz)
{
    pt_mat3 r;
    memcpy(r.m, R, sizeof r.m);
    double *v = malloc((size_t)m->nvert * 3 * sizeof(double));
    int *tri = malloc((size_t)m->ntri * 3 * sizeof(int));
    if (!v || !tri) {
        free(v);
        free(tri);
        if (err && errsz) snprintf(err, errsz, "out of memory moving a mesh");
        return PT_ENOMEM;
    }
    for (int i = 0; i < m->nvert; i++)
        ptu_v3_store(v + 3 * i, ptu_v3_add(ptu_m3_mulv(r, ptu_v3_load(m->vert + 3 * i)), t));
    memcpy(tri, m->tri, (size_t)m->ntri * 3 * sizeof(int));
    int nv = m->nvert, nt = m->ntri;
    ptu_trimesh_free(m);
    int rc = ptu_trimesh_init(m, v, nv, tri, nt, PT_TRIMESH_ACTIVE_EDGE_ANGLE, err, errsz);
    free(v);
    free(tri);
    return rc < 0 ? PT_EINVAL : 0;
}

double anat_convexity_excess(const pt_trimesh *m)
{
    double worst = 0;
    for (int t = 0; t < m->ntri; t++) {
        pt_vec3 n = ptu_v3_load(m->tri_normal + 3 * t), a = vtx(m, t, 0);
        for (int i = 0; i < m->nvert; i++) {
            double d = ptu_v3_dot(ptu_v3_sub(ptu_v3_load(m->vert + 3 * i), a), n);
            if (d > worst) worst = d;
        }
    }
    return worst;
}
