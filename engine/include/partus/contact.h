/* Contacts of the last step, for metrics and the viewer (pelvis frame). A contact is one point
 * of the manifold between a convex body (a) and a collision mesh on another body (b). */
#ifndef PARTUS_CONTACT_H
#define PARTUS_CONTACT_H

#include "partus/model.h"
#include "partus/data.h"

typedef struct {
    int body_a;        /* the body whose convex shape touches */
    int body_b;        /* the body that carries the mesh */
    int id;            /* stays the same while the point persists from step to step */
    double pos[3];     /* m, midway between the surfaces */
    double normal[3];  /* unit, from b towards a */
    double depth;      /* m, penetration */
    double force[3];   /* N, on a (b receives the opposite) */
} pt_contact;

/* Number of contact points after the last step (0 for a model without contact). */
int pt_contact_count(const pt_model *m, const pt_data *d);

/* Contact i (0 <= i < pt_contact_count); PT_ERANGE when i is out of range. */
int pt_contact_get(const pt_model *m, const pt_data *d, int i, pt_contact *out);

/* Whether body a collides with a collision mesh that body b carries (1) or not (0). */
int pt_contact_pair_exists(const pt_model *m, int a, int b);

/* The total force on body a from the meshes that body b carries, over the last step (N, pelvis
 * frame, summed over the points of every such pair); returns the number of points summed, 0 with
 * f zero when they do not touch. */
int pt_contact_force_between(const pt_model *m, const pt_data *d, int a, int b, double f[3]);

/* The collision meshes of the model (the contact section's meshes), for export and the viewer.
 * Vertices are in the mesh frame, which sits at pos, quat in the frame of the body carrying it. */
typedef struct {
    int body;
    double pos[3], quat[4];
    int nvert, ntri;
    const double *vert;     /* nvert x 3, m */
    const int *tri;         /* ntri x 3, counter-clockwise seen from outside */
} pt_contact_mesh_info;

int pt_contact_mesh_count(const pt_model *m);
/* Mesh i (0 <= i < pt_contact_mesh_count); PT_ERANGE otherwise. Pointers live with the model. */
int pt_contact_mesh_get(const pt_model *m, int i, pt_contact_mesh_info *out);

#endif
