/* The soft-tissue stage of pt_step. The rigid step first carries last step's tissue forces on
 * each body, with the nodal mass pressed on it as mass it carries (implicit, so a body lighter
 * than the tissue it pushes does not chatter); then every tissue advances by TLED substeps,
 * and after each substep the nodes inside a body are projected onto its surface at its pose of
 * that instant (the step's motion interpolated). The mean force those projections imply is what
 * the body feels in the next step. */
#ifndef PARTUS_TISSUE_STEP_H
#define PARTUS_TISSUE_STEP_H

#include "contact_tissue.h"
#include "rigid_system.h"
#include "tissue_model.h"

/* Adds the tissue wrenches of the last step and the carried nodal mass to the system. */
void tissue_couple(rigid_system *s);

/* Saves the body poses before the rigid solve (arena); tissue_advance interpolates from them. */
double *tissue_poses_before(const pt_model *m, pt_data *d);

/* How tissue_advance treats the bodies: not at all; projecting the nodes out of them, where a
 * projection that crushes an element (to a volume ratio of min_jacobian or below) fails the
 * advance; the same, except that elements with a corner held to bone may be crushed; or
 * projecting them without the check, for the tissue relaxing against bodies stopped after a
 * refused step (step.c). */
enum { TISSUE_NO_CONTACT = 0, TISSUE_CONTACT = 1, TISSUE_CONTACT_YIELDING = 2, TISSUE_CONTACT_UNCHECKED = 3 };
#define TISSUE_CRUSHED 1
/* Steps after a refused crush in which the tissue held to bone yields (step.c). */
#define TISSUE_YIELD_STEPS 10

/* Advances every tissue over the step m->dt that the bodies have just taken from pose0 (as
 * saved above; NULL: bodies standing where they are), treating the bodies as contact says.
 * Returns 0, TISSUE_CRUSHED when a projection crushed an element that was not crushed at the
 * start of the step, or -1 when a value blew up (for either, the caller rolls the whole step
 * back). No allocation. */
int tissue_advance(const pt_model *m, pt_data *d, const double *pose0, int contact);

/* The j-th body tissue t touches, as the projection sees it, with its centre of mass at com and
 * its frame turned by q, at rest (no surface velocity). */
pt_tissue_body tissue_body_posed(const pt_model *m, const pt_tissue *t, int j, pt_vec3 com, pt_quat q);

/* Stops (zero velocity) every tissue node and every body a tissue touches: the recovery after a
 * rolled-back step. */
void tissue_stop(const pt_model *m, pt_data *d);

/* Makes every tissue estimate its largest frequency again at its next advance: after a rolled-back
 * step, whose cause may be a tissue stiffened faster than the estimates followed. */
void tissue_estimate_now(const pt_model *m, pt_data *d);

#endif
