/* The check that a tissue and the bodies it touches start apart. */
#ifndef PARTUS_TISSUE_OVERLAP_H
#define PARTUS_TISSUE_OVERLAP_H

#include <stddef.h>

#include "tissue_model.h"

/* How deep a tissue node may start inside a body it touches: the first projection moves it out
 * within one step, which a millimetre allows at the labour scenes' 2 ms step. */
#define TISSUE_START_OVERLAP_M 0.001

/* 0 when no node of tissue t at rest lies deeper than TISSUE_START_OVERLAP_M inside one of its
 * bodies at the model's initial pose; else -1 with a message naming the body, the nodes and how
 * deep. Allocates a copy of the nodes. */
int tissue_check_start(const pt_model *m, const pt_tissue *t, char *err, size_t errsz);

#endif
