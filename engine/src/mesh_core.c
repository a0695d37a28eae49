/* Mesh containers, element checks and boundary extraction. */
#include "partus/mesh.h"
#include "mesh_util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int pt_tetmesh_alloc(pt_tetmesh *m, int nnode, int nelem)
{
    memset(m, 0, sizeof *m);
    if (nnode < 0 || nelem < 0 || nnode > PT_MESH_MAX_NODES || nelem > PT_MESH_MAX_ELEMS) return -1;
    m->node = calloc((size_t)nnode * 3 + 1, sizeof *m->node);
    m->elem = calloc((size_t)nelem * 4 + 1, sizeof *m->elem);
    if (!m->node || !m->elem) {
        pt_tetmesh_free(m);
        return -1;
    }
    m->nnode = nnode;
    m->nelem = nelem;
    return 0;
}

void pt_tetmesh_free(pt_tetmesh *m)
{
    free(m->node);
    free(m->elem);
    memset(m, 0, sizeof *m);
}

int pt_surfmesh_alloc(pt_surfmesh *m, int nvert, int ntri)
{
    memset(m, 0, sizeof *m);
    if (nvert < 0 || ntri < 0 || nvert > PT_MESH_MAX_NODES || ntri > PT_MESH_MAX_ELEMS) return -1;
    m->vert = calloc((size_t)nvert * 3 + 1, sizeof *m->vert);
    m->tri = calloc((size_t)ntri * 3 + 1, sizeof *m->tri);
    if (!m->vert || !m->tri) {
        pt_surfmesh_free(m);
        return -1;
    }
    m->nvert = nvert;
    m->ntri = ntri;
    return 0;
}

void pt_surfmesh_free(pt_surfmesh *m)
{
    free(m->vert);
    free(m->tri);
    memset(m, 0, sizeof *m);
}

double pt_tet_signed_volume(const double *a, const double *b, const double *c, const double *d)
{
    double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    return ((u[1] * v[2] - u[2] * v[1]) * w[0] + (u[2] * v[0] - u[0] * v[2]) * w[1] +
            (u[0] * v[1] - u[1] * v[0]) * w[2]) / 6.0;
}

int pt_tetmesh_check(const pt_tetmesh *m, double rel_tol, char *err, size_t errsz)
{
    if (m->nnode < 4 || m->nelem < 1) {
        ptu_mesh_errf(err, errsz, "mesh: needs at least 4 nodes and 1 element (has %d and %d)", m->nnode, m->nelem);
        return -1;
    }
    for (int i = 0; i < 3 * m->nnode; i++) {
        if (!isfinite(m->node[i])) {
            ptu_mesh_errf(err, errsz, "mesh: node %d has a non-finite coordinate", i / 3);
            return -1;
        }
    }
    for (int e = 0; e < m->nelem; e++) {
        const int *n = m->elem + 4 * e;
        for (int a = 0; a < 4; a++) {
            if (n[a] < 0 || n[a] >= m->nnode) {
                ptu_mesh_errf(err, errsz, "mesh: element %d refers to node %d outside 0..%d", e, n[a], m->nnode - 1);
                return -1;
            }
            for (int b = 0; b < a; b++) {
                if (n[a] == n[b]) {
                    ptu_mesh_errf(err, errsz, "mesh: element %d uses node %d twice", e, n[a]);
                    return -1;
                }
            }
        }
        const double *p[4] = {m->node + 3 * n[0], m->node + 3 * n[1], m->node + 3 * n[2], m->node + 3 * n[3]};
        double lmax = 0;
        for (int a = 0; a < 4; a++) {
            for (int b = a + 1; b < 4; b++) {
                double dx = p[a][0] - p[b][0], dy = p[a][1] - p[b][1], dz = p[a][2] - p[b][2];
                lmax = fmax(lmax, sqrt(dx * dx + dy * dy + dz * dz));
            }
        }
        double vol = pt_tet_signed_volume(p[0], p[1], p[2], p[3]);
        if (vol < 0) {
            ptu_mesh_errf(err, errsz, "mesh: element %d is inverted (volume %.3g m^3)", e, vol);
            return -1;
        }
        if (!(vol > rel_tol * lmax * lmax * lmax)) {
            ptu_mesh_errf(err, errsz, "mesh: element %d is degenerate (volume %.3g m^3, longest edge %.3g m)", e, vol, lmax);
            return -1;
        }
    }
    return 0;
}

typedef struct {
    int key[3]; /* sorted node indices */
    int face[3]; /* oriented outwards */
} face_rec;

static int face_cmp(const void *pa, const void *pb)
{
    const face_rec *a = pa, *b = pb;
    for (int i = 0; i < 3; i++) {
        if (a->key[i] != b->key[i]) return a->key[i] < b->key[i] ? -1 : 1;
    }
    return 0;
}

int pt_tetmesh_boundary(const pt_tetmesh *m, pt_surfmesh *out, char *err, size_t errsz)
{
    /* Faces of a positive tetrahedron (0,1,2,3) whose counter-clockwise normal points out. */
    static const int local[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
    memset(out, 0, sizeof *out);
    size_t nf = (size_t)m->nelem * 4;
    face_rec *f = malloc((nf + 1) * sizeof *f);
    if (!f) {
        ptu_mesh_errf(err, errsz, "mesh: out of memory for %zu faces", nf);
        return -1;
    }
    for (int e = 0; e < m->nelem; e++) {
        for (int k = 0; k < 4; k++) {
            face_rec *r = f + 4 * (size_t)e + k;
            for (int i = 0; i < 3; i++) r->face[i] = r->key[i] = m->elem[4 * e + local[k][i]];
            for (int i = 0; i < 2; i++) {
                for (int j = 0; j < 2 - i; j++) {
                    if (r->key[j] > r->key[j + 1]) {
                        int t = r->key[j];
                        r->key[j] = r->key[j + 1];
                        r->key[j + 1] = t;
                    }
                }
            }
        }
    }
    qsort(f, nf, sizeof *f, face_cmp);
    int nb = 0;
    for (size_t i = 0; i < nf;) {
        size_t j = i + 1;
        while (j < nf && face_cmp(f + i, f + j) == 0) j++;
        if (j - i == 1) f[nb++] = f[i];
        i = j;
    }
    if (pt_surfmesh_alloc(out, m->nnode, nb) != 0) {
        free(f);
        ptu_mesh_errf(err, errsz, "mesh: out of memory for %d boundary faces", nb);
        return -1;
    }
    memcpy(out->vert, m->node, (size_t)m->nnode * 3 * sizeof *m->node);
    for (int i = 0; i < nb; i++) memcpy(out->tri + 3 * i, f[i].face, sizeof f[i].face);
    free(f);
    return 0;
}
