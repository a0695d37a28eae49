/* A small reader for binary glTF 2.0 (.glb): the JSON chunk (jansson) and the BIN chunk, node
 * hierarchy and transforms, and triangle meshes from POSITION (float32 VEC3) and indices
 * (uint8/uint16/uint32, or none). Enough to take named meshes out of an anatomy release. */
#ifndef PARTUS_GLTF_H
#define PARTUS_GLTF_H

#include <stddef.h>

#include <jansson.h>

#include "anatomy_mesh.h"

typedef struct ptu_glb {
    json_t *json;
    unsigned char *bin; /* copy of the BIN chunk */
    size_t binlen;
    int nnode;
    double *world;      /* nnode x 16: column-major node-to-scene transform */
} ptu_glb;

/* Parses a GLB held in memory (copied). Returns 0, or a negative PT_E code with a message in err
 * (bad magic or version, truncated chunks, malformed JSON, a node cycle); *g is then zeroed. */
int ptu_glb_parse(ptu_glb *g, const unsigned char *data, size_t len, char *err, size_t errsz);
int ptu_glb_load(ptu_glb *g, const char *path, char *err, size_t errsz);
void ptu_glb_free(ptu_glb *g);

/* Index of the node with this name, or -1. */
int ptu_glb_find_node(const ptu_glb *g, const char *name);

/* Appends the triangles of every primitive of the node's mesh to out, with vertices moved into
 * the scene frame by the node's world transform (orientation kept when it mirrors). Returns the
 * number of triangles added, or a negative PT_E code with a message in err. */
int ptu_glb_node_triangles(const ptu_glb *g, int node, anat_builder *out, char *err, size_t errsz);

#endif
