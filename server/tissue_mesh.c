/* Tissue entries of the scene description and the mesh documents behind their mesh_url. */
#include "tissue_mesh.h"
#include "tissue_frame.h"
#include "api_path.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MESH_PREFIX "/api/sessions/"

static void mesh_url(char *out, size_t n, unsigned session, int i)
{
    snprintf(out, n, MESH_PREFIX "%u/tissues/%d.json", session, i);
}

json_t *pd_tissue_scene_json(unsigned session, const pt_model *m)
{
    json_t *a = json_array();
    for (int i = 0; i < pd_tissue_streamed(m); i++) {
        pt_tissue_info t;
        char url[96];
        pt_tissue_get(m, i, &t);
        mesh_url(url, sizeof url, session, i);
        json_array_append_new(a, json_pack("{s:i,s:s,s:i,s:i,s:s}", "id", i, "name", t.name, "nnode", t.nnode, "ntri",
                                           t.ntri, "mesh_url", url));
    }
    return a;
}

char *pd_tissue_mesh_json(const pt_model *m, int i, size_t *len)
{
    pt_tissue_info t;
    if (pt_tissue_get(m, i, &t) != PT_OK) return NULL;
    json_t *nodes = json_array(), *tri = json_array();
    for (int k = 0; k < 3 * t.nnode; k++) json_array_append_new(nodes, json_real(t.x0[k]));
    for (int k = 0; k < 3 * t.ntri; k++) json_array_append_new(tri, json_integer(t.tri[k]));
    json_t *o = json_pack("{s:i,s:s,s:i,s:i,s:o,s:o}", "id", i, "name", t.name, "nnode", t.nnode, "ntri", t.ntri,
                          "nodes", nodes, "triangles", tri);
    /* 9 significant digits: far below a micrometre, half the text of jansson's default 17 */
    char *text = o ? json_dumps(o, JSON_COMPACT | JSON_REAL_PRECISION(9)) : NULL;
    json_decref(o);
    if (text) *len = strlen(text);
    return text;
}

int pd_tissue_mesh_path(const char *uri, unsigned *session, unsigned *tissue)
{
    return pd_api_path(uri, "tissues", ".json", session, tissue);
}
