/* Shared by the tissue generators: the pelvis's bones with their trees for distance queries,
 * curves resampled by arc length, and structured tetrahedral grids mapped through a function
 * of the grid's parameters (optionally closed around the first one). */
#ifndef PARTUS_ANATOMY_TISSUE_GRID_H
#define PARTUS_ANATOMY_TISSUE_GRID_H

#include <stddef.h>

#include "bvh.h"
#include "partus/anatomy_tissue.h"

typedef struct {
    const pt_trimesh *mesh[PTT_PELVIS_NBONE];
    pt_bvh bvh[PTT_PELVIS_NBONE];
} anat_bones;

int anat_bones_init(anat_bones *b, const pt_pelvis *pv, char *err, size_t errsz);
void anat_bones_free(anat_bones *b);

/* Signed distance from p to the nearest bone surface (negative inside a bone), with the closest
 * point and the outward normal there; +INFINITY (and nothing written) when no bone is within max_d. */
double anat_bone_distance(const anat_bones *b, pt_vec3 p, double max_d, pt_vec3 *closest, pt_vec3 *normal);

/* p moved onto the nearest bone surface and then off it by clearance along its normal, with
 * weight 1 up to d_full from the bone falling to 0 at d_max (so a curve stays continuous). */
pt_vec3 anat_snap_to_bone(const anat_bones *b, pt_vec3 p, double clearance, double d_full, double d_max);

/* p, or the point at distance r outside the nearest bone along its normal when p is closer
 * than r to a bone or inside one. */
pt_vec3 anat_push_off_bone(const anat_bones *b, pt_vec3 p, double r);

/* Resamples the polyline p[0..n-1] into q[0..m] at equal arc length (q[0] = p[0], q[m] = p[n-1]). */
void anat_resample(const pt_vec3 *p, int n, pt_vec3 *q, int m);
/* Point at fraction s in [0, 1] of the polyline q[0..m] of equal segments. */
pt_vec3 anat_curve_at(const pt_vec3 *q, int m, double s);

/* A point of the tissue for grid parameters (u, v, w) in [0, 1]^3. */
typedef pt_vec3 (*anat_map_fn)(double u, double v, double w, void *user);

/* An nu x nv x nw grid of cells split into tetrahedra (pt_mesh_box's splits) with node (i, j, k)
 * at map(i/nu, j/nv, k/nw). closed_u joins i = nu onto i = 0 (a ring; nu even for PTT_SPLIT5).
 * The elements are oriented positively; a map that folds the grid is an error. */
int anat_mapped_grid(pt_tetmesh *out, int nu, int nv, int nw, ptt_split split, int closed_u, anat_map_fn map,
                     void *user, char *err, size_t errsz);
/* Index of node (i, j, k) of such a grid. */
int anat_grid_node(int nu, int nv, int closed_u, int i, int j, int k);

/* Appends mesh b to a (b's node indices shifted); b is freed either way. 0 or PT_ENOMEM. */
int anat_tetmesh_append(pt_tetmesh *a, pt_tetmesh *b);

#endif
