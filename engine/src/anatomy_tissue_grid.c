/* Helpers of the tissue generators: bone distance queries, arc-length curves, mapped grids. */
#include "anatomy_tissue_grid.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fail.h"
#include "partus/error.h"

int anat_bones_init(anat_bones *b, const pt_pelvis *pv, char *err, size_t errsz)
{
    memset(b, 0, sizeof *b);
    for (int i = 0; i < PTT_PELVIS_NBONE; i++) {
        b->mesh[i] = pv->bone[i];
        if (!b->mesh[i] || b->mesh[i]->ntri == 0 || ptu_bvh_build(&b->bvh[i], b->mesh[i], err, errsz) < 0) {
            anat_bones_free(b);
            return ptu_fail(err, errsz, PT_EINVAL, "tissue: the pelvis has no mesh for bone %d", i);
        }
    }
    return 0;
}

void anat_bones_free(anat_bones *b)
{
    for (int i = 0; i < PTT_PELVIS_NBONE; i++) ptu_bvh_free(&b->bvh[i]);
    memset(b, 0, sizeof *b);
}

double anat_bone_distance(const anat_bones *b, pt_vec3 p, double max_d, pt_vec3 *closest, pt_vec3 *normal)
{
    double best = INFINITY, q[3];
    ptu_v3_store(q, p);
    for (int i = 0; i < PTT_PELVIS_NBONE; i++) {
        pt_closest c;
        if (ptu_bvh_closest(&b->bvh[i], b->mesh[i], q, fmin(max_d, fabs(best)), &c) < 0) continue;
        pt_vec3 n = ptu_v3_load(c.normal), cp = ptu_v3_load(c.point);
        double s = ptu_v3_dot(ptu_v3_sub(p, cp), n) < 0 ? -c.dist : c.dist;
        if (fabs(s) < fabs(best)) {
            best = s;
            if (closest) *closest = cp;
            if (normal) *normal = n;
        }
    }
    return best;
}

pt_vec3 anat_snap_to_bone(const anat_bones *b, pt_vec3 p, double clearance, double d_full, double d_max)
{
    pt_vec3 c, n;
    double d = anat_bone_distance(b, p, d_max, &c, &n);
    if (!isfinite(d)) return p;
    double w = fabs(d) <= d_full ? 1 : (d_max - fabs(d)) / (d_max - d_full);
    pt_vec3 target = ptu_v3_madd(c, n, clearance);
    return ptu_v3_add(p, ptu_v3_scale(ptu_v3_sub(target, p), w));
}

pt_vec3 anat_push_off_bone(const anat_bones *b, pt_vec3 p, double r)
{
    pt_vec3 c, n;
    double d = anat_bone_distance(b, p, r, &c, &n);
    return d < r ? ptu_v3_madd(c, n, r) : p;
}

void anat_resample(const pt_vec3 *p, int n, pt_vec3 *q, int m)
{
    double total = 0;
    for (int i = 1; i < n; i++) total += ptu_v3_norm(ptu_v3_sub(p[i], p[i - 1]));
    int seg = 1;
    double before = 0; /* arc length at p[seg - 1] */
    for (int k = 0; k <= m; k++) {
        double want = total * k / m;
        double len = ptu_v3_norm(ptu_v3_sub(p[seg], p[seg - 1]));
        while (seg < n - 1 && before + len < want) {
            before += len;
            seg++;
            len = ptu_v3_norm(ptu_v3_sub(p[seg], p[seg - 1]));
        }
        double t = len > 0 ? fmin(1, fmax(0, (want - before) / len)) : 0;
        q[k] = ptu_v3_add(ptu_v3_scale(p[seg - 1], 1 - t), ptu_v3_scale(p[seg], t));
    }
    q[0] = p[0];
    q[m] = p[n - 1];
}

pt_vec3 anat_curve_at(const pt_vec3 *q, int m, double s)
{
    double x = fmin(1, fmax(0, s)) * m;
    int i = (int)floor(x);
    if (i >= m) return q[m];
    double t = x - i;
    return ptu_v3_add(ptu_v3_scale(q[i], 1 - t), ptu_v3_scale(q[i + 1], t));
}

int anat_grid_node(int nu, int nv, int closed_u, int i, int j, int k)
{
    if (closed_u) return (i % nu) + nu * (j + (nv + 1) * k);
    return i + (nu + 1) * (j + (nv + 1) * k);
}

int anat_mapped_grid(pt_tetmesh *out, int nu, int nv, int nw, ptt_split split, int closed_u, anat_map_fn map,
                     void *user, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    if (closed_u && split == PTT_SPLIT5 && nu % 2)
        return ptu_fail(err, errsz, PT_EINVAL, "tissue: a closed grid of 5-tetrahedron cells needs an even count around");
    double lo[3] = {0, 0, 0}, hi[3] = {nu, nv, nw};
    pt_tetmesh g;
    if (pt_mesh_box(&g, lo, hi, nu, nv, nw, split, err, errsz) != 0) return PT_EINVAL;
    int nnode = closed_u ? nu * (nv + 1) * (nw + 1) : g.nnode;
    if (pt_tetmesh_alloc(out, nnode, g.nelem) != 0) {
        pt_tetmesh_free(&g);
        return ptu_fail(err, errsz, PT_ENOMEM, "tissue: out of memory");
    }
    for (int k = 0; k <= nw; k++)
        for (int j = 0; j <= nv; j++)
            for (int i = 0; i < nu + !closed_u; i++) {
                pt_vec3 x = map((double)i / nu, (double)j / nv, (double)k / nw, user);
                ptu_v3_store(out->node + 3 * anat_grid_node(nu, nv, closed_u, i, j, k), x);
            }
    int sign = 0, rc = 0;
    for (int e = 0; e < g.nelem && !rc; e++) {
        int *d = out->elem + 4 * e;
        for (int a = 0; a < 4; a++) {
            int n = g.elem[4 * e + a], i = n % (nu + 1), j = (n / (nu + 1)) % (nv + 1), k = n / ((nu + 1) * (nv + 1));
            d[a] = anat_grid_node(nu, nv, closed_u, i, j, k);
        }
        double v = pt_tet_signed_volume(out->node + 3 * d[0], out->node + 3 * d[1], out->node + 3 * d[2],
                                        out->node + 3 * d[3]);
        int s = v > 0 ? 1 : v < 0 ? -1 : 0;
        if (!sign) sign = s;
        if (s == 0 || s != sign) rc = ptu_fail(err, errsz, PT_EINVAL, "tissue: the mapped grid folds at element %d", e);
    }
    /* The map reverses orientation: swap two corners of every element. */
    for (int e = 0; e < g.nelem && sign < 0; e++) {
        int t = out->elem[4 * e + 1];
        out->elem[4 * e + 1] = out->elem[4 * e + 2];
        out->elem[4 * e + 2] = t;
    }
    pt_tetmesh_free(&g);
    if (!rc && pt_tetmesh_check(out, 1e-6, err, errsz) != 0) rc = PT_EINVAL;
    if (rc) pt_tetmesh_free(out);
    return rc;
}

int anat_tetmesh_append(pt_tetmesh *a, pt_tetmesh *b)
{
    pt_tetmesh c;
    if (pt_tetmesh_alloc(&c, a->nnode + b->nnode, a->nelem + b->nelem) != 0) {
        pt_tetmesh_free(b);
        return PT_ENOMEM;
    }
    memcpy(c.node, a->node, sizeof(double) * 3 * a->nnode);
    memcpy(c.node + 3 * a->nnode, b->node, sizeof(double) * 3 * b->nnode);
    memcpy(c.elem, a->elem, sizeof(int) * 4 * a->nelem);
    for (int i = 0; i < 4 * b->nelem; i++) c.elem[4 * a->nelem + i] = b->elem[i] + a->nnode;
    pt_tetmesh_free(a);
    pt_tetmesh_free(b);
    *a = c;
    return 0;
}
