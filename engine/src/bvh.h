/* Axis-aligned bounding-box tree over the triangles of a mesh. Built once when a model compiles
 * (allocates); queries allocate nothing and write into buffers the caller provides. */
#ifndef PARTUS_BVH_H
#define PARTUS_BVH_H

#include "trimesh.h"

#define PT_BVH_LEAF_SIZE 4
#define PT_BVH_MAX_DEPTH 64

typedef struct {
    double lo[3], hi[3];
    int first; /* leaf: first slot in prim[]; inner node: index of the left child (right = first + 1) */
    int count; /* leaf: number of triangles (> 0); inner node: 0 */
} pt_bvh_node;

typedef struct pt_bvh {
    int nnode;
    pt_bvh_node *node; /* nnode, node 0 the root */
    int nprim;
    int *prim;         /* nprim triangle indices, grouped by leaf */
} pt_bvh;

/* Closest point on a mesh to a query point. */
typedef struct {
    int tri;          /* triangle index, -1 when nothing lies within the search radius */
    double point[3];  /* closest point, mesh frame */
    double dist;      /* unsigned distance, m */
    int feature;      /* PT_FEATURE_* of the triangle that holds the closest point */
    double normal[3]; /* pseudonormal of that feature: outward, so sign(dot(p - point, normal)) is the side */
} pt_closest;

/* Triangle features: the face, edge e (vertices e, e+1) or vertex v. */
enum { PT_FEATURE_FACE = 0, PT_FEATURE_EDGE0 = 1, PT_FEATURE_VERT0 = 4 };

/* Builds the tree (binned surface-area heuristic). Returns 0, or -1 with a message in err. */
int ptu_bvh_build(pt_bvh *b, const pt_trimesh *m, char *err, size_t errsz);
void ptu_bvh_free(pt_bvh *b);

/* Triangles of m whose boxes overlap the box [lo, hi] (mesh frame), in tree order. Writes at most
 * cap indices into out and returns how many overlap in all (more than cap: out is truncated). */
int ptu_bvh_query(const pt_bvh *b, const pt_trimesh *m, const double lo[3], const double hi[3], int *out, int cap);

/* The same, keeping only what also comes within radius of center: the box [lo, hi] and a
 * sphere that both bound a body prune more than either alone. */
int ptu_bvh_query_bounded(const pt_bvh *b, const pt_trimesh *m, const double lo[3], const double hi[3],
                          const double center[3], double radius, int *out, int cap);

/* Closest point on the mesh to p within max_dist (m); fills *out, returns out->tri. */
int ptu_bvh_closest(const pt_bvh *b, const pt_trimesh *m, const double p[3], double max_dist, pt_closest *out);

/* Closest point on triangle abc to p and the feature that holds it (PT_FEATURE_*). */
pt_vec3 ptu_closest_on_triangle(pt_vec3 p, pt_vec3 a, pt_vec3 b, pt_vec3 c, int *feature);

#endif
