/* Binary glTF 2.0 reader (Khronos glTF 2.0 specification, sections "GLB File Format
 * Specification", "Accessors", "Nodes and Hierarchy"). */
#include "gltf.h"
#include "fail.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "partus/error.h"

#define GLB_MAGIC 0x46546C67u /* "glTF" */
#define GLB_JSON 0x4E4F534Au
#define GLB_BIN 0x004E4942u

static uint32_t rd32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

void ptu_glb_free(ptu_glb *g)
{
    json_decref(g->json);
    free(g->bin);
    free(g->world);
    memset(g, 0, sizeof *g);
}

static void mat_mul(const double a[16], const double b[16], double r[16])
{
    for (int c = 0; c < 4; c++)
        for (int rr = 0; rr < 4; rr++) {
            double s = 0;
            for (int k = 0; k < 4; k++) s += a[4 * k + rr] * b[4 * c + k];
            r[4 * c + rr] = s;
        }
}

/* Local transform of a node: "matrix" or translation * rotation * scale, column-major. */
static int node_local(json_t *node, double m[16], char *err, size_t errsz, int idx)
{
    static const double id[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    memcpy(m, id, sizeof id);
    json_t *mat = json_object_get(node, "matrix");
    if (mat) {
        if (!json_is_array(mat) || json_array_size(mat) != 16)
            return ptu_fail(err, errsz, PT_EINVAL, "glb: nodes[%d].matrix is not an array of 16 numbers", idx);
        for (int i = 0; i < 16; i++) {
            json_t *x = json_array_get(mat, (size_t)i);
            if (!json_is_number(x)) return ptu_fail(err, errsz, PT_EINVAL, "glb: nodes[%d].matrix[%d] is not a number", idx, i);
            m[i] = json_number_value(x);
        }
        return 0;
    }
    double t[3] = {0, 0, 0}, q[4] = {0, 0, 0, 1}, s[3] = {1, 1, 1};
    const char *keys[3] = {"translation", "rotation", "scale"};
    double *dst[3] = {t, q, s};
    int len[3] = {3, 4, 3};
    for (int k = 0; k < 3; k++) {
        json_t *a = json_object_get(node, keys[k]);
        if (!a) continue;
        if (!json_is_array(a) || (int)json_array_size(a) != len[k])
            return ptu_fail(err, errsz, PT_EINVAL, "glb: nodes[%d].%s is not an array of %d numbers", idx, keys[k], len[k]);
        for (int i = 0; i < len[k]; i++) {
            json_t *x = json_array_get(a, (size_t)i);
            if (!json_is_number(x))
                return ptu_fail(err, errsz, PT_EINVAL, "glb: nodes[%d].%s[%d] is not a number", idx, keys[k], i);
            dst[k][i] = json_number_value(x);
        }
    }
    pt_mat3 r = ptu_q_to_m3(ptu_q_normalize((pt_quat){q[0], q[1], q[2], q[3]}));
    for (int c = 0; c < 3; c++)
        for (int rr = 0; rr < 3; rr++) m[4 * c + rr] = r.m[3 * rr + c] * s[c];
    for (int i = 0; i < 3; i++) m[12 + i] = t[i];
    return 0;
}

/* World transforms by walking the children lists from every root. */
static int build_world(ptu_glb *g, char *err, size_t errsz)
{
    json_t *nodes = json_object_get(g->json, "nodes");
    if (nodes && !json_is_array(nodes)) return ptu_fail(err, errsz, PT_EINVAL, "glb: \"nodes\" is not an array");
    g->nnode = nodes ? (int)json_array_size(nodes) : 0;
    int n = g->nnode;
    g->world = calloc((size_t)(n ? n : 1) * 16, sizeof(double));
    int *parent = malloc((size_t)(n ? n : 1) * sizeof *parent);
    int *done = calloc((size_t)(n ? n : 1), sizeof *done);
    double *local = malloc((size_t)(n ? n : 1) * 16 * sizeof(double));
    int rc = 0;
    if (!g->world || !parent || !done || !local) {
        rc = ptu_fail(err, errsz, PT_ENOMEM, "glb: out of memory");
        goto out;
    }
    for (int i = 0; i < n; i++) parent[i] = -1;
    for (int i = 0; i < n && rc == 0; i++) {
        json_t *node = json_array_get(nodes, (size_t)i);
        if (!json_is_object(node)) {
            rc = ptu_fail(err, errsz, PT_EINVAL, "glb: nodes[%d] is not an object", i);
            break;
        }
        rc = node_local(node, local + 16 * i, err, errsz, i);
        json_t *ch = json_object_get(node, "children");
        if (rc || !ch) continue;
        if (!json_is_array(ch)) {
            rc = ptu_fail(err, errsz, PT_EINVAL, "glb: nodes[%d].children is not an array", i);
            break;
        }
        for (size_t k = 0; k < json_array_size(ch); k++) {
            json_t *c = json_array_get(ch, k);
            json_int_t ci = json_is_integer(c) ? json_integer_value(c) : -1;
            if (ci < 0 || ci >= n || ci == i || parent[ci] != -1) {
                rc = ptu_fail(err, errsz, PT_EINVAL, "glb: nodes[%d].children[%zu] is not a valid, unshared node index", i, k);
                break;
            }
            parent[ci] = i;
        }
    }
    /* Resolve each node after its parent; a node still pending after n rounds lies on a cycle. */
    for (int round = 0; round <= n && rc == 0; round++) {
        int progress = 0, pending = 0;
        for (int i = 0; i < n; i++) {
            if (done[i]) continue;
            int p = parent[i];
            if (p < 0) memcpy(g->world + 16 * i, local + 16 * i, 16 * sizeof(double));
            else if (done[p]) mat_mul(g->world + 16 * p, local + 16 * i, g->world + 16 * i);
            else {
                pending++;
                continue;
            }
            done[i] = 1;
            progress++;
        }
        if (!pending) break;
        if (!progress) rc = ptu_fail(err, errsz, PT_EINVAL, "glb: the node hierarchy has a cycle");
    }
out:
    free(parent);
    free(done);
    free(local);
    return rc;
}

int ptu_glb_parse(ptu_glb *g, const unsigned char *data, size_t len, char *err, size_t errsz)
{
    memset(g, 0, sizeof *g);
    if (len < 20) return ptu_fail(err, errsz, PT_EINVAL, "glb: %zu bytes is too short for a GLB header", len);
    if (rd32(data) != GLB_MAGIC) return ptu_fail(err, errsz, PT_EINVAL, "glb: not a binary glTF file (bad magic)");
    if (rd32(data + 4) != 2) return ptu_fail(err, errsz, PT_EINVAL, "glb: version %u, only glTF 2 is read", rd32(data + 4));
    size_t total = rd32(data + 8);
    if (total > len) return ptu_fail(err, errsz, PT_EINVAL, "glb: header says %zu bytes, file has %zu", total, len);
    size_t off = 12;
    const unsigned char *json = NULL, *bin = NULL;
    size_t jsonlen = 0, binlen = 0;
    while (off + 8 <= total) {
        size_t clen = rd32(data + off);
        uint32_t type = rd32(data + off + 4);
        if (clen > total - off - 8) return ptu_fail(err, errsz, PT_EINVAL, "glb: chunk at byte %zu runs past the end", off);
        if (type == GLB_JSON && !json) json = data + off + 8, jsonlen = clen;
        else if (type == GLB_BIN && !bin) bin = data + off + 8, binlen = clen;
        off += 8 + ((clen + 3) & ~(size_t)3);
    }
    if (!json) return ptu_fail(err, errsz, PT_EINVAL, "glb: no JSON chunk");
    json_error_t je;
    g->json = json_loadb((const char *)json, jsonlen, 0, &je);
    if (!g->json || !json_is_object(g->json)) {
        int rc = ptu_fail(err, errsz, PT_EINVAL, "glb: JSON chunk: %s (line %d)", g->json ? "not an object" : je.text, je.line);
        ptu_glb_free(g);
        return rc;
    }
    if (bin) {
        g->bin = malloc(binlen ? binlen : 1);
        if (!g->bin) {
            ptu_glb_free(g);
            return ptu_fail(err, errsz, PT_ENOMEM, "glb: out of memory");
        }
        memcpy(g->bin, bin, binlen);
        g->binlen = binlen;
    }
    int rc = build_world(g, err, errsz);
    if (rc) ptu_glb_free(g);
    return rc;
}

int ptu_glb_load(ptu_glb *g, const char *path, char *err, size_t errsz)
{
    memset(g, 0, sizeof *g);
    FILE *f = fopen(path, "rb");
    if (!f) return ptu_fail(err, errsz, PT_ENOENT, "glb: cannot open %s", path);
    unsigned char *buf = NULL;
    size_t len = 0, cap = 0;
    for (;;) {
        if (len == cap) {
            cap = cap ? 2 * cap : 1 << 20;
            unsigned char *nb = realloc(buf, cap);
            if (!nb) {
                free(buf);
                fclose(f);
                return ptu_fail(err, errsz, PT_ENOMEM, "glb: out of memory reading %s", path);
            }
            buf = nb;
        }
        size_t got = fread(buf + len, 1, cap - len, f);
        len += got;
        if (got == 0) break;
    }
    int ioerr = ferror(f);
    fclose(f);
    int rc = ioerr ? ptu_fail(err, errsz, PT_EIO, "glb: read error on %s", path) : ptu_glb_parse(g, buf, len, err, errsz);
    free(buf);
    return rc;
}

int ptu_glb_find_node(const ptu_glb *g, const char *name)
{
    json_t *nodes = json_object_get(g->json, "nodes");
    for (int i = 0; i < g->nnode; i++) {
        const char *s = json_string_value(json_object_get(json_array_get(nodes, (size_t)i), "name"));
        if (s && !strcmp(s, name)) return i;
    }
    return -1;
}

static int get_index(json_t *obj, const char *key, json_int_t *out)
{
    json_t *v = json_object_get(obj, key);
    if (!v) return 0;
    if (!json_is_integer(v) || json_integer_value(v) < 0) return -1;
    *out = json_integer_value(v);
    return 1;
}

typedef struct {
    const unsigned char *base;
    size_t count, stride;
    int comp, ncomp; /* component type and count */
} accessor_view;

static int comp_size(int comp) { return comp == 5126 || comp == 5125 ? 4 : comp == 5123 ? 2 : comp == 5121 ? 1 : 0; }

/* Resolves an accessor to a byte range of the BIN chunk, checked for bounds. */
static int accessor(const ptu_glb *g, json_int_t ai, accessor_view *av, char *err, size_t errsz)
{
    json_t *acc = json_array_get(json_object_get(g->json, "accessors"), (size_t)ai);
    if (!json_is_object(acc)) return ptu_fail(err, errsz, PT_EINVAL, "glb: accessor %lld does not exist", (long long)ai);
    if (json_object_get(acc, "sparse")) return ptu_fail(err, errsz, PT_EINVAL, "glb: accessor %lld is sparse (not read)", (long long)ai);
    json_int_t bvi = -1, aoff = 0, count = -1, comp = -1;
    if (get_index(acc, "bufferView", &bvi) != 1 || get_index(acc, "byteOffset", &aoff) < 0 ||
        get_index(acc, "count", &count) != 1 || get_index(acc, "componentType", &comp) != 1)
        return ptu_fail(err, errsz, PT_EINVAL, "glb: accessor %lld lacks a valid bufferView, count or componentType", (long long)ai);
    const char *type = json_string_value(json_object_get(acc, "type"));
    int ncomp = !type ? 0 : !strcmp(type, "SCALAR") ? 1 : !strcmp(type, "VEC3") ? 3 : 0;
    if (!ncomp || !comp_size((int)comp))
        return ptu_fail(err, errsz, PT_EINVAL, "glb: accessor %lld has type %s / componentType %lld, not read", (long long)ai,
                    type ? type : "(none)", (long long)comp);
    json_t *bv = json_array_get(json_object_get(g->json, "bufferViews"), (size_t)bvi);
    json_int_t buf = 0, voff = 0, vlen = -1, stride = 0;
    if (!json_is_object(bv) || get_index(bv, "buffer", &buf) < 0 || get_index(bv, "byteOffset", &voff) < 0 ||
        get_index(bv, "byteLength", &vlen) != 1 || get_index(bv, "byteStride", &stride) < 0)
        return ptu_fail(err, errsz, PT_EINVAL, "glb: bufferView %lld is missing or malformed", (long long)bvi);
    json_t *b = json_array_get(json_object_get(g->json, "buffers"), (size_t)buf);
    if (buf != 0 || !json_is_object(b) || json_object_get(b, "uri"))
        return ptu_fail(err, errsz, PT_EINVAL, "glb: bufferView %lld refers to an external buffer (only the BIN chunk is read)",
                    (long long)bvi);
    size_t esize = (size_t)comp_size((int)comp) * (size_t)ncomp;
    size_t st = stride ? (size_t)stride : esize;
    if (st < esize || (size_t)voff > g->binlen || (size_t)vlen > g->binlen - (size_t)voff || (size_t)aoff > (size_t)vlen ||
        (count > 0 && (size_t)aoff + (size_t)(count - 1) * st + esize > (size_t)vlen))
        return ptu_fail(err, errsz, PT_EINVAL, "glb: accessor %lld runs past its bufferView or the BIN chunk", (long long)ai);
    av->base = g->bin + voff + aoff;
    av->count = (size_t)count;
    av->stride = st;
    av->comp = (int)comp;
    av->ncomp = ncomp;
    return 0;
}

static double read_float(const unsigned char *p)
{
    uint32_t u = rd32(p);
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

static long long read_index(const accessor_view *av, size_t i)
{
    const unsigned char *p = av->base + i * av->stride;
    if (av->comp == 5121) return p[0];
    if (av->comp == 5123) return p[0] | p[1] << 8;
    return rd32(p);
}

int ptu_glb_node_triangles(const ptu_glb *g, int node, anat_builder *out, char *err, size_t errsz)
{
    if (node < 0 || node >= g->nnode) return ptu_fail(err, errsz, PT_EINVAL, "glb: node %d does not exist", node);
    json_t *nd = json_array_get(json_object_get(g->json, "nodes"), (size_t)node);
    json_int_t mi = -1;
    if (get_index(nd, "mesh", &mi) != 1) return ptu_fail(err, errsz, PT_EINVAL, "glb: node %d has no mesh", node);
    json_t *mesh = json_array_get(json_object_get(g->json, "meshes"), (size_t)mi);
    json_t *prims = json_object_get(mesh, "primitives");
    if (!json_is_array(prims)) return ptu_fail(err, errsz, PT_EINVAL, "glb: mesh %lld has no primitives", (long long)mi);
    const double *w = g->world + 16 * node;
    double det = w[0] * (w[5] * w[10] - w[9] * w[6]) - w[4] * (w[1] * w[10] - w[9] * w[2]) + w[8] * (w[1] * w[6] - w[5] * w[2]);
    int added = 0;
    for (size_t pi = 0; pi < json_array_size(prims); pi++) {
        json_t *prim = json_array_get(prims, pi);
        json_int_t mode = 4, pos = -1, ind = -1;
        if (get_index(prim, "mode", &mode) < 0 || mode != 4)
            return ptu_fail(err, errsz, PT_EINVAL, "glb: mesh %lld primitive %zu is not a triangle list", (long long)mi, pi);
        if (get_index(json_object_get(prim, "attributes"), "POSITION", &pos) != 1)
            return ptu_fail(err, errsz, PT_EINVAL, "glb: mesh %lld primitive %zu has no POSITION", (long long)mi, pi);
        accessor_view pv, iv;
        int rc = accessor(g, pos, &pv, err, errsz);
        if (rc) return rc;
        if (pv.comp != 5126 || pv.ncomp != 3)
            return ptu_fail(err, errsz, PT_EINVAL, "glb: mesh %lld POSITION is not float32 VEC3", (long long)mi);
        int hasind = get_index(prim, "indices", &ind);
        if (hasind < 0) return ptu_fail(err, errsz, PT_EINVAL, "glb: mesh %lld primitive %zu: bad indices", (long long)mi, pi);
        size_t nidx = pv.count;
        if (hasind) {
            if ((rc = accessor(g, ind, &iv, err, errsz))) return rc;
            if (iv.ncomp != 1 || iv.comp == 5126)
                return ptu_fail(err, errsz, PT_EINVAL, "glb: mesh %lld indices are not unsigned integers", (long long)mi);
            nidx = iv.count;
        }
        if (nidx % 3) return ptu_fail(err, errsz, PT_EINVAL, "glb: mesh %lld: %zu indices is not a whole number of triangles", (long long)mi, nidx);
        int base = out->nv;
        for (size_t i = 0; i < pv.count; i++) {
            const unsigned char *p = pv.base + i * pv.stride;
            double x = read_float(p), y = read_float(p + 4), z = read_float(p + 8);
            if (!isfinite(x) || !isfinite(y) || !isfinite(z))
                return ptu_fail(err, errsz, PT_EINVAL, "glb: mesh %lld vertex %zu is not finite", (long long)mi, i);
            anat_add_vert(out, ptu_v3(w[0] * x + w[4] * y + w[8] * z + w[12], w[1] * x + w[5] * y + w[9] * z + w[13],
                                      w[2] * x + w[6] * y + w[10] * z + w[14]));
        }
        for (size_t i = 0; i < nidx; i += 3) {
            long long k[3];
            for (int j = 0; j < 3; j++) {
                k[j] = hasind ? read_index(&iv, i + j) : (long long)(i + j);
                if (k[j] >= (long long)pv.count)
                    return ptu_fail(err, errsz, PT_EINVAL, "glb: mesh %lld index %lld out of range (%zu vertices)", (long long)mi, k[j], pv.count);
            }
            /* A mirroring transform flips the winding; swap to keep the outside outside. */
            if (det < 0) anat_add_tri(out, base + (int)k[0], base + (int)k[2], base + (int)k[1]);
            else anat_add_tri(out, base + (int)k[0], base + (int)k[1], base + (int)k[2]);
            added++;
        }
        if (out->failed) return ptu_fail(err, errsz, PT_ENOMEM, "glb: out of memory");
    }
    return added;
}
