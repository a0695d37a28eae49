/* Triangle meshes for collision: vertices, outward face normals, the pseudonormals that give a
 * closest point its inside/outside sign, and which edges are sharp enough to act as edges in
 * contact. Built once (allocates); read-only afterwards. */
#ifndef PARTUS_TRIMESH_H
#define PARTUS_TRIMESH_H

#include <stddef.h>

#include "partus/math.h"

/* Edge flag: the edge is a convex crease sharper than the build's threshold, a boundary edge or
 * shared by more than two triangles; contacts on it keep the edge's own normal. */
#define PT_EDGE_ACTIVE 1

typedef struct pt_trimesh {
    int nvert, ntri;
    double *vert;              /* nvert x 3, m, mesh frame */
    int *tri;                  /* ntri x 3, vertex indices, counter-clockwise seen from outside */
    double *tri_normal;        /* ntri x 3, unit outward normal */
    double *vert_normal;       /* nvert x 3, unit angle-weighted pseudonormal */
    double *edge_normal;       /* ntri x 3 x 3, unit pseudonormal of edge e = (tri[e], tri[(e+1)%3]) */
    unsigned char *edge_flags; /* ntri x 3, PT_EDGE_* bits of edge e */
} pt_trimesh;

/* Default crease angle (rad) above which a convex edge is active. */
#define PT_TRIMESH_ACTIVE_EDGE_ANGLE (10.0 * PT_DEG)

/* Builds a mesh from vertex and index arrays (copied). Triangles of zero area are dropped.
 * Returns 0, or a negative PT_E-style code with a message in err for indices out of range,
 * non-finite coordinates or an empty result; *m is then zeroed. */
int ptu_trimesh_init(pt_trimesh *m, const double *vert, int nvert, const int *tri, int ntri,
                     double active_edge_angle, char *err, size_t errsz);
void ptu_trimesh_free(pt_trimesh *m);

/* Wavefront OBJ (v and f records; polygons are fanned; v/vt/vn and negative indices accepted;
 * everything else ignored). Text form and file form. Errors name the line. */
int ptu_trimesh_parse_obj(pt_trimesh *m, const char *text, size_t len, char *err, size_t errsz);
int ptu_trimesh_load_obj(pt_trimesh *m, const char *path, char *err, size_t errsz);

/* Axis-aligned bounds of all vertices. */
void ptu_trimesh_bounds(const pt_trimesh *m, double lo[3], double hi[3]);

/* Procedural meshes (closed unless said otherwise), for tests and benchmarks. */
/* Flat rectangle in the x-z plane at y = 0, normal +y, nx x nz cells of size sx x sz (open). */
int ptu_trimesh_grid(pt_trimesh *m, int nx, int nz, double sx, double sz);
/* Ellipsoid with semi-axes a, b, c (along x, y, z): nseg segments around y, nring rings from
 * pole to pole; 2 * nseg * (nring - 1) triangles. */
int ptu_trimesh_ellipsoid(pt_trimesh *m, double a, double b, double c, int nseg, int nring);
/* A pelvis-like funnel seen from inside: a thick-walled tube around the y axis whose inner radius
 * narrows from r_top at y = +h/2 to r_bottom at y = -h/2, closed as a solid ring (inner wall,
 * outer wall, top and bottom annuli), with nseg segments around and nring rings along y.
 * Inner-wall triangles face the axis. 4 * nseg * nring + 4 * nseg triangles. */
int ptu_trimesh_funnel(pt_trimesh *m, double r_top, double r_bottom, double h, double wall,
                       int nseg, int nring);

#endif
