/* pt_anatomy_tissue: builds the bones' trees, runs the generator of the kind, keeps the
 * attachment nodes that lie near bone, and checks that no node lies in or against a bone. */
#include "partus/anatomy_tissue.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "anatomy_tissue_kinds.h"
#include "fail.h"
#include "partus/error.h"

static const char *const kind_names[PTT_TISSUE_NKIND] = {"pelvic_floor", "sacrospinous", "cervix"};

int pt_tissue_kind_from_name(const char *name)
{
    for (int k = 0; name && k < PTT_TISSUE_NKIND; k++)
        if (strcmp(name, kind_names[k]) == 0) return k;
    return PT_ENOENT;
}

const char *pt_tissue_kind_name(int kind) { return kind >= 0 && kind < PTT_TISSUE_NKIND ? kind_names[kind] : NULL; }

static int cmp_int(const void *a, const void *b) { return (*(const int *)a > *(const int *)b) - (*(const int *)a < *(const int *)b); }

/* The generators number nodes along their grids, so an element's corners lie far apart in
 * memory and, on two threads, often in the other thread's share of the nodes. A full-resolution
 * mesh (megabytes of element data) steps 1.3 to 1.9 times as fast renumbered on two threads. A
 * coarse one fits in a core's cache, runs no faster renumbered, and keeps its numbering, so that
 * its runs replay as before. */
static int renumber(pt_tetmesh *mesh, int *cand, int ncand, char *err, size_t errsz)
{
    int *map = malloc(((size_t)mesh->nnode + 1) * sizeof *map);
    if (!map || pt_tetmesh_reorder(mesh, map) != 0) {
        free(map);
        return ptu_fail(err, errsz, PT_ENOMEM, "tissue: out of memory renumbering %d nodes", mesh->nnode);
    }
    for (int i = 0; i < ncand; i++) cand[i] = map[cand[i]];
    free(map);
    return 0;
}

int pt_anatomy_tissue(const pt_pelvis *pv, int kind, int full_resolution, pt_tetmesh *mesh, int **fixed, int *nfixed,
                      char *err, size_t errsz)
{
    memset(mesh, 0, sizeof *mesh);
    *fixed = NULL;
    *nfixed = 0;
    if (!pt_tissue_kind_name(kind)) return ptu_fail(err, errsz, PT_EINVAL, "tissue: unknown kind %d", kind);
    anat_bones b;
    int rc = anat_bones_init(&b, pv, err, errsz);
    if (rc) return rc;
    int *cand = NULL, ncand = 0;
    switch (kind) {
    case PTT_TISSUE_PELVIC_FLOOR: rc = anat_pelvic_floor(pv, &b, full_resolution, mesh, &cand, &ncand, err, errsz); break;
    case PTT_TISSUE_SACROSPINOUS: rc = anat_sacrospinous(pv, &b, full_resolution, mesh, &cand, &ncand, err, errsz); break;
    default: rc = anat_cervix(pv, &b, full_resolution, mesh, &cand, &ncand, err, errsz); break;
    }
    for (int i = 0; !rc && i < mesh->nnode; i++) {
        pt_vec3 p = ptu_v3_load(mesh->node + 3 * i);
        double d = anat_bone_distance(&b, p, PT_TISSUE_FIX_DISTANCE_M, NULL, NULL);
        if (d < PT_TISSUE_CLEARANCE_M)
            rc = ptu_fail(err, errsz, PT_ERANGE,
                          "%s: node %d at (%.1f, %.1f, %.1f) cm is %.1f mm %s a bone; this pelvis leaves no room for it",
                          kind_names[kind], i, 100 * p.x, 100 * p.y, 100 * p.z, 1e3 * fabs(d), d < 0 ? "inside" : "from");
    }
    if (!rc && full_resolution) rc = renumber(mesh, cand, ncand, err, errsz);
    int n = 0;
    for (int i = 0; !rc && i < ncand; i++) {
        double d = kind == PTT_TISSUE_CERVIX
                       ? 0
                       : anat_bone_distance(&b, ptu_v3_load(mesh->node + 3 * cand[i]), PT_TISSUE_FIX_DISTANCE_M, NULL, NULL);
        if (d <= PT_TISSUE_FIX_DISTANCE_M) cand[n++] = cand[i];
    }
    anat_bones_free(&b);
    if (!rc && n == 0) rc = ptu_fail(err, errsz, PT_ERANGE, "%s: no attachment node lies near bone", kind_names[kind]);
    if (rc) {
        free(cand);
        pt_tetmesh_free(mesh);
        return rc;
    }
    qsort(cand, (size_t)n, sizeof *cand, cmp_int);
    /* A node listed twice (a corner of two attachment edges) is held once. */
    int m = 0;
    for (int i = 0; i < n; i++)
        if (m == 0 || cand[i] != cand[m - 1]) cand[m++] = cand[i];
    *fixed = cand;
    *nfixed = m;
    return 0;
}
