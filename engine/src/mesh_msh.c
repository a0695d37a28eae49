/* Gmsh MSH reader, ASCII versions 2.2 and 4.1: nodes and 4-node tetrahedra (type 4); other
 * element types and sections are skipped. */
#include "partus/mesh.h"
#include "mesh_util.h"

#include <stdio.h>
#include <string.h>

#define FAIL(...)                                   \
    do {                                            \
        ptu_mesh_errf(err, errsz, __VA_ARGS__);     \
        goto fail;                                  \
    } while (0)

/* Reads "$Name" (a section header) into name; 0 at the end of the buffer. */
static int section(ptu_mlex *lx, char *name, size_t namesz)
{
    ptu_mlex_skip_space(lx);
    if (ptu_mlex_eof(lx)) return 0;
    ptu_mlex_rest(lx, name, namesz);
    return 1;
}

/* Skips to the line "$End<name>"; -1 if absent. */
static int skip_section(ptu_mlex *lx, const char *name)
{
    char want[96], line[96];
    snprintf(want, sizeof want, "$End%s", name);
    while (!ptu_mlex_eof(lx)) {
        ptu_mlex_rest(lx, line, sizeof line);
        if (strcmp(line, want) == 0) return 0;
    }
    return -1;
}

static int expect_end(ptu_mlex *lx, const char *name, char *err, size_t errsz)
{
    char line[96], want[96];
    snprintf(want, sizeof want, "$End%s", name);
    ptu_mlex_skip_space(lx);
    int at = lx->line;
    ptu_mlex_rest(lx, line, sizeof line);
    if (strcmp(line, want) != 0) {
        ptu_mesh_errf(err, errsz, "msh line %d: expected %s", at, want);
        return -1;
    }
    return 0;
}

static int read_nodes_v2(ptu_mlex *lx, ptu_tetcollect *c, char *err, size_t errsz)
{
    long n;
    if (!ptu_mlex_long(lx, &n, 0, 0) || n < 0 || n > PT_MESH_MAX_NODES)
        FAIL("msh line %d: expected the node count", lx->line);
    for (long k = 0; k < n; k++) {
        long id;
        double x[3];
        if (!ptu_mlex_long(lx, &id, 0, 0) || !ptu_mlex_double(lx, x, 0, 1) || !ptu_mlex_double(lx, x + 1, 0, 1) ||
            !ptu_mlex_double(lx, x + 2, 0, 1))
            FAIL("msh line %d: expected node %ld of %ld as: id x y z", lx->line, k + 1, n);
        if (ptu_tetcollect_node(c, id, x) != 0) FAIL("msh line %d: too many nodes", lx->line);
    }
    return expect_end(lx, "Nodes", err, errsz);
fail:
    return -1;
}

static int read_elements_v2(ptu_mlex *lx, ptu_tetcollect *c, char *err, size_t errsz)
{
    long n;
    if (!ptu_mlex_long(lx, &n, 0, 0) || n < 0 || n > PT_MESH_MAX_ELEMS)
        FAIL("msh line %d: expected the element count", lx->line);
    for (long k = 0; k < n; k++) {
        long id, type, ntags, t;
        if (!ptu_mlex_long(lx, &id, 0, 0) || !ptu_mlex_long(lx, &type, 0, 1) || !ptu_mlex_long(lx, &ntags, 0, 1) ||
            ntags < 0 || ntags > 64)
            FAIL("msh line %d: expected element %ld of %ld as: id type ntags tags... nodes...", lx->line, k + 1, n);
        for (long i = 0; i < ntags; i++)
            if (!ptu_mlex_long(lx, &t, 0, 1)) FAIL("msh line %d: expected %ld tags", lx->line, ntags);
        if (type == 4) {
            long ids[4];
            int line = lx->line;
            for (int a = 0; a < 4; a++)
                if (!ptu_mlex_long(lx, ids + a, 0, 1)) FAIL("msh line %d: a tetrahedron needs 4 nodes", lx->line);
            if (ptu_tetcollect_elem(c, ids, line) != 0) FAIL("msh line %d: too many elements", lx->line);
        }
        ptu_mlex_skip_line(lx);
    }
    return expect_end(lx, "Elements", err, errsz);
fail:
    return -1;
}

static int read_nodes_v4(ptu_mlex *lx, ptu_tetcollect *c, char *err, size_t errsz)
{
    long nblocks, nnodes, lo, hi;
    if (!ptu_mlex_long(lx, &nblocks, 0, 0) || !ptu_mlex_long(lx, &nnodes, 0, 1) || !ptu_mlex_long(lx, &lo, 0, 1) ||
        !ptu_mlex_long(lx, &hi, 0, 1) || nblocks < 0 || nnodes < 0 || nnodes > PT_MESH_MAX_NODES)
        FAIL("msh line %d: expected: numEntityBlocks numNodes minNodeTag maxNodeTag", lx->line);
    long total = 0;
    for (long b = 0; b < nblocks; b++) {
        long dim, tag, param, nin;
        if (!ptu_mlex_long(lx, &dim, 0, 0) || !ptu_mlex_long(lx, &tag, 0, 1) || !ptu_mlex_long(lx, &param, 0, 1) ||
            !ptu_mlex_long(lx, &nin, 0, 1) || nin < 0 || nin > nnodes - total)
            FAIL("msh line %d: expected a node block header: entityDim entityTag parametric numNodesInBlock", lx->line);
        size_t first = c->node_id.n;
        for (long k = 0; k < nin; k++) {
            long id;
            double zero[3] = {0, 0, 0};
            if (!ptu_mlex_long(lx, &id, 0, 0)) FAIL("msh line %d: expected a node tag", lx->line);
            if (ptu_tetcollect_node(c, id, zero) != 0) FAIL("msh line %d: too many nodes", lx->line);
        }
        for (long k = 0; k < nin; k++) {
            double *x = (double *)c->node_xyz.p + 3 * (first + (size_t)k);
            if (!ptu_mlex_double(lx, x, 0, 0) || !ptu_mlex_double(lx, x + 1, 0, 1) || !ptu_mlex_double(lx, x + 2, 0, 1))
                FAIL("msh line %d: expected node coordinates x y z", lx->line);
            ptu_mlex_skip_line(lx);
        }
        total += nin;
    }
    return expect_end(lx, "Nodes", err, errsz);
fail:
    return -1;
}

static int read_elements_v4(ptu_mlex *lx, ptu_tetcollect *c, char *err, size_t errsz)
{
    long nblocks, nelem, lo, hi;
    if (!ptu_mlex_long(lx, &nblocks, 0, 0) || !ptu_mlex_long(lx, &nelem, 0, 1) || !ptu_mlex_long(lx, &lo, 0, 1) ||
        !ptu_mlex_long(lx, &hi, 0, 1) || nblocks < 0 || nelem < 0 || nelem > PT_MESH_MAX_ELEMS)
        FAIL("msh line %d: expected: numEntityBlocks numElements minElementTag maxElementTag", lx->line);
    long total = 0;
    for (long b = 0; b < nblocks; b++) {
        long dim, tag, type, nin;
        if (!ptu_mlex_long(lx, &dim, 0, 0) || !ptu_mlex_long(lx, &tag, 0, 1) || !ptu_mlex_long(lx, &type, 0, 1) ||
            !ptu_mlex_long(lx, &nin, 0, 1) || nin < 0 || nin > nelem - total)
            FAIL("msh line %d: expected an element block header: entityDim entityTag elementType numElementsInBlock",
                 lx->line);
        for (long k = 0; k < nin; k++) {
            long id, ids[4];
            int line;
            ptu_mlex_skip_space(lx);
            line = lx->line;
            if (!ptu_mlex_long(lx, &id, 0, 1)) FAIL("msh line %d: expected an element tag", lx->line);
            if (type == 4) {
                for (int a = 0; a < 4; a++)
                    if (!ptu_mlex_long(lx, ids + a, 0, 1)) FAIL("msh line %d: a tetrahedron needs 4 nodes", lx->line);
                if (ptu_tetcollect_elem(c, ids, line) != 0) FAIL("msh line %d: too many elements", lx->line);
            }
            ptu_mlex_skip_line(lx);
        }
        total += nin;
    }
    return expect_end(lx, "Elements", err, errsz);
fail:
    return -1;
}

int pt_mesh_read_msh(const char *buf, size_t len, pt_tetmesh *out, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    ptu_mlex lx;
    ptu_mlex_init(&lx, buf, len);
    ptu_tetcollect c;
    ptu_tetcollect_init(&c);
    char name[80];
    int version = 0, have_nodes = 0, have_elems = 0;
    if (!section(&lx, name, sizeof name) || strcmp(name, "$MeshFormat") != 0)
        FAIL("msh line %d: expected $MeshFormat", lx.line);
    double v;
    long filetype, dsize;
    if (!ptu_mlex_double(&lx, &v, 0, 0) || !ptu_mlex_long(&lx, &filetype, 0, 1) || !ptu_mlex_long(&lx, &dsize, 0, 1))
        FAIL("msh line %d: expected: version file-type data-size", lx.line);
    if (v == 2.2) version = 2;
    else if (v == 4.1) version = 4;
    else FAIL("msh line %d: version %g is not supported (2.2 or 4.1)", lx.line, v);
    if (filetype != 0) FAIL("msh line %d: binary MSH is not supported, save as ASCII", lx.line);
    ptu_mlex_skip_line(&lx);
    if (expect_end(&lx, "MeshFormat", err, errsz) != 0) goto fail;
    while (section(&lx, name, sizeof name)) {
        int at = lx.line - 1;
        if (name[0] != '$') FAIL("msh line %d: expected a section such as $Nodes", at);
        if (strcmp(name, "$Nodes") == 0) {
            if (have_nodes) FAIL("msh line %d: a second $Nodes section", at);
            if ((version == 2 ? read_nodes_v2 : read_nodes_v4)(&lx, &c, err, errsz) != 0) goto fail;
            have_nodes = 1;
        } else if (strcmp(name, "$Elements") == 0) {
            if (have_elems) FAIL("msh line %d: a second $Elements section", at);
            if ((version == 2 ? read_elements_v2 : read_elements_v4)(&lx, &c, err, errsz) != 0) goto fail;
            have_elems = 1;
        } else if (skip_section(&lx, name + 1) != 0) {
            FAIL("msh line %d: section %s has no $End%s", at, name, name + 1);
        }
    }
    if (!have_nodes || !have_elems) FAIL("msh: no %s section", have_nodes ? "$Elements" : "$Nodes");
    if (ptu_tetcollect_build(&c, out, "msh", err, errsz) != 0) goto fail;
    ptu_tetcollect_free(&c);
    return 0;
fail:
    ptu_tetcollect_free(&c);
    memset(out, 0, sizeof *out);
    return -1;
}
