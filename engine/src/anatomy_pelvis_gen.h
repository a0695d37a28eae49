/* Geometry of the procedural pelvis: four bones swept along anatomical paths placed from
 * pelvimetry, built in a standing frame (+y superior, +z anterior, +x left) with the inlet
 * inclined PELVIS_GEN_INCLINATION_DEG to the horizontal. */
#ifndef PARTUS_ANATOMY_PELVIS_GEN_H
#define PARTUS_ANATOMY_PELVIS_GEN_H

#include <stddef.h>

#include "partus/anatomy.h"

/* Inlet plane to horizontal when standing: 55-60 degrees in the obstetric texts. */
#define PELVIS_GEN_INCLINATION_DEG 60.0

/* Builds the bones of pv (allocated by the caller) from the geometric targets g.
 * Returns 0, or a negative PT_E code with a message in err. */
int anat_pelvis_build(const pt_pelvimetry *g, pt_pelvis *pv, char *err, size_t errsz);

#endif
