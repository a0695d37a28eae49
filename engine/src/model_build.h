/* Parts of pt_compile that derive tables from the compiled bodies and bushings. */
#ifndef PARTUS_MODEL_BUILD_H
#define PARTUS_MODEL_BUILD_H

#include "partus/model.h"

/* Runtime parameter descriptors and defaults; bushing_p holds nbushing blocks of
 * PT_BUSHING_NPARAM SI values, labour_p PT_LABOUR_NPARAM values (NULL without a labour
 * section). Returns -1 when out of memory. */
int model_build_params(pt_model *m, const double *bushing_p, const double *labour_p);

/* Arena size and layout hash. */
void model_build_layout(pt_model *m);

#endif
