/* Contact manifolds: raw contacts of one body pair clustered into at most PT_MANIFOLD_MAX points,
 * seeded by the previous step's points so that ids, friction state and positions persist. */
#ifndef PARTUS_CONTACT_MANIFOLD_H
#define PARTUS_CONTACT_MANIFOLD_H

#include "contact_narrow.h"

#define PT_MANIFOLD_MAX 16
#define PT_MANIFOLD_RAW_MAX 512 /* raw contacts considered per pair */

typedef struct {
    pt_vec3 pos;     /* world, m */
    pt_vec3 normal;  /* unit, world, from body b (the mesh) towards body a (the convex) */
    double depth;    /* m */
    pt_vec3 local_a; /* pos in body a's frame, to recognise the point next step */
    pt_vec3 tangent; /* stretch of the stick spring, world, m (integration state) */
    int id;          /* persists while the point does; ids are never reused within a run */
} pt_manifold_point;

typedef struct {
    int n;
    pt_manifold_point pt[PT_MANIFOLD_MAX];
} pt_manifold;

/* Clustering scale: raw contacts closer than radius (m) whose normals agree within acos(cos_angle)
 * are one point. Edge and vertex contacts on smooth features count only where no face or
 * sharp-feature contact covers them, so a body on a tessellated surface feels the faces, not
 * the seams. */
typedef struct {
    double radius;
    double cos_angle;
} pt_manifold_params;

/* Builds *out from raw contacts already in the world frame (raw[i].pos, .normal, .face). Body a's
 * pose (pos_a, quat_a) places the points of *prev (NULL or empty for none; not out itself) that
 * seed this step's clusters. *next_id supplies fresh ids. Allocates nothing. */
void ptu_manifold_build(const pt_contact_raw *raw, int nraw, const pt_manifold_params *p, const pt_manifold *prev,
                        pt_vec3 pos_a, pt_quat quat_a, int *next_id, pt_manifold *out);

#endif
