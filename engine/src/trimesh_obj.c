/* OBJ files as collision meshes: read by the mesh I/O reader (partus/mesh.h), then given
 * normals, pseudonormals and active edges by ptu_trimesh_init. */
#include "trimesh.h"
#include "mesh_util.h"
#include "partus/mesh.h"

#include <stdlib.h>
#include <string.h>

int ptu_trimesh_parse_obj(pt_trimesh *m, const char *text, size_t len, char *err, size_t errsz)
{
    memset(m, 0, sizeof *m);
    pt_surfmesh s;
    if (pt_mesh_read_obj(text, len, &s, err, errsz) != 0) return -1;
    int rc = ptu_trimesh_init(m, s.vert, s.nvert, s.tri, s.ntri, PT_TRIMESH_ACTIVE_EDGE_ANGLE, err, errsz);
    pt_surfmesh_free(&s);
    return rc < 0 ? -1 : 0;
}

int ptu_trimesh_load_obj(pt_trimesh *m, const char *path, char *err, size_t errsz)
{
    memset(m, 0, sizeof *m);
    size_t len;
    char *text = ptu_mesh_read_file(path, &len, err, errsz);
    if (!text) return -1;
    int rc = ptu_trimesh_parse_obj(m, text, len, err, errsz);
    free(text);
    return rc;
}
