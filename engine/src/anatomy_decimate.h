/* Decimation of a closed bone mesh to a triangle budget (meshoptimizer's quadric-error edge
 * collapse), for the Visible Human Female pelvis when only its full-resolution meshes are at
 * hand (the public release has no decimated parts). */
#ifndef PARTUS_ANATOMY_DECIMATE_H
#define PARTUS_ANATOMY_DECIMATE_H

#include <stddef.h>

#include "partus/anatomy.h"

/* Replaces mesh by a decimation with at most target_tri triangles (and no fewer than 0.9 of
 * them) that keeps its topology: a closed mesh stays closed. Returns 0 or a negative PT_ code
 * with a message; on failure mesh is unchanged. */
int anat_decimate(pt_trimesh *mesh, int target_tri, char *err, size_t errsz);

#endif
