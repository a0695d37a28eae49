/* Tissue nodes that the anatomy holds to a moving bone (the sacrum, the coccyx) are left free.
 * Held to it, rigidly or by a stiff spring, such a node is carried by the bone through the
 * neighbours that the fetal head presses in place when the head pushes the bone back, and their
 * elements are crushed: the ROT scene then rolled back every step from 128 s on. Free, the
 * levator's coccygeal end (the anococcygeal raphe, itself soft) is held through the rest of its
 * rim. */
#ifndef PARTUS_TISSUE_ATTACH_H
#define PARTUS_TISSUE_ATTACH_H

#include "tissue_model.h"

/* Frees every fixed node of t whose nearest collision mesh of the model, within
 * PT_TISSUE_FIX_DISTANCE_M plus a millimetre, is carried by a moving body. */
void tissue_attach_resolve(const pt_model *m, pt_tissue *t);

#endif
