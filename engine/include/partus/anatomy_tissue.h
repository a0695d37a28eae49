/* Soft tissue around the bony pelvis, generated from a pt_pelvis and its landmarks as linear
 * tetrahedral meshes in the pelvis frame (metres), each with the nodes that hold it in place:
 *   pelvic floor  the levator ani: a funnel-shaped sheet (0.9 cm thick, tapering to 0.3 cm at its
 *                 attachments) from the back of the pubic bone, the pelvic sidewall at the level
 *                 of the arcus tendineus and the ischial spines down and back to the coccyx, open
 *                 in front as the urogenital hiatus (about 5.7 cm antero-posterior from the lower
 *                 border of the symphysis, 3.8 cm across). Fixed: the nodes of its attachment rim
 *                 that lie within PT_TISSUE_FIX_DISTANCE_M of bone;
 *   sacrospinous  left and right ligaments, triangular bands from each ischial spine to the lateral
 *                 border of the lower sacrum and coccyx. Fixed: the nodes of both ends that lie
 *                 within PT_TISSUE_FIX_DISTANCE_M of bone;
 *   cervix        fully dilated: a ring 3 cm high with a 1 cm wall and a 10 cm opening around the
 *                 inlet axis just above the inlet, clear of the bone. Fixed: its top rim (the uterus).
 * Coarse meshes are for interactive use; full ones match the thesis's element counts (Table 4.1:
 * pelvic floor 18,788 tetrahedra on 6,577 nodes, both ligaments 8,767 on 2,816). Every element
 * is positively oriented, no node lies inside a bone and none closer than PT_TISSUE_CLEARANCE_M
 * to one. Building allocates; nothing here runs in a step. */
#ifndef PARTUS_ANATOMY_TISSUE_H
#define PARTUS_ANATOMY_TISSUE_H

#include <stddef.h>

#include "partus/anatomy.h"
#include "partus/mesh.h"

enum ptt_tissue_kind { PTT_TISSUE_PELVIC_FLOOR = 0, PTT_TISSUE_SACROSPINOUS, PTT_TISSUE_CERVIX, PTT_TISSUE_NKIND };

/* Attachment nodes lie at most this far from a bone surface; every node at least the clearance. */
#define PT_TISSUE_FIX_DISTANCE_M 0.005
#define PT_TISSUE_CLEARANCE_M 0.0005

/* Kind by name ("pelvic_floor", "sacrospinous", "cervix"); returns the kind or PT_ENOENT. */
int pt_tissue_kind_from_name(const char *name);
/* Name of a kind, or NULL for an unknown one. */
const char *pt_tissue_kind_name(int kind);

/* Builds tissue kind around pelvis pv (full_resolution 0: coarse). On success *mesh holds the
 * mesh and *fixed the malloc'd indices of its nfixed fixed nodes, ascending (free both).
 * Returns 0, or a negative PT_E code with a message in err (unknown kind, a pelvis whose bones
 * leave no room for the tissue); then *mesh is zeroed, *fixed NULL and *nfixed 0. */
int pt_anatomy_tissue(const pt_pelvis *pv, int kind, int full_resolution, pt_tetmesh *mesh, int **fixed, int *nfixed,
                      char *err, size_t errsz);

/* The urogenital hiatus of the pelvic floor of pv: its centre, the unit direction of its
 * antero-posterior axis (from the pubis backwards) and the unit normal of its plane (the way the
 * fetus passes through it), all in the pelvis frame. Returns 0 or a negative PT_E code. */
int pt_anatomy_hiatus(const pt_pelvis *pv, pt_vec3 *centre, pt_vec3 *axis, pt_vec3 *normal, char *err, size_t errsz);

#endif
