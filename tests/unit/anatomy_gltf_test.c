/* Binary glTF reader: GLB files the test writes itself (a cube under a two-level node hierarchy
 * with translation, rotation, scale and a matrix; uint8/uint16/uint32 and no indices; a mirror),
 * checked against the transforms applied by hand; malformed files rejected with a message; and
 * the public Visible Human Female pelvis release when the anatomy mirror is present. */
#include <jansson.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "gltf.h"
#include "partus/anatomy.h"
#include "partus/error.h"

static const float cube_v[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
static const int cube_t[12][3] = {{0, 3, 2}, {0, 2, 1}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                                  {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};

static void put32(unsigned char *p, uint32_t v)
{
    for (int i = 0; i < 4; i++) p[i] = (unsigned char)(v >> (8 * i));
}

/* A GLB of one cube: BIN = indices (index_size bytes each, 0 = none) then positions. */
static unsigned char *make_glb(int index_size, const char *nodes_json, size_t *len)
{
    unsigned char bin[512];
    size_t ib = 0;
    if (index_size)
        for (int t = 0; t < 12; t++)
            for (int k = 0; k < 3; k++) {
                uint32_t v = (uint32_t)cube_t[t][k];
                for (int b = 0; b < index_size; b++) bin[ib++] = (unsigned char)(v >> (8 * b));
            }
    size_t pos_off = (ib + 3) & ~(size_t)3;
    memset(bin + ib, 0, pos_off - ib);
    size_t nvert = index_size ? 8 : 36;
    for (size_t i = 0; i < nvert; i++) {
        const float *v = index_size ? cube_v[i] : cube_v[cube_t[i / 3][i % 3]];
        memcpy(bin + pos_off + 12 * i, v, 12);
    }
    size_t binlen = pos_off + 12 * nvert;
    int comp = index_size == 1 ? 5121 : index_size == 2 ? 5123 : 5125;
    char json[2048];
    if (index_size)
        snprintf(json, sizeof json,
                 "{\"asset\":{\"version\":\"2.0\"},\"nodes\":%s,\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":1},"
                 "\"indices\":0}]}],\"accessors\":[{\"bufferView\":0,\"componentType\":%d,\"count\":36,\"type\":\"SCALAR\"},"
                 "{\"bufferView\":1,\"componentType\":5126,\"count\":8,\"type\":\"VEC3\"}],\"bufferViews\":[{\"buffer\":0,"
                 "\"byteLength\":%zu},{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":96,\"byteStride\":12}],\"buffers\":"
                 "[{\"byteLength\":%zu}]}",
                 nodes_json, comp, ib, pos_off, binlen);
    else
        snprintf(json, sizeof json,
                 "{\"asset\":{\"version\":\"2.0\"},\"nodes\":%s,\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}],"
                 "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":36,\"type\":\"VEC3\"}],\"bufferViews\":"
                 "[{\"buffer\":0,\"byteLength\":%zu}],\"buffers\":[{\"byteLength\":%zu}]}",
                 nodes_json, binlen, binlen);
    size_t jl = strlen(json), jpad = (jl + 3) & ~(size_t)3, bpad = (binlen + 3) & ~(size_t)3;
    *len = 12 + 8 + jpad + 8 + bpad;
    unsigned char *g = calloc(1, *len);
    put32(g, 0x46546C67u);
    put32(g + 4, 2);
    put32(g + 8, (uint32_t)*len);
    put32(g + 12, (uint32_t)jpad);
    put32(g + 16, 0x4E4F534Au);
    memcpy(g + 20, json, jl);
    memset(g + 20 + jl, ' ', jpad - jl);
    put32(g + 20 + jpad, (uint32_t)bpad);
    put32(g + 24 + jpad, 0x004E4942u);
    memcpy(g + 28 + jpad, bin, binlen);
    return g;
}

/* Root rotates 90 degrees about z; its child translates by (1, 2, 3) and scales by 2. */
static const char two_level[] =
    "[{\"name\":\"root\",\"children\":[1],\"rotation\":[0,0,0.7071067811865476,0.7071067811865476]},"
    "{\"name\":\"cube\",\"mesh\":0,\"translation\":[1,2,3],\"scale\":[2,2,2]}]";

static pt_vec3 expected_two_level(const float *v)
{
    pt_vec3 p = ptu_v3(1 + 2 * v[0], 2 + 2 * v[1], 3 + 2 * v[2]);
    return ptu_v3(-p.y, p.x, p.z); /* 90 degrees about z */
}

static void load_cube(int index_size, const char *nodes, pt_trimesh *m, int expect_nvert)
{
    size_t len;
    unsigned char *data = make_glb(index_size, nodes, &len);
    ptu_glb g;
    char err[256] = "";
    CHECK_EQ_INT(ptu_glb_parse(&g, data, len, err, sizeof err), 0);
    CHECK_MSG(!err[0], "%s", err);
    free(data);
    int node = ptu_glb_find_node(&g, "cube");
    CHECK(node >= 0);
    anat_builder b = {0};
    CHECK_EQ_INT(ptu_glb_node_triangles(&g, node, &b, err, sizeof err), 12);
    CHECK_EQ_INT(b.nv, expect_nvert);
    b.nv = anat_weld(b.v, b.nv, b.t, &b.nt, 1e-9);
    CHECK_EQ_INT(b.nv, 8);
    CHECK_EQ_INT(anat_finish(&b, m, err, sizeof err), 0);
    ptu_glb_free(&g);
}

static void glb_hierarchy_and_index_types(void)
{
    int sizes[] = {1, 2, 4, 0};
    for (int k = 0; k < 4; k++) {
        pt_trimesh m;
        load_cube(sizes[k], two_level, &m, sizes[k] ? 8 : 36);
        int nb, nn;
        anat_edge_defects(&m, &nb, &nn);
        CHECK_EQ_INT(nb + nn, 0);
        CHECK_NEAR(anat_volume(&m), 8.0, 1e-9);
        /* Every cube corner lands where the hand-applied transforms put it. */
        for (int i = 0; i < 8; i++) {
            pt_vec3 e = expected_two_level(cube_v[i]);
            double best = 1e9;
            for (int j = 0; j < m.nvert; j++) best = fmin(best, ptu_v3_norm(ptu_v3_sub(ptu_v3_load(m.vert + 3 * j), e)));
            CHECK_NEAR(best, 0, 1e-6);
        }
        ptu_trimesh_free(&m);
    }
}

static void glb_matrix_and_mirror(void)
{
    /* Column-major matrix: x -> -x (a mirror) and a translation of 5 along y. */
    pt_trimesh m;
    load_cube(2, "[{\"name\":\"cube\",\"mesh\":0,\"matrix\":[-1,0,0,0, 0,1,0,0, 0,0,1,0, 0,5,0,1]}]", &m, 8);
    double lo[3], hi[3];
    ptu_trimesh_bounds(&m, lo, hi);
    CHECK_NEAR(lo[0], -1, 1e-12);
    CHECK_NEAR(hi[0], 0, 1e-12);
    CHECK_NEAR(lo[1], 5, 1e-12);
    CHECK_NEAR(anat_volume(&m), 1.0, 1e-9); /* winding swapped: still outward */
    ptu_trimesh_free(&m);
}

static void expect_reject(unsigned char *data, size_t len, const char *needle)
{
    ptu_glb g;
    char err[256] = "";
    int rc = ptu_glb_parse(&g, data, len, err, sizeof err);
    if (rc == 0) {
        /* Structure parsed; the mesh itself must then be refused. */
        anat_builder b = {0};
        rc = ptu_glb_node_triangles(&g, ptu_glb_find_node(&g, "cube"), &b, err, sizeof err);
        anat_builder_free(&b);
        ptu_glb_free(&g);
    } else {
        CHECK(g.json == NULL && g.bin == NULL);
    }
    CHECK_MSG(rc < 0, "accepted a bad GLB (%s)", needle);
    CHECK_MSG(strstr(err, needle) != NULL, "error \"%s\" lacks \"%s\"", err, needle);
}

static void glb_errors(void)
{
    size_t len;
    unsigned char *d = make_glb(2, two_level, &len);
    d[0] = 'X';
    expect_reject(d, len, "magic");
    d[0] = 'g';
    expect_reject(d, 40, "header says");
    d[14] = 0x7f; /* JSON chunk length beyond the file */
    expect_reject(d, len, "past the end");
    free(d);
    d = make_glb(2, two_level, &len);
    expect_reject(d, 10, "too short");
    d[4] = 1;
    expect_reject(d, len, "version 1");
    free(d);
    /* An index beyond the 8 vertices. */
    d = make_glb(2, two_level, &len);
    size_t jl = d[12] | d[13] << 8;
    d[20 + jl + 8] = 200;
    expect_reject(d, len, "out of range");
    free(d);
    /* A cycle in the hierarchy, and a node without a mesh. */
    d = make_glb(2, "[{\"name\":\"a\",\"children\":[1]},{\"name\":\"cube\",\"mesh\":0,\"children\":[0]}]", &len);
    expect_reject(d, len, "cycle");
    free(d);
    d = make_glb(2, "[{\"name\":\"cube\"}]", &len);
    expect_reject(d, len, "no mesh");
    free(d);
    /* JSON that is not JSON. */
    d = make_glb(2, "[{\"name\":\"cube\",}", &len);
    expect_reject(d, len, "JSON chunk");
    free(d);
    ptu_glb g;
    char err[256] = "";
    CHECK_EQ_INT(ptu_glb_load(&g, "/nonexistent/x.glb", err, sizeof err), PT_ENOENT);
    CHECK(strstr(err, "cannot open") != NULL);
}

/* The public release: four nodes per side and bone, each a closed mesh once coincident vertices
 * are welded; triangle counts as the mirror's README states for the merged OBJ parts. */
static void glb_vhf_release(void)
{
    char buf[1024], path[1200];
    const char *dir = pt_anatomy_dir(getenv("PARTUS_ROOT"), buf, sizeof buf);
    snprintf(path, sizeof path, "%s/VH_F_Pelvis.glb", dir ? dir : "");
    if (!dir || access(path, R_OK) != 0) {
        printf("note: %s absent, the release check is skipped\n", path);
        return;
    }
    ptu_glb g;
    char err[256] = "";
    CHECK_EQ_INT(ptu_glb_load(&g, path, err, sizeof err), 0);
    const char *names[] = {"VH_F_sacrum", "VH_F_coccyx", "VH_F_pubis_compact_bone_L", "VH_F_ilium_compact_bone_L",
                           "VH_F_ischium_compact_bone_L"};
    int expect[] = {19636, 1390, 5376, 12684, 5392};
    int hip = 0;
    for (int k = 0; k < 5; k++) {
        int node = ptu_glb_find_node(&g, names[k]);
        CHECK_MSG(node >= 0, "no node %s", names[k]);
        anat_builder b = {0};
        CHECK_EQ_INT(ptu_glb_node_triangles(&g, node, &b, err, sizeof err), expect[k]);
        b.nv = anat_weld(b.v, b.nv, b.t, &b.nt, 1e-7);
        pt_trimesh m;
        CHECK_EQ_INT(anat_finish(&b, &m, err, sizeof err), 0);
        int nb, nn;
        anat_edge_defects(&m, &nb, &nn);
        CHECK_EQ_INT(nb, 0);
        CHECK_EQ_INT(nn, 0);
        CHECK(anat_volume(&m) > 0);
        if (k >= 2) hip += m.ntri;
        ptu_trimesh_free(&m);
    }
    CHECK_EQ_INT(hip, 23452);
    ptu_glb_free(&g);
}

CHECK_MAIN("anatomy_gltf", CASE(glb_hierarchy_and_index_types), CASE(glb_matrix_and_mirror), CASE(glb_errors),
           CASE(glb_vhf_release))
