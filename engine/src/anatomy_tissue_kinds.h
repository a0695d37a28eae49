/* The tissue generators behind pt_anatomy_tissue. Each builds its mesh around the bones and
 * lists the candidate attachment nodes (malloc'd); the caller keeps those near bone. */
#ifndef PARTUS_ANATOMY_TISSUE_KINDS_H
#define PARTUS_ANATOMY_TISSUE_KINDS_H

#include "anatomy_tissue_grid.h"

int anat_pelvic_floor(const pt_pelvis *pv, const anat_bones *b, int full, pt_tetmesh *mesh, int **cand, int *ncand,
                      char *err, size_t errsz);
int anat_sacrospinous(const pt_pelvis *pv, const anat_bones *b, int full, pt_tetmesh *mesh, int **cand, int *ncand,
                      char *err, size_t errsz);
/* The cervix's candidates are all held (its top rim is attached to the uterus, not to bone). */
int anat_cervix(const pt_pelvis *pv, const anat_bones *b, int full, pt_tetmesh *mesh, int **cand, int *ncand,
                char *err, size_t errsz);

#endif
