/* STL reader, binary and ASCII; coincident vertices are merged so the result is an indexed
 * triangle mesh. A file is binary when its size is 84 + 50 n for the count n in its header. */
#include "partus/mesh.h"
#include "mesh_util.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define FAIL(...)                               \
    do {                                        \
        ptu_mesh_errf(err, errsz, __VA_ARGS__); \
        goto fail;                              \
    } while (0)

typedef struct {
    double p[3];
    int idx;
} corner_rec;

static int corner_cmp(const void *a, const void *b)
{
    const corner_rec *x = a, *y = b;
    for (int i = 0; i < 3; i++)
        if (x->p[i] != y->p[i]) return x->p[i] < y->p[i] ? -1 : 1;
    return x->idx - y->idx;
}

/* Triangle soup (3 corners per triangle) to an indexed mesh with exact duplicates merged. */
int ptu_mesh_weld(const double *corners, int ntri, pt_surfmesh *out, const char *fmt, char *err, size_t errsz)
{
    int nc = 3 * ntri;
    corner_rec *r = malloc(((size_t)nc + 1) * sizeof *r);
    if (!r || pt_surfmesh_alloc(out, nc, ntri) != 0) {
        free(r);
        ptu_mesh_errf(err, errsz, "%s: out of memory for %d triangles", fmt, ntri);
        return -1;
    }
    for (int k = 0; k < nc; k++) {
        memcpy(r[k].p, corners + 3 * (size_t)k, sizeof r[k].p);
        r[k].idx = k;
    }
    qsort(r, (size_t)nc, sizeof *r, corner_cmp);
    int nv = 0;
    for (int k = 0; k < nc; k++) {
        if (k == 0 || memcmp(r[k].p, r[k - 1].p, sizeof r[k].p) != 0) {
            memcpy(out->vert + 3 * nv, r[k].p, sizeof r[k].p);
            nv++;
        }
        out->tri[r[k].idx] = nv - 1;
    }
    out->nvert = nv;
    free(r);
    return 0;
}

static float le_float(const unsigned char *p)
{
    uint32_t u = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

static int read_binary(const unsigned char *b, uint32_t n, pt_surfmesh *out, char *err, size_t errsz)
{
    double *c = malloc(((size_t)n * 9 + 1) * sizeof *c);
    if (!c) FAIL("stl: out of memory for %u triangles", n);
    for (uint32_t t = 0; t < n; t++) {
        const unsigned char *r = b + 84 + 50 * (size_t)t + 12;
        for (int k = 0; k < 9; k++) {
            c[9 * (size_t)t + k] = le_float(r + 4 * k);
            if (!isfinite(c[9 * (size_t)t + k])) {
                free(c);
                FAIL("stl byte %zu: triangle %u has a non-finite coordinate", (size_t)(r - b) + 4 * k, t);
            }
        }
    }
    int rc = ptu_mesh_weld(c, (int)n, out, "stl", err, errsz);
    free(c);
    return rc;
fail:
    return -1;
}

static int keyword(ptu_mlex *lx, const char *want)
{
    char w[32];
    ptu_mlex_skip_space(lx);
    return ptu_mlex_word(lx, w, sizeof w, 0) && strcasecmp(w, want) == 0;
}

static int read_ascii(const char *buf, size_t len, pt_surfmesh *out, char *err, size_t errsz)
{
    ptu_mlex lx;
    ptu_mlex_init(&lx, buf, len);
    ptu_mvec corners;
    ptu_mvec_init(&corners, 9 * sizeof(double), PT_MESH_MAX_ELEMS);
    char w[32];
    if (!keyword(&lx, "solid")) FAIL("stl line %d: expected 'solid' (or a binary STL of consistent size)", lx.line);
    ptu_mlex_skip_line(&lx);
    for (;;) {
        ptu_mlex_skip_space(&lx);
        int at = lx.line;
        if (!ptu_mlex_word(&lx, w, sizeof w, 0)) FAIL("stl line %d: missing 'endsolid'", at);
        if (strcasecmp(w, "endsolid") == 0) break;
        if (strcasecmp(w, "facet") != 0) FAIL("stl line %d: expected 'facet' or 'endsolid', found '%s'", at, w);
        ptu_mlex_skip_line(&lx);
        if (!keyword(&lx, "outer") || !keyword(&lx, "loop")) FAIL("stl line %d: expected 'outer loop'", lx.line);
        double t[9];
        for (int v = 0; v < 3; v++) {
            if (!keyword(&lx, "vertex")) FAIL("stl line %d: expected 'vertex x y z'", lx.line);
            for (int i = 0; i < 3; i++)
                if (!ptu_mlex_double(&lx, t + 3 * v + i, 0, 1)) FAIL("stl line %d: expected 'vertex x y z'", lx.line);
        }
        if (!keyword(&lx, "endloop")) FAIL("stl line %d: expected 'endloop' after three vertices", lx.line);
        if (!keyword(&lx, "endfacet")) FAIL("stl line %d: expected 'endfacet'", lx.line);
        if (ptu_mvec_push(&corners, t) != 0) FAIL("stl line %d: too many triangles", lx.line);
    }
    if (corners.n == 0) FAIL("stl: no triangles");
    if (ptu_mesh_weld(corners.p, (int)corners.n, out, "stl", err, errsz) != 0) goto fail;
    ptu_mvec_free(&corners);
    return 0;
fail:
    ptu_mvec_free(&corners);
    return -1;
}

int pt_mesh_read_stl(const char *buf, size_t len, pt_surfmesh *out, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    const unsigned char *b = (const unsigned char *)buf;
    if (len >= 84) {
        uint32_t n = (uint32_t)b[80] | (uint32_t)b[81] << 8 | (uint32_t)b[82] << 16 | (uint32_t)b[83] << 24;
        if ((uint64_t)84 + 50 * (uint64_t)n == len) {
            if (n == 0) {
                ptu_mesh_errf(err, errsz, "stl byte 80: the binary file has no triangles");
                return -1;
            }
            if (n > PT_MESH_MAX_ELEMS) {
                ptu_mesh_errf(err, errsz, "stl byte 80: %u triangles is too many", n);
                return -1;
            }
            return read_binary(b, n, out, err, errsz);
        }
    }
    return read_ascii(buf, len, out, err, errsz);
}
