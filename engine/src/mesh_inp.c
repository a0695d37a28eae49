/* Abaqus INP reader: *NODE and *ELEMENT, TYPE=C3D4 (or C3D4H) data lines; other keywords and
 * their data are skipped, ** lines are comments. Keywords are case-insensitive. */
#include "partus/mesh.h"
#include "mesh_util.h"

#include <ctype.h>
#include <string.h>
#include <strings.h>

#define FAIL(...)                               \
    do {                                        \
        ptu_mesh_errf(err, errsz, __VA_ARGS__); \
        goto fail;                              \
    } while (0)

enum { SKIP, NODES, TETS };

/* The value of option key (e.g. "TYPE") in a keyword line, upper-cased, or "" when absent. */
static void option(const char *line, const char *key, char *out, size_t outsz)
{
    out[0] = 0;
    size_t kl = strlen(key);
    for (const char *p = strchr(line, ','); p; p = strchr(p + 1, ',')) {
        const char *q = p + 1;
        while (*q == ' ' || *q == '\t') q++;
        if (strncasecmp(q, key, kl) != 0) continue;
        q += kl;
        while (*q == ' ' || *q == '\t') q++;
        if (*q != '=') continue;
        q++;
        while (*q == ' ' || *q == '\t') q++;
        size_t n = 0;
        while (*q && *q != ',' && *q != ' ' && n + 1 < outsz) out[n++] = (char)toupper((unsigned char)*q++);
        out[n] = 0;
        return;
    }
}

int pt_mesh_read_inp(const char *buf, size_t len, pt_tetmesh *out, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    ptu_mlex lx;
    ptu_mlex_init(&lx, buf, len);
    ptu_tetcollect c;
    ptu_tetcollect_init(&c);
    int mode = SKIP;
    char line[512];
    while (!ptu_mlex_eof(&lx)) {
        ptu_mlex_skip_space(&lx);
        if (ptu_mlex_eof(&lx)) break;
        int at = lx.line;
        if (*lx.p == '*') {
            ptu_mlex_rest(&lx, line, sizeof line);
            if (line[1] == '*') continue;
            if (strncasecmp(line, "*NODE", 5) == 0 && (line[5] == 0 || line[5] == ',' || line[5] == ' ')) {
                mode = NODES;
            } else if (strncasecmp(line, "*ELEMENT", 8) == 0 && (line[8] == 0 || line[8] == ',' || line[8] == ' ')) {
                char type[32];
                option(line, "TYPE", type, sizeof type);
                if (type[0] == 0) FAIL("inp line %d: *ELEMENT without TYPE=", at);
                mode = (strcmp(type, "C3D4") == 0 || strcmp(type, "C3D4H") == 0) ? TETS : SKIP;
            } else if (strncasecmp(line, "*INCLUDE", 8) == 0) {
                FAIL("inp line %d: *INCLUDE is not supported", at);
            } else {
                mode = SKIP;
            }
            continue;
        }
        if (mode == SKIP) {
            ptu_mlex_skip_line(&lx);
        } else if (mode == NODES) {
            long id;
            double x[3];
            if (!ptu_mlex_long(&lx, &id, 1, 1) || !ptu_mlex_double(&lx, x, 1, 1) || !ptu_mlex_double(&lx, x + 1, 1, 1) ||
                !ptu_mlex_double(&lx, x + 2, 1, 1))
                FAIL("inp line %d: expected a node as: id, x, y, z", at);
            if (!ptu_mlex_eol(&lx, 1)) FAIL("inp line %d: unexpected text after the node", at);
            if (ptu_tetcollect_node(&c, id, x) != 0) FAIL("inp line %d: too many nodes", at);
            ptu_mlex_skip_line(&lx);
        } else {
            long id, ids[4];
            if (!ptu_mlex_long(&lx, &id, 1, 1)) FAIL("inp line %d: expected an element as: id, n1, n2, n3, n4", at);
            for (int a = 0; a < 4; a++) {
                /* A data line ending in a comma continues on the next line. */
                if (ptu_mlex_eol(&lx, 1) && lx.p > buf && lx.p[-1] == ',') ptu_mlex_skip_line(&lx);
                if (!ptu_mlex_long(&lx, ids + a, 1, 1)) FAIL("inp line %d: expected 4 node ids for C3D4", lx.line);
            }
            if (!ptu_mlex_eol(&lx, 1)) FAIL("inp line %d: C3D4 has 4 nodes, found more", lx.line);
            if (ptu_tetcollect_elem(&c, ids, at) != 0) FAIL("inp line %d: too many elements", at);
            ptu_mlex_skip_line(&lx);
        }
    }
    if (ptu_tetcollect_build(&c, out, "inp", err, errsz) != 0) goto fail;
    ptu_tetcollect_free(&c);
    return 0;
fail:
    ptu_tetcollect_free(&c);
    memset(out, 0, sizeof *out);
    return -1;
}
