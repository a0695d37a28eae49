/* OBJ files as collision meshes: read by the mesh I/O reader (partus/mesh.h), then given
 * normals, pseudonormals and active edges by ptu_trimesh_init. */
#include "trimesh.h"
#include "partus/mesh.h"

#include <errno.h>
#include <stdio.h>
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
    FILE *f = fopen(path, "rb");
    if (!f) {
        if (err && errsz) snprintf(err, errsz, "%s: %s", path, strerror(errno));
        return -1;
    }
    char *text = NULL;
    size_t len = 0, cap = 0, n;
    do {
        if (len == cap) {
            char *t = realloc(text, cap = cap ? 2 * cap : 1 << 16);
            if (!t) {
                free(text);
                fclose(f);
                if (err && errsz) snprintf(err, errsz, "%s: out of memory", path);
                return -1;
            }
            text = t;
        }
        n = fread(text + len, 1, cap - len, f);
        len += n;
    } while (n > 0);
    fclose(f);
    int rc = ptu_trimesh_parse_obj(m, text, len, err, errsz);
    free(text);
    return rc;
}
