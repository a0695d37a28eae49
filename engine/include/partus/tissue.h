/* Soft tissues of a scene (the scenario's "tissues"), for metrics, export and the viewer.
 * Positions are in the pelvis frame, m; a node's current position is its reference position
 * plus its displacement. */
#ifndef PARTUS_TISSUE_H
#define PARTUS_TISSUE_H

#include "partus/model.h"
#include "partus/data.h"

typedef struct {
    const char *name;
    int nnode, nelem;
    const double *x0;       /* nnode x 3, reference positions */
    const int *elem;        /* nelem x 4, node indices */
    int ntri;
    const int *tri;         /* ntri x 3, boundary triangles (node indices), counter-clockwise outside */
    int nfixed;             /* nodes held to bone */
    double dt_substep;      /* s, the compiled stable TLED substep (after mass scaling) */
    double mass_scale;      /* density factor of mass scaling (1: none) */
} pt_tissue_info;

/* Number of tissues (0 for a model without them). */
int pt_tissue_count(const pt_model *m);

/* Index of the tissue with this name, or -1. */
int pt_tissue_index(const pt_model *m, const char *name);

/* Tissue i; PT_ERANGE when i is out of range. The pointers live as long as the model. */
int pt_tissue_get(const pt_model *m, int i, pt_tissue_info *out);

/* Displacements of tissue i's nodes (nnode x 3, m), NULL when i is out of range. */
const double *pt_tissue_displacement(const pt_model *m, const pt_data *d, int i);

/* What tissue i did in the last step: the total force it exerts on the fetal bodies (N, world),
 * the nodes in contact with them at the end of the step, and its substeps so far. */
typedef struct {
    double force[3];
    double contact_mass;    /* kg of nodal mass in contact */
    long substeps;
    int rollbacks;
    double substep;         /* s, the last step's TLED substep */
    double max_frequency;   /* rad/s, the largest natural frequency last estimated, which the
                             * substep keeps within 0.9 of 2 / max_frequency */
} pt_tissue_status;
int pt_tissue_status_get(const pt_model *m, const pt_data *d, int i, pt_tissue_status *out);

/* What tissue i did to the j-th fetal body it touches (0 <= j < pt_tissue_body_count) in the
 * last step: the force on that body (N, world), the nodal mass in contact with it at the end of
 * the step (kg; 0 when none was) and the centroid of those nodes (m, world; meaningful only when
 * mass > 0). */
typedef struct {
    int body;
    double force[3];
    double mass;
    double centroid[3];
} pt_tissue_body_contact;
int pt_tissue_body_count(const pt_model *m, int i); /* 0 when i is out of range */
int pt_tissue_body_contact_get(const pt_model *m, const pt_data *d, int i, int j, pt_tissue_body_contact *out);

/* Largest principal stretch (sqrt of the largest eigenvalue of C = F^T F) over tissue i's
 * elements, and the element that has it; 1 at rest. Computed on demand, O(elements). */
double pt_tissue_max_stretch(const pt_model *m, const pt_data *d, int i, int *elem);

/* How many of tissue i's elements are inverted now (volume ratio J <= 0.01: crushed flat or
 * through themselves, which the step allows and pushes back against); -1 when i is out of range.
 * Computed on demand, O(elements). */
int pt_tissue_inverted_elements(const pt_model *m, const pt_data *d, int i);

/* Both of the above in one pass over the elements: the largest stretch, its element and the
 * inverted elements of tissue i; PT_ERANGE when i is out of range. */
typedef struct {
    double max_stretch;
    int max_stretch_elem;
    int inverted;
} pt_tissue_strain;
int pt_tissue_strain_get(const pt_model *m, const pt_data *d, int i, pt_tissue_strain *out);

#endif
