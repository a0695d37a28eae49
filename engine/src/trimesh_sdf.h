/* A signed distance field of a closed mesh sampled on a regular grid (mesh frame), built once.
 * Queries allocate nothing. */
#ifndef PARTUS_TRIMESH_SDF_H
#define PARTUS_TRIMESH_SDF_H

#include "bvh.h"

typedef struct pt_sdf {
    int n[3];      /* grid points along x, y, z */
    double lo[3];  /* first grid point, m */
    double h;      /* spacing, m */
    float *d;      /* n[0] n[1] n[2] signed distances (m, negative inside), x fastest */
} pt_sdf;

/* Samples the mesh's signed distance (closest point, side from the pseudonormals) every h metres
 * over its bounds grown by 2 h. Returns 0, or -1 with a message in err. */
int ptu_sdf_build(pt_sdf *s, const pt_trimesh *m, const pt_bvh *b, double h, char *err, size_t errsz);
void ptu_sdf_free(pt_sdf *s);

/* A lower bound on the signed distance at p (mesh frame), from the nearest grid point and the
 * field's slope of at most 1: positive means p is certainly outside. +INFINITY beyond the grid
 * (which lies wholly outside the mesh). */
double ptu_sdf_lower_bound(const pt_sdf *s, const double p[3]);

/* Trilinear interpolation of the field at p; +INFINITY beyond the grid. */
double ptu_sdf_sample(const pt_sdf *s, const double p[3]);

#endif
