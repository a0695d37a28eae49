/* The soft tissues in the scene description and their meshes served over HTTP at
 * /api/sessions/<session>/tissues/<id>.json (protocol/SPEC.md, section 1). */
#ifndef PARTUSD_TISSUE_MESH_H
#define PARTUSD_TISSUE_MESH_H

#include "partus/partus.h"

#include <jansson.h>
#include <stddef.h>

/* The scene's `tissues`: [{id, name, nnode, ntri, mesh_url}] for the streamed tissues. */
json_t *pd_tissue_scene_json(unsigned session, const pt_model *m);
/* Tissue i's mesh as JSON text {"id", "name", "nnode", "ntri", "nodes", "triangles"} (malloc'd,
 * its length in *len), or NULL when out of memory. */
char *pd_tissue_mesh_json(const pt_model *m, int i, size_t *len);
/* 1 when uri names a tissue mesh (the session and tissue id in *session, *tissue), else 0. */
int pd_tissue_mesh_path(const char *uri, unsigned *session, unsigned *tissue);

#endif
