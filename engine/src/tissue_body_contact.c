/* Per-body contact of a soft tissue with the fetal bodies (partus/tissue.h): the contact blocks
 * of pt_data.tissue_contact read one body at a time. */
#include "partus/tissue.h"
#include "partus/error.h"
#include "tissue_model.h"

#include <string.h>

int pt_tissue_body_count(const pt_model *m, int i)
{
    if (i < 0 || i >= pt_tissue_count(m)) return 0;
    return m->tissues->tissue[i].nbody;
}

int pt_tissue_body_contact_get(const pt_model *m, const pt_data *d, int i, int j, pt_tissue_body_contact *out)
{
    if (j < 0 || j >= pt_tissue_body_count(m, i)) return PT_ERANGE;
    const pt_tissue *t = &m->tissues->tissue[i];
    const double *c = &d->tissue_contact[(size_t)(t->contact_adr + j) * PT_TISSUE_CONTACT_STRIDE];
    out->body = t->body[j];
    memcpy(out->force, c, 3 * sizeof(double));
    out->mass = c[6];
    memcpy(out->centroid, c + 7, 3 * sizeof(double));
    return PT_OK;
}
