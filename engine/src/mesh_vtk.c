/* Legacy VTK reader (ASCII, DATASET UNSTRUCTURED_GRID): POINTS, CELLS (classic layout or the
 * 5.1 OFFSETS/CONNECTIVITY layout) and CELL_TYPES; cells of type 10 (VTK_TETRA) are kept. */
#include "partus/mesh.h"
#include "mesh_util.h"

#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define FAIL(...)                               \
    do {                                        \
        ptu_mesh_errf(err, errsz, __VA_ARGS__); \
        goto fail;                              \
    } while (0)

static int word(ptu_mlex *lx, char *w, size_t n)
{
    ptu_mlex_skip_space(lx);
    return ptu_mlex_word(lx, w, n, 0);
}

/* n integers into a capped growable array. */
static int longs(ptu_mlex *lx, ptu_mvec *v, long n)
{
    for (long k = 0; k < n; k++) {
        long x;
        if (!ptu_mlex_long(lx, &x, 0, 0) || ptu_mvec_push(v, &x) != 0) return -1;
    }
    return 0;
}

int pt_mesh_read_vtk(const char *buf, size_t len, pt_tetmesh *out, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    ptu_mlex lx;
    ptu_mlex_init(&lx, buf, len);
    ptu_tetcollect c;
    ptu_tetcollect_init(&c);
    ptu_mvec offsets, conn, types;
    ptu_mvec_init(&offsets, sizeof(long), PT_MESH_MAX_ELEMS + 1);
    ptu_mvec_init(&conn, sizeof(long), 8 * (size_t)PT_MESH_MAX_ELEMS);
    ptu_mvec_init(&types, sizeof(long), PT_MESH_MAX_ELEMS);
    char line[256], w[64];
    int cells_line = 0;
    ptu_mlex_rest(&lx, line, sizeof line);
    if (strncmp(line, "# vtk DataFile Version", 22) != 0) FAIL("vtk line 1: expected '# vtk DataFile Version x.x'");
    ptu_mlex_rest(&lx, line, sizeof line); /* title */
    if (!word(&lx, w, sizeof w) || strcasecmp(w, "ASCII") != 0)
        FAIL("vtk line %d: only ASCII legacy files are supported (found '%s')", lx.line, w);
    if (!word(&lx, w, sizeof w) || strcasecmp(w, "DATASET") != 0 || !word(&lx, w, sizeof w) ||
        strcasecmp(w, "UNSTRUCTURED_GRID") != 0)
        FAIL("vtk line %d: expected DATASET UNSTRUCTURED_GRID", lx.line);
    int have_points = 0;
    while (word(&lx, w, sizeof w)) {
        int at = lx.line;
        if (strcasecmp(w, "POINTS") == 0) {
            long n;
            if (have_points || !ptu_mlex_long(&lx, &n, 0, 1) || n < 0 || n > PT_MESH_MAX_NODES)
                FAIL("vtk line %d: expected one POINTS n type", at);
            ptu_mlex_skip_line(&lx);
            for (long k = 0; k < n; k++) {
                double x[3];
                if (!ptu_mlex_double(&lx, x, 0, 0) || !ptu_mlex_double(&lx, x + 1, 0, 0) || !ptu_mlex_double(&lx, x + 2, 0, 0))
                    FAIL("vtk line %d: expected the coordinates of point %ld of %ld", lx.line, k, n);
                if (ptu_tetcollect_node(&c, k, x) != 0) FAIL("vtk line %d: too many points", lx.line);
            }
            have_points = 1;
        } else if (strcasecmp(w, "CELLS") == 0) {
            long n, size;
            if (cells_line || !ptu_mlex_long(&lx, &n, 0, 1) || !ptu_mlex_long(&lx, &size, 0, 1) || n < 0 || size < 0 ||
                n > PT_MESH_MAX_ELEMS + 1 || size > 8L * PT_MESH_MAX_ELEMS)
                FAIL("vtk line %d: expected one CELLS n size", at);
            cells_line = at;
            ptu_mlex_skip_space(&lx);
            if (lx.end - lx.p >= 7 && strncasecmp(lx.p, "OFFSETS", 7) == 0) {
                /* 5.1: OFFSETS type, n offsets, CONNECTIVITY type, size ids */
                ptu_mlex_skip_line(&lx);
                if (longs(&lx, &offsets, n) != 0) FAIL("vtk line %d: expected %ld offsets", lx.line, n);
                if (!word(&lx, w, sizeof w) || strcasecmp(w, "CONNECTIVITY") != 0)
                    FAIL("vtk line %d: expected CONNECTIVITY", lx.line);
                ptu_mlex_skip_line(&lx);
                if (longs(&lx, &conn, size) != 0) FAIL("vtk line %d: expected %ld connectivity ids", lx.line, size);
            } else {
                /* classic: per cell "k i1 .. ik", size numbers in all */
                long used = 0, zero = 0;
                if (ptu_mvec_push(&offsets, &zero) != 0) FAIL("vtk: out of memory");
                for (long k = 0; k < n; k++) {
                    long np;
                    if (!ptu_mlex_long(&lx, &np, 0, 0) || np < 0 || np > size - used - 1)
                        FAIL("vtk line %d: bad point count for cell %ld", lx.line, k);
                    if (longs(&lx, &conn, np) != 0) FAIL("vtk line %d: expected %ld point ids", lx.line, np);
                    used += np + 1;
                    long off = (long)conn.n;
                    if (ptu_mvec_push(&offsets, &off) != 0) FAIL("vtk: out of memory");
                }
            }
        } else if (strcasecmp(w, "CELL_TYPES") == 0) {
            long n;
            if (types.n || !ptu_mlex_long(&lx, &n, 0, 1) || n < 0 || n > PT_MESH_MAX_ELEMS)
                FAIL("vtk line %d: expected one CELL_TYPES n", at);
            if (longs(&lx, &types, n) != 0) FAIL("vtk line %d: expected %ld cell types", lx.line, n);
        } else if (strcasecmp(w, "POINT_DATA") == 0 || strcasecmp(w, "CELL_DATA") == 0 || strcasecmp(w, "FIELD") == 0) {
            break;
        } else {
            FAIL("vtk line %d: unexpected '%s'", at, w);
        }
    }
    if (!cells_line || !types.n) FAIL("vtk: needs CELLS and CELL_TYPES");
    if (offsets.n < 1 || types.n != offsets.n - 1)
        FAIL("vtk line %d: CELL_TYPES counts %zu cells, CELLS %zu", cells_line, types.n, offsets.n ? offsets.n - 1 : 0);
    const long *off = offsets.p, *ids = conn.p, *ty = types.p;
    for (size_t k = 0; k + 1 < offsets.n; k++) {
        if (off[k] < 0 || off[k + 1] < off[k] || (size_t)off[k + 1] > conn.n)
            FAIL("vtk line %d: cell %zu has bad offsets", cells_line, k);
        if (ty[k] != 10) continue;
        if (off[k + 1] - off[k] != 4) FAIL("vtk line %d: tetrahedron %zu does not have 4 points", cells_line, k);
        if (ptu_tetcollect_elem(&c, ids + off[k], cells_line) != 0) FAIL("vtk: too many cells");
    }
    if (ptu_tetcollect_build(&c, out, "vtk", err, errsz) != 0) goto fail;
    ptu_mvec_free(&offsets), ptu_mvec_free(&conn), ptu_mvec_free(&types);
    ptu_tetcollect_free(&c);
    return 0;
fail:
    ptu_mvec_free(&offsets), ptu_mvec_free(&conn), ptu_mvec_free(&types);
    ptu_tetcollect_free(&c);
    memset(out, 0, sizeof *out);
    return -1;
}
