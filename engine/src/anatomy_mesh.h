/* Mesh helpers shared by the anatomy builders: a growable vertex/triangle builder, welding of
 * coincident vertices, rigid transforms, closedness and orientation checks, mass properties of
 * a closed mesh, and ray casts used by the pelvimetry. All of them allocate or run offline. */
#ifndef PARTUS_ANATOMY_MESH_H
#define PARTUS_ANATOMY_MESH_H

#include <stddef.h>

#include "trimesh.h"

typedef struct {
    double *v; /* nv x 3 */
    int *t;    /* nt x 3 */
    int nv, nt, capv, capt;
    int failed; /* an allocation failed; further additions are ignored */
} anat_builder;

void anat_builder_free(anat_builder *b);
int anat_add_vert(anat_builder *b, pt_vec3 p);
void anat_add_tri(anat_builder *b, int i, int j, int k);
/* Appends every vertex and triangle of another builder. */
void anat_append(anat_builder *b, const anat_builder *o);
/* Builds the trimesh from the builder (which is then freed). */
int anat_finish(anat_builder *b, pt_trimesh *m, char *err, size_t errsz);

/* Merges vertices closer than tol (m) in place and drops triangles that collapse;
 * returns the new vertex count (*nt updated), or -1 when out of memory. */
int anat_weld(double *v, int nv, int *t, int *nt, double tol);

/* Edges used by exactly one triangle, and by more than two or twice in the same direction. */
void anat_edge_defects(const pt_trimesh *m, int *boundary, int *nonmanifold);

/* Enclosed volume, centroid and inertia about the centroid (row-major 3x3, unit density)
 * by the divergence theorem; positive volume means outward-oriented triangles. */
double anat_volume(const pt_trimesh *m);
void anat_mass_properties(const pt_trimesh *m, double *volume, pt_vec3 *centroid, double inertia[9]);

/* Smallest t >= 0 with o + t d on the mesh (d need not be unit); returns 0 or -1 for no hit. */
int anat_ray_first(const pt_trimesh *m, pt_vec3 o, pt_vec3 d, double *t);

/* Applies p' = R p + t (R row-major 3x3) and rebuilds normals; returns 0 or a negative code. */
int anat_transform(pt_trimesh *m, const double R[9], pt_vec3 t, char *err, size_t errsz);

/* Largest distance of any vertex outside the plane of any triangle (m): 0 for a convex mesh. */
double anat_convexity_excess(const pt_trimesh *m);

#endif
