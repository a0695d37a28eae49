/* libFuzzer target for the vtk mesh reader: any input either parses into a mesh that passes
 * the container invariants or fails with a message, never crashing or leaking. */
#include "partus/mesh.h"

#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    pt_tetmesh m;
    char err[256] = "";
    if (pt_mesh_read_vtk((const char *)data, size, &m, err, sizeof err) == 0) {
        for (int k = 0; k < 4 * m.nelem; k++)
            if (m.elem[k] < 0 || m.elem[k] >= m.nnode) abort();
        pt_tetmesh_free(&m);
    } else if (err[0] == 0 || m.node != NULL) {
        abort();
    }
    return 0;
}
