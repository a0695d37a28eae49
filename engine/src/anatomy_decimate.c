/* Bone meshes decimated to a budget: meshopt_simplify collapses edges by the quadric error
 * metric and keeps the topology, so a closed, manifold part stays one. */
#include "anatomy_decimate.h"

#include <meshoptimizer.h>
#include <stdlib.h>
#include <string.h>

#include "fail.h"
#include "partus/error.h"
#include "trimesh.h"

/* Deviation allowed, relative to the mesh's extent: never the limit for the budgets used here
 * (the pelvis's parts reach theirs 0.4 to 0.6 mm off, under 0.5% of it), so the triangle count
 * decides. */
#define DECIMATE_MAX_RELATIVE_ERROR 0.05f

typedef struct {
    unsigned v[3]; /* the corners, sorted */
    size_t at;     /* index of the triangle's first corner */
} tri_key;

static int key_cmp(const void *pa, const void *pb)
{
    const tri_key *a = pa, *b = pb;
    for (int k = 0; k < 3; k++)
        if (a->v[k] != b->v[k]) return a->v[k] < b->v[k] ? -1 : 1;
    return a->at < b->at ? -1 : a->at > b->at;
}

/* Drops every triangle that has a twin on the same three corners: a collapse may fold a thin
 * part of the surface into a fin of two triangles back to back, which encloses nothing and
 * leaves its edges shared four times. key and twin: room for ni / 3 entries. Returns the index
 * count left. */
static size_t drop_twins(unsigned *idx, size_t ni, tri_key *key, unsigned char *twin)
{
    size_t nt = ni / 3, kept = 0;
    memset(twin, 0, nt);
    for (size_t t = 0; t < nt; t++) {
        unsigned a = idx[3 * t], b = idx[3 * t + 1], c = idx[3 * t + 2], x;
        if (a > b) x = a, a = b, b = x;
        if (b > c) x = b, b = c, c = x;
        if (a > b) x = a, a = b, b = x;
        key[t] = (tri_key){{a, b, c}, 3 * t};
    }
    qsort(key, nt, sizeof *key, key_cmp);
    for (size_t t = 1; t < nt; t++)
        if (!memcmp(key[t].v, key[t - 1].v, sizeof key[t].v)) twin[key[t].at / 3] = twin[key[t - 1].at / 3] = 1;
    for (size_t t = 0; t < nt; t++)
        if (!twin[t]) memmove(&idx[3 * kept++], &idx[3 * t], 3 * sizeof *idx);
    return 3 * kept;
}

int anat_decimate(pt_trimesh *mesh, int target_tri, char *err, size_t errsz)
{
    if (target_tri < 4) return ptu_fail(err, errsz, PT_EINVAL, "decimate: a budget of %d triangles is too small", target_tri);
    if (mesh->ntri <= target_tri) return 0;
    size_t nv = (size_t)mesh->nvert, ni = 3 * (size_t)mesh->ntri;
    float *pos = malloc(sizeof(float) * 3 * nv);
    unsigned *idx = malloc(sizeof(unsigned) * ni), *out = malloc(sizeof(unsigned) * ni);
    int *remap = malloc(sizeof(int) * nv);
    double *vert = malloc(sizeof(double) * 3 * nv);
    int *tri = malloc(sizeof(int) * ni);
    tri_key *key = malloc(sizeof *key * (ni / 3));
    unsigned char *twin = malloc(ni / 3);
    int rc = 0;
    if (!pos || !idx || !out || !remap || !vert || !tri || !key || !twin) {
        rc = ptu_fail(err, errsz, PT_ENOMEM, "decimate: out of memory");
        goto done;
    }
    for (size_t i = 0; i < 3 * nv; i++) pos[i] = (float)mesh->vert[i];
    for (size_t i = 0; i < ni; i++) idx[i] = (unsigned)mesh->tri[i];
    size_t kept = meshopt_simplify(out, idx, ni, pos, nv, 3 * sizeof(float), 3 * (size_t)target_tri,
                                   DECIMATE_MAX_RELATIVE_ERROR, 0, NULL);
    kept = drop_twins(out, kept, key, twin);
    if (kept / 3 < (size_t)(0.9 * target_tri) || kept / 3 > (size_t)target_tri) {
        rc = ptu_fail(err, errsz, PT_EINVAL, "decimate: %zu triangles reached, where %d were asked for", kept / 3,
                      target_tri);
        goto done;
    }
    /* Keep the vertices still used, in their order, at their exact double positions. */
    int n = 0;
    for (size_t i = 0; i < nv; i++) remap[i] = -1;
    for (size_t i = 0; i < kept; i++)
        if (remap[out[i]] < 0) remap[out[i]] = n++;
    for (size_t i = 0; i < nv; i++)
        if (remap[i] >= 0)
            for (int d = 0; d < 3; d++) vert[3 * remap[i] + d] = mesh->vert[3 * i + d];
    for (size_t i = 0; i < kept; i++) tri[i] = remap[out[i]];
    pt_trimesh next = {0};
    if (ptu_trimesh_init(&next, vert, n, tri, (int)(kept / 3), PT_TRIMESH_ACTIVE_EDGE_ANGLE, err, errsz) < 0) {
        rc = PT_EINVAL;
        goto done;
    }
    ptu_trimesh_free(mesh);
    *mesh = next;
done:
    free(pos);
    free(idx);
    free(out);
    free(remap);
    free(vert);
    free(tri);
    free(key);
    free(twin);
    return rc;
}
