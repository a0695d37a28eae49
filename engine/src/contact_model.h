/* The compiled contact part of a model: collision meshes with their trees, the convex shapes of
 * the colliding bodies, the body pairs tested each step, and the layout of the contact state
 * in pt_data (packed manifolds, see contact_step.c). */
#ifndef PARTUS_CONTACT_MODEL_H
#define PARTUS_CONTACT_MODEL_H

#include "anatomy_source.h"
#include "contact_force.h"
#include "contact_spec.h"

typedef struct {
    int body;          /* the body that carries the mesh */
    double pos[3];     /* mesh frame origin in the body frame, m */
    double quat[4];    /* mesh frame orientation in the body frame */
    pt_trimesh mesh;
    pt_bvh bvh;
} pt_contact_mesh;

typedef struct pt_contact_model {
    pt_contact_params params;
    int nmesh;
    pt_contact_mesh *mesh;       /* nmesh */
    int nconvex;
    int *convex_body;            /* nconvex */
    pt_convex *convex;           /* nconvex, shapes in their body frames */
    int npair;
    int *pair_convex;            /* npair, index into convex */
    int *pair_mesh;              /* npair, index into mesh */
    pt_manifold_params *pair_merge; /* npair */
    int cand_cap;                /* candidate triangles per pair and step */
} pt_contact_model;

/* Doubles per pair in pt_data.contact_state: count, then per point pos, normal, depth,
 * local_a, tangent, id. */
#define PT_CONTACT_POINT_STRIDE 14
#define PT_CONTACT_PAIR_STRIDE (1 + PT_MANIFOLD_MAX * PT_CONTACT_POINT_STRIDE)

/* Builds the contact model for m from the spec's section into *out (NULL when the scenario has
 * none), taking the pelves its meshes name from the compile's cache. Returns 0, or -1 with a
 * message in err (a mesh file that does not load, a mesh on a body with nothing to collide
 * with, ...). */
int contact_compile(const pt_model *m, const spec_contact *c, anat_pelves *pelves, pt_contact_model **out, char *err,
                    size_t errsz);
void contact_model_free(pt_contact_model *c);

/* Sizes for the state table and the arena (0 without contact). */
size_t contact_state_len(const pt_model *m); /* doubles: next id, then npair packed manifolds */
size_t contact_force_len(const pt_model *m); /* doubles: npair x PT_MANIFOLD_MAX x 3 */
size_t contact_arena_bytes(const pt_model *m);

#endif
