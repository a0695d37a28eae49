/* A tissue that starts inside a body is projected out of it in the first step, all at once: a
 * cervix ring generated 7 mm into the fetal head was stretched 79 times over with 26 elements
 * inverted, and every later step was refused. Such a scene is refused when it is compiled, with
 * what overlaps and by how much. */
#include "tissue_overlap.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contact_tissue.h"
#include "tissue_step.h"

int tissue_check_start(const pt_model *m, const pt_tissue *t, char *err, size_t errsz)
{
    const pt_tled_model *tl = &t->tled;
    size_t n3 = 3 * (size_t)tl->nnode;
    double *x = malloc(sizeof(double) * (n3 ? n3 : 1));
    if (!x) {
        snprintf(err, errsz, "tissue '%s': out of memory", t->name);
        return -1;
    }
    int rc = 0;
    for (int j = 0; j < t->nbody && !rc; j++) {
        int b = t->body[j];
        pt_tissue_body tb =
            tissue_body_posed(m, t, j, ptu_v3_load(&m->body_pos0[3 * b]), ptu_q_load(&m->body_quat0[4 * b]));
        memcpy(x, tl->x0, sizeof(double) * n3);
        pt_tissue_contact_params p = {0};
        pt_wrench w = {{0, 0, 0}, {0, 0, 0}};
        ptu_tissue_project(&p, &tb, tl->nnode, x, tl->x0, tl->mass, NULL, m->dt, &w);
        int deep = 0;
        double deepest = 0;
        for (int i = 0; i < tl->nnode; i++) {
            double d = ptu_v3_norm(ptu_v3_sub(ptu_v3_load(x + 3 * i), ptu_v3_load(tl->x0 + 3 * i)));
            deepest = fmax(deepest, d);
            deep += d > TISSUE_START_OVERLAP_M;
        }
        if (deep) {
            snprintf(err, errsz,
                     "tissue '%s': %d of its %d nodes start inside body '%s', up to %.1f mm deep (at most %.0f mm "
                     "is allowed); place the body or the tissue so that they start apart",
                     t->name, deep, tl->nnode, m->body_name[b], 1000 * deepest, 1000 * TISSUE_START_OVERLAP_M);
            rc = -1;
        }
    }
    free(x);
    return rc;
}
