/* Tissue displacement snapshots for the frame slot (tissue_frame.h). */
#include "tissue_frame.h"

#include <stdlib.h>
#include <string.h>

int pd_tissue_streamed(const pt_model *m)
{
    int n = pt_tissue_count(m);
    return n < PTP_MAX_TISSUES ? n : PTP_MAX_TISSUES;
}

int pd_tissue_frame_init(pd_tissue_frame *f, const pt_model *m, uint64_t layout)
{
    memset(f, 0, sizeof *f);
    f->layout = layout;
    f->n = pd_tissue_streamed(m);
    for (int i = 0; i < f->n; i++) {
        pt_tissue_info info;
        pt_tissue_get(m, i, &info);
        f->nnode[i] = (uint32_t)info.nnode;
        f->off[i + 1] = f->off[i] + 3 * (size_t)info.nnode;
    }
    f->cap = f->off[f->n];
    f->disp = calloc(f->cap + 1, sizeof *f->disp);
    return f->disp ? 0 : -1;
}

void pd_tissue_frame_fill(pd_tissue_frame *f, const pt_model *m, const pt_data *d)
{
    for (int i = 0; i < f->n; i++)
        memcpy(f->disp + f->off[i], pt_tissue_displacement(m, d, i), sizeof *f->disp * (f->off[i + 1] - f->off[i]));
}

int pd_tissue_frame_copy(pd_tissue_frame *dst, const pd_tissue_frame *src)
{
    size_t need = src->off[src->n];
    if (need > dst->cap || !dst->disp) {
        double *p = realloc(dst->disp, sizeof *p * (need + 1));
        if (!p) return -1;
        dst->disp = p;
        dst->cap = need;
    }
    dst->n = src->n;
    dst->layout = src->layout;
    memcpy(dst->nnode, src->nnode, sizeof dst->nnode);
    memcpy(dst->off, src->off, sizeof dst->off);
    memcpy(dst->disp, src->disp, sizeof *dst->disp * need);
    return 0;
}

void pd_tissue_frame_free(pd_tissue_frame *f)
{
    free(f->disp);
    memset(f, 0, sizeof *f);
}
