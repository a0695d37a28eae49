/* The compiled soft tissues of a model: each tissue's TLED model, its reference mesh and
 * boundary (what the viewer draws), the bodies it touches, and where its nodes sit in the
 * concatenated tissue arrays of pt_data (tissue_u and the rest, state_fields.h). */
#ifndef PARTUS_TISSUE_MODEL_H
#define PARTUS_TISSUE_MODEL_H

#include "anatomy_source.h"
#include "contact_shape.h"
#include "partus/model.h"
#include "partus/tled.h"
#include "spec_tissue.h"

/* Runtime parameters of a tissue, in this order in pt_data.param from its param_adr. */
enum ptt_tissue_param { PT_TP_BULK, PT_TP_SHEAR, PT_TP_DAMPING, PT_TP_FRICTION, PT_TISSUE_NPARAM };

/* Per contact body, the doubles of pt_data.tissue_contact: the tissue's mean force (3) and torque
 * about the centre of mass (3) over the last step, the nodal mass in contact (1, kg) and the
 * centroid of those nodes (3, world), which the next rigid step carries implicitly. */
#define PT_TISSUE_CONTACT_STRIDE 10

typedef struct {
    char name[PT_NAME_LEN];
    pt_tetmesh mesh;          /* reference configuration, pelvis frame */
    pt_surfmesh surface;      /* boundary triangles of mesh (node indices of the mesh) */
    pt_tled_model tled;
    int node_adr;             /* first node in the concatenated tissue arrays */
    int elem_adr;             /* first element */
    int nbody;                /* bodies the tissue touches */
    int body[PT_TISSUE_MAX_BODY];
    pt_convex convex[PT_TISSUE_MAX_BODY]; /* their shapes, body frame */
    int contact_adr;          /* first contact block (of nbody) in pt_data.tissue_contact */
    double wave_sq;           /* K + 4G/3 as compiled, Pa: the runtime step scales with it */
    double friction;          /* as compiled, the default of its runtime parameter */
    int param_adr;            /* first of PT_TISSUE_NPARAM slots in pt_data.param */
} pt_tissue;

typedef struct pt_tissue_model {
    int ntissue;
    pt_tissue *tissue;
    int nnode, nelem, ncontact; /* totals */
} pt_tissue_model;

/* Builds every tissue of the spec for m (bodies already compiled), taking the pelves they grow
 * around from the compile's cache. *out is NULL when there are none. Returns 0, or -1 with a
 * message naming the tissue. */
int tissue_compile(const pt_model *m, const spec_tissue *t, int ntissue, anat_pelves *pelves, pt_tissue_model **out,
                   char *err, size_t errsz);
void tissue_model_free(pt_tissue_model *tm);

/* Sizes for the state table and the arena (0 without tissues). */
size_t tissue_node_len(const pt_model *m);    /* nodes in all tissues */
size_t tissue_elem_len(const pt_model *m);    /* elements in all tissues */
size_t tissue_contact_len(const pt_model *m); /* doubles of pt_data.tissue_contact */
size_t tissue_clock_len(const pt_model *m);   /* doubles of pt_data.tissue_clock */
size_t tissue_arena_bytes(const pt_model *m);

/* The doubles of pt_data.tissue_clock per tissue: substep h, time, substeps, rollbacks, the
 * largest frequency last estimated over sqrt(K + 4G/3) (tissue_step.c) and when the next
 * estimate is due. */
#define PT_TISSUE_CLOCK_STRIDE 6

#endif
