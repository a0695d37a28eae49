/* Wavefront OBJ reader: 'v x y z' and 'f' records (index, index/tex, index//normal forms,
 * negative indices relative to the end); polygons are split into triangle fans. Other records
 * are skipped. */
#include "partus/mesh.h"
#include "mesh_util.h"

#include <stdlib.h>
#include <string.h>

#define FAIL(...)                               \
    do {                                        \
        ptu_mesh_errf(err, errsz, __VA_ARGS__); \
        goto fail;                              \
    } while (0)

/* The vertex index of a face corner such as 7, 7/2, 7//3 or -1 (1-based, may be negative). */
static int corner(const char *w, long *idx)
{
    char *end;
    *idx = strtol(w, &end, 10);
    return end != w && (*end == 0 || *end == '/') && *idx != 0;
}

int pt_mesh_read_obj(const char *buf, size_t len, pt_surfmesh *out, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    ptu_mlex lx;
    ptu_mlex_init(&lx, buf, len);
    ptu_mvec vert, tri, tline;
    ptu_mvec_init(&vert, 3 * sizeof(double), PT_MESH_MAX_NODES);
    ptu_mvec_init(&tri, 3 * sizeof(long), PT_MESH_MAX_ELEMS);
    ptu_mvec_init(&tline, sizeof(int), PT_MESH_MAX_ELEMS);
    char w[64];
    while (!ptu_mlex_eof(&lx)) {
        ptu_mlex_skip_space(&lx);
        int at = lx.line;
        if (!ptu_mlex_word(&lx, w, sizeof w, 0)) break;
        if (strcmp(w, "v") == 0) {
            double x[3];
            if (!ptu_mlex_double(&lx, x, 0, 1) || !ptu_mlex_double(&lx, x + 1, 0, 1) || !ptu_mlex_double(&lx, x + 2, 0, 1))
                FAIL("obj line %d: expected 'v x y z'", at);
            if (ptu_mvec_push(&vert, x) != 0) FAIL("obj line %d: too many vertices", at);
        } else if (strcmp(w, "f") == 0) {
            long first = 0, prev = 0, idx;
            int k = 0;
            while (!ptu_mlex_eol(&lx, 0)) {
                if (!ptu_mlex_word(&lx, w, sizeof w, 0) || !corner(w, &idx))
                    FAIL("obj line %d: bad face corner '%s'", at, w);
                /* Negative indices count back from the vertices read so far. */
                if (idx < 0) idx = (long)vert.n + idx + 1;
                if (idx < 1) FAIL("obj line %d: face corner '%s' before the first vertex", at, w);
                if (k == 0) first = idx;
                if (k >= 2) {
                    long t[3] = {first, prev, idx};
                    if (ptu_mvec_push(&tri, t) != 0 || ptu_mvec_push(&tline, &at) != 0)
                        FAIL("obj line %d: too many faces", at);
                }
                prev = idx;
                k++;
            }
            if (k < 3) FAIL("obj line %d: a face needs at least 3 corners", at);
        }
        ptu_mlex_skip_line(&lx);
    }
    if (tri.n == 0) FAIL("obj: no faces");
    if (pt_surfmesh_alloc(out, (int)vert.n, (int)tri.n) != 0) FAIL("obj: out of memory");
    memcpy(out->vert, vert.p, vert.n * 3 * sizeof(double));
    const long *t = tri.p;
    const int *tl = tline.p;
    for (size_t k = 0; k < 3 * tri.n; k++) {
        if (t[k] > (long)vert.n) {
            pt_surfmesh_free(out);
            FAIL("obj line %d: face refers to vertex %ld of %zu", tl[k / 3], t[k], vert.n);
        }
        out->tri[k] = (int)(t[k] - 1);
    }
    ptu_mvec_free(&vert), ptu_mvec_free(&tri), ptu_mvec_free(&tline);
    return 0;
fail:
    ptu_mvec_free(&vert), ptu_mvec_free(&tri), ptu_mvec_free(&tline);
    memset(out, 0, sizeof *out);
    return -1;
}
