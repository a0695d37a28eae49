/* The collision meshes a body carries (the pelvis bones, sacrum, coccyx), served over HTTP as
 * OBJ in the body's frame at /api/sessions/<session>/bodies/<body>.obj, the scene's mesh_url
 * (protocol/SPEC.md, section 1). */
#ifndef PARTUSD_BODY_MESH_H
#define PARTUSD_BODY_MESH_H

#include "partus/partus.h"

#include <stddef.h>

/* Writes body b's mesh_url into out, or returns 0 when it carries no mesh. */
int pd_body_mesh_url(char *out, size_t n, unsigned session, const pt_model *m, int b);
/* Body b's meshes as one OBJ text (malloc'd, its length in *len); NULL when it has none or when
 * out of memory (then *len is 1). */
char *pd_body_mesh_obj(const pt_model *m, int b, size_t *len);
/* 1 when uri names a body mesh (the session and body in *session, *body), else 0. */
int pd_body_mesh_path(const char *uri, unsigned *session, unsigned *body);

#endif
