/* The displacements of a scene's soft tissues at one published state: sized once from the
 * model when a scenario loads, filled by the sim thread without allocating, copied by the
 * network thread. Tissue i of the model is streamed as tissue id i (at most PTP_MAX_TISSUES). */
#ifndef PARTUSD_TISSUE_FRAME_H
#define PARTUSD_TISSUE_FRAME_H

#include "partus/partus.h"
#include "partus/proto_frame.h"

#include <stddef.h>
#include <stdint.h>

typedef struct {
    int n;                              /* tissues streamed */
    uint32_t nnode[PTP_MAX_TISSUES];
    size_t off[PTP_MAX_TISSUES + 1];    /* where tissue i starts in disp (doubles) */
    double *disp;                       /* nnode x 3 per tissue, m */
    size_t cap;                         /* doubles allocated */
    uint64_t layout;                    /* changes whenever the model (its tissues) changes */
} pd_tissue_frame;

/* Tissues of m that are streamed (the first PTP_MAX_TISSUES). */
int pd_tissue_streamed(const pt_model *m);
/* Sizes f for the tissues of m (zeroed displacements). 0, or -1 when out of memory. */
int pd_tissue_frame_init(pd_tissue_frame *f, const pt_model *m, uint64_t layout);
/* The current displacements of d (no allocation). */
void pd_tissue_frame_fill(pd_tissue_frame *f, const pt_model *m, const pt_data *d);
/* dst = src, growing dst when needed. 0, or -1 when out of memory (dst unchanged). */
int pd_tissue_frame_copy(pd_tissue_frame *dst, const pd_tissue_frame *src);
void pd_tissue_frame_free(pd_tissue_frame *f);

#endif
