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

#endif
