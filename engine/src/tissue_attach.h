/* Tissue nodes held to a moving bone (the sacrum, the coccyx): which fixed nodes follow which
 * body, and where they are at a pose of that body. */
#ifndef PARTUS_TISSUE_ATTACH_H
#define PARTUS_TISSUE_ATTACH_H

#include "tissue_model.h"

/* Finds, for each fixed node of t, the nearest collision mesh of the model within
 * PT_TISSUE_FIX_DISTANCE_M plus a millimetre; a node whose mesh is carried by a moving body
 * follows that body from then on. Fills t->nattach and its arrays. Returns 0 or -1 (out of
 * memory, message in err). */
int tissue_attach_resolve(const pt_model *m, pt_tissue *t, char *err, size_t errsz);

/* Writes into dvalue (a copy of t->tled.dvalue) the displacement of every attached node that
 * puts it where its body, at position com and orientation q for attached body k, carries it. */
void tissue_attach_place(const pt_tissue *t, int k, pt_vec3 com, pt_quat q, double *dvalue);

#endif
