/* Narrow phase: a placed convex shape against the candidate triangles of a mesh, by libccd's
 * Minkowski portal refinement (which allocates nothing) per triangle, with the exact face
 * normal and depth when the deepest point lies over the triangle. */
#ifndef PARTUS_CONTACT_NARROW_H
#define PARTUS_CONTACT_NARROW_H

#include "bvh.h"
#include "contact_shape.h"

typedef struct {
    pt_vec3 pos;    /* contact point midway between the two surfaces, mesh frame */
    pt_vec3 normal; /* unit, from the mesh towards the convex: the direction that separates it */
    double depth;   /* penetration along normal, m; down to -margin for a contact about to happen */
    int tri;        /* triangle */
    int feature;    /* PT_FEATURE_* of the triangle that carries the contact */
    double weight;  /* depth of the shape grown by the margin, > 0: depth-like weight for clustering */
    int active;     /* 0 for an edge or vertex contact on a smooth (inactive) feature */
    pt_vec3 face;   /* unit outward normal of the triangle, mesh frame */
} pt_contact_raw;

/* Contacts of convex c (placed in the mesh frame) with mesh m: where c grown by c->margin
 * penetrates, so that gaps up to the margin come out as negative depths (speculative contacts
 * that catch a fast body before it passes a surface within one step). cand is scratch for
 * cand_cap triangle indices; out receives at most cap contacts. Returns the number written;
 * *truncated (if not NULL) is set when candidates or contacts did not fit. Allocates nothing. */
int ptu_collide_convex_mesh(const pt_convex_pose *c, const pt_trimesh *m, const pt_bvh *b, int *cand, int cand_cap,
                            pt_contact_raw *out, int cap, int *truncated);

#endif
