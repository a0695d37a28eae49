/* libFuzzer target for the stl mesh reader: any input either parses into a mesh that passes
 * the container invariants or fails with a message, never crashing or leaking. */
#include "partus/mesh.h"

#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    pt_surfmesh m;
    char err[256] = "";
    if (pt_mesh_read_stl((const char *)data, size, &m, err, sizeof err) == 0) {
        for (int k = 0; k < 3 * m.ntri; k++)
            if (m.tri[k] < 0 || m.tri[k] >= m.nvert) abort();
        pt_surfmesh_free(&m);
    } else if (err[0] == 0 || m.vert != NULL) {
        abort();
    }
    return 0;
}
