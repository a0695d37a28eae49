/* Mesh readers and writers on small hand-written files of each format: the same two
 * tetrahedra from every tetrahedral format, the same surface from ASCII and binary STL and
 * OBJ, round trips through the writers, and malformed input named by line or byte. */
#include "check.h"
#include "partus/mesh.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const double want_nodes[15] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
static const int want_elems[8] = {0, 1, 2, 3, 1, 2, 3, 4};

static void check_two_tets(const pt_tetmesh *m)
{
    CHECK_EQ_INT(m->nnode, 5);
    CHECK_EQ_INT(m->nelem, 2);
    if (m->nnode != 5 || m->nelem != 2) return;
    for (int k = 0; k < 15; k++) CHECK_NEAR(m->node[k], want_nodes[k], 0);
    for (int k = 0; k < 8; k++) CHECK_EQ_INT(m->elem[k], want_elems[k]);
    char err[256];
    CHECK_MSG(pt_tetmesh_check(m, 1e-9, err, sizeof err) == 0, "%s", err);
}

static const char *msh22 =
    "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n3 1 \"tissue\"\n$EndPhysicalNames\n"
    "$Nodes\n5\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n$EndNodes\n"
    "$Elements\n4\n1 15 2 0 1 1\n2 2 2 0 1 1 2 3\n3 4 2 1 1 1 2 3 4\n4 4 2 1 1 2 3 4 5\n$EndElements\n";

static const char *msh41 =
    "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Entities\n0 0 0 1\n1 0 0 0 1 1 1 0 0\n$EndEntities\n"
    "$Nodes\n2 5 1 5\n3 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n3 1 0 2\n4\n5\n0 0 1\n1 1 1\n$EndNodes\n"
    "$Elements\n2 3 1 3\n2 1 2 1\n1 1 2 3\n3 1 4 2\n2 1 2 3 4\n3 2 3 4 5\n$EndElements\n";

static const char *inp =
    "** a comment\n*HEADING\ntwo tetrahedra\n*NODE, NSET=ALL\n1, 0, 0, 0\n2, 1., 0., 0.\n3, 0, 1, 0\n4, 0, 0, 1\n"
    "5, 1, 1, 1\n*ELEMENT, TYPE=S3, ELSET=SKIN\n10, 1, 2, 3\n*Element, type=C3D4, elset=TISSUE\n20, 1, 2, 3, 4\n"
    "21, 2, 3,\n 4, 5\n*END STEP\n";

static const char *vtk3 =
    "# vtk DataFile Version 3.0\ntwo tetrahedra\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 5 float\n"
    "0 0 0 1 0 0 0 1 0\n0 0 1 1 1 1\nCELLS 3 14\n4 0 1 2 3\n4 1 2 3 4\n3 0 1 2\nCELL_TYPES 3\n10\n10\n5\n"
    "POINT_DATA 5\nSCALARS s float 1\n";

static const char *vtk51 =
    "# vtk DataFile Version 5.1\ntwo tetrahedra\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 5 float\n"
    "0 0 0 1 0 0 0 1 0 0 0 1 1 1 1\nCELLS 3 8\nOFFSETS vtktypeint64\n0 4 8\nCONNECTIVITY vtktypeint64\n"
    "0 1 2 3 1 2 3 4\nCELL_TYPES 2\n10\n10\n";

static void reads_tetrahedral_formats(void)
{
    pt_tetmesh m;
    char err[256];
    CHECK_MSG(pt_mesh_read_msh(msh22, strlen(msh22), &m, err, sizeof err) == 0, "%s", err);
    check_two_tets(&m);
    pt_tetmesh_free(&m);
    CHECK_MSG(pt_mesh_read_msh(msh41, strlen(msh41), &m, err, sizeof err) == 0, "%s", err);
    check_two_tets(&m);
    pt_tetmesh_free(&m);
    CHECK_MSG(pt_mesh_read_inp(inp, strlen(inp), &m, err, sizeof err) == 0, "%s", err);
    check_two_tets(&m);
    pt_tetmesh_free(&m);
    CHECK_MSG(pt_mesh_read_vtk(vtk3, strlen(vtk3), &m, err, sizeof err) == 0, "%s", err);
    check_two_tets(&m);
    pt_tetmesh_free(&m);
    CHECK_MSG(pt_mesh_read_vtk(vtk51, strlen(vtk51), &m, err, sizeof err) == 0, "%s", err);
    check_two_tets(&m);
    pt_tetmesh_free(&m);
}

/* Replaces the first occurrence of a in s by b (into a static buffer). */
static const char *edit(const char *s, const char *a, const char *b)
{
    static char buf[4096];
    const char *p = strstr(s, a);
    if (!p) return s;
    snprintf(buf, sizeof buf, "%.*s%s%s", (int)(p - s), s, b, p + strlen(a));
    return buf;
}

typedef int (*tet_reader)(const char *, size_t, pt_tetmesh *, char *, size_t);

static void expect_tet_error(tet_reader r, const char *text, const char *needle)
{
    pt_tetmesh m;
    char err[256] = "";
    CHECK(r(text, strlen(text), &m, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, needle) != NULL, "message '%s' lacks '%s'", err, needle);
    CHECK(m.node == NULL && m.elem == NULL && m.nnode == 0);
}

static void malformed_tetrahedral_files(void)
{
    expect_tet_error(pt_mesh_read_msh, edit(msh22, "3 0 1 0\n", "3 0 1\n"), "msh line 12");
    expect_tet_error(pt_mesh_read_msh, edit(msh22, "2.2 0 8", "2.2 1 8"), "binary");
    expect_tet_error(pt_mesh_read_msh, edit(msh22, "2.2 0 8", "3.0 0 8"), "version 3");
    expect_tet_error(pt_mesh_read_msh, edit(msh22, "1 1 2 3 4\n", "1 1 2 3 9\n"), "msh line 20: element refers to undefined node 9");
    expect_tet_error(pt_mesh_read_msh, edit(msh22, "$EndElements\n", ""), "msh line");
    expect_tet_error(pt_mesh_read_msh, edit(msh22, "$EndNodes", "$EndNode"), "msh line 15: expected $EndNodes");
    expect_tet_error(pt_mesh_read_msh, edit(msh22, "2 1 0 0\n", "1 1 0 0\n"), "node id 1 appears twice");
    expect_tet_error(pt_mesh_read_msh, edit(msh41, "3 1 4 2\n", "3 1 4 9\n"), "msh line");
    expect_tet_error(pt_mesh_read_msh, "", "msh line 1: expected $MeshFormat");
    expect_tet_error(pt_mesh_read_inp, edit(inp, "2, 1., 0., 0.", "2, 1., zero, 0."), "inp line 6");
    expect_tet_error(pt_mesh_read_inp, edit(inp, "20, 1, 2, 3, 4", "20, 1, 2, 3, 4, 5"), "inp line 13");
    expect_tet_error(pt_mesh_read_inp, edit(inp, "type=C3D4", "type=C3D10"), "inp: no 4-node tetrahedra");
    expect_tet_error(pt_mesh_read_inp, edit(inp, "*HEADING", "*INCLUDE, INPUT=x.inp"), "inp line 2: *INCLUDE");
    expect_tet_error(pt_mesh_read_vtk, edit(vtk3, "CELL_TYPES 3\n10\n10\n5", "CELL_TYPES 2\n10\n10"), "CELL_TYPES counts 2");
    expect_tet_error(pt_mesh_read_vtk, edit(vtk3, "ASCII", "BINARY"), "vtk line 3: only ASCII");
    expect_tet_error(pt_mesh_read_vtk, edit(vtk3, "4 1 2 3 4", "4 1 2 3 7"), "undefined node 7");
    expect_tet_error(pt_mesh_read_vtk, edit(vtk3, "0 0 1 1 1 1", "0 0 1 1 1"), "vtk line");
}

static const double tet_corners[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
static const int tet_faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

static void check_tet_surface(const pt_surfmesh *s)
{
    CHECK_EQ_INT(s->nvert, 4);
    CHECK_EQ_INT(s->ntri, 4);
    if (s->nvert != 4 || s->ntri != 4) return;
    /* Every triangle's corners are at the listed positions in order. */
    for (int t = 0; t < 4; t++)
        for (int c = 0; c < 3; c++)
            for (int i = 0; i < 3; i++) CHECK_NEAR(s->vert[3 * s->tri[3 * t + c] + i], tet_corners[tet_faces[t][c]][i], 0);
}

static void reads_surface_formats(void)
{
    char ascii[2048];
    size_t n = (size_t)snprintf(ascii, sizeof ascii, "solid tet\n");
    for (int t = 0; t < 4; t++) {
        n += (size_t)snprintf(ascii + n, sizeof ascii - n, "  facet normal 0 0 0\n    outer loop\n");
        for (int c = 0; c < 3; c++) {
            const double *p = tet_corners[tet_faces[t][c]];
            n += (size_t)snprintf(ascii + n, sizeof ascii - n, "      vertex %g %g %g\n", p[0], p[1], p[2]);
        }
        n += (size_t)snprintf(ascii + n, sizeof ascii - n, "    endloop\n  endfacet\n");
    }
    n += (size_t)snprintf(ascii + n, sizeof ascii - n, "endsolid tet\n");
    pt_surfmesh s;
    char err[256];
    CHECK_MSG(pt_mesh_read_stl(ascii, n, &s, err, sizeof err) == 0, "%s", err);
    check_tet_surface(&s);
    pt_surfmesh_free(&s);

    /* The same as binary, with a header that starts with "solid" as some exporters write. */
    unsigned char bin[84 + 4 * 50];
    memset(bin, 0, sizeof bin);
    memcpy(bin, "solid binary", 12);
    bin[80] = 4;
    for (int t = 0; t < 4; t++)
        for (int c = 0; c < 3; c++)
            for (int i = 0; i < 3; i++) {
                float f = (float)tet_corners[tet_faces[t][c]][i];
                uint32_t u;
                memcpy(&u, &f, 4);
                unsigned char *p = bin + 84 + 50 * t + 12 + 12 * c + 4 * i;
                p[0] = u & 255, p[1] = (u >> 8) & 255, p[2] = (u >> 16) & 255, p[3] = u >> 24;
            }
    CHECK_MSG(pt_mesh_read_stl((const char *)bin, sizeof bin, &s, err, sizeof err) == 0, "%s", err);
    check_tet_surface(&s);
    pt_surfmesh_free(&s);

    const char *obj = "# tetrahedron\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\n"
                      "f 1 3 2\nf 1//1 2//1 4//1\nf -4/1 -1/1 -2/1\ng side\nf 2 3 4\n";
    CHECK_MSG(pt_mesh_read_obj(obj, strlen(obj), &s, err, sizeof err) == 0, "%s", err);
    check_tet_surface(&s);
    pt_surfmesh_free(&s);
    /* A quad becomes two triangles. */
    const char *quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
    CHECK_MSG(pt_mesh_read_obj(quad, strlen(quad), &s, err, sizeof err) == 0, "%s", err);
    CHECK_EQ_INT(s.ntri, 2);
    pt_surfmesh_free(&s);

    /* Malformed: the line or byte is named and nothing is returned. */
    char broken[2048];
    snprintf(broken, sizeof broken, "%s", ascii);
    char *p = strstr(broken, "    endloop");
    memcpy(p, "    endlop ", 11);
    CHECK(pt_mesh_read_stl(broken, strlen(broken), &s, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "stl line 7: expected 'endloop'") != NULL, "message: %s", err);
    CHECK(s.vert == NULL);
    CHECK(pt_mesh_read_stl((const char *)bin, sizeof bin - 7, &s, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "stl line") != NULL, "message: %s", err);
    bin[84 + 12] = 0xff, bin[84 + 13] = 0xff, bin[84 + 14] = 0xff, bin[84 + 15] = 0x7f; /* NaN */
    CHECK(pt_mesh_read_stl((const char *)bin, sizeof bin, &s, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "stl byte 96") != NULL, "message: %s", err);
    const char *badobj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 7\n";
    CHECK(pt_mesh_read_obj(badobj, strlen(badobj), &s, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "obj line 6: face refers to vertex 7 of 4") != NULL, "message: %s", err);
    const char *badv = "v 0 0\nf 1 2 3\n";
    CHECK(pt_mesh_read_obj(badv, strlen(badv), &s, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "obj line 1") != NULL, "message: %s", err);
}

static char tmpdir[64];

static void make_tmpdir(void)
{
    snprintf(tmpdir, sizeof tmpdir, "/tmp/partus_mesh_XXXXXX");
    CHECK(mkdtemp(tmpdir) != NULL);
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    size_t r = fread(b, 1, (size_t)n, f);
    b[r] = 0;
    fclose(f);
    return b;
}

static void writers_round_trip(void)
{
    make_tmpdir();
    pt_tetmesh m, back;
    char err[256], path[128];
    CHECK(pt_mesh_read_msh(msh22, strlen(msh22), &m, err, sizeof err) == 0);
    snprintf(path, sizeof path, "%s/two.inp", tmpdir);
    CHECK_MSG(pt_mesh_write_inp(path, &m, err, sizeof err) == 0, "%s", err);
    CHECK_MSG(pt_mesh_load_tet(path, &back, err, sizeof err) == 0, "%s", err);
    check_two_tets(&back);
    pt_tetmesh_free(&back);

    pt_vtu_series s;
    CHECK_MSG(pt_vtu_series_open(&s, tmpdir, "tissue", err, sizeof err) == 0, "%s", err);
    double disp[15] = {0};
    for (int k = 0; k < 3; k++) {
        disp[3 * 4 + 1] = 0.5 * k;
        CHECK_MSG(pt_vtu_series_add(&s, &m, disp, 0.01 * k, err, sizeof err) == 0, "%s", err);
    }
    CHECK_EQ_INT(s.nframes, 3);
    snprintf(path, sizeof path, "%s/tissue.pvd", tmpdir);
    char *pvd = slurp(path);
    CHECK(pvd != NULL);
    if (pvd) {
        CHECK(strstr(pvd, "<DataSet timestep=\"0.02\" group=\"\" part=\"0\" file=\"tissue_00002.vtu\"/>") != NULL);
        int sets = 0;
        for (char *p = pvd; (p = strstr(p, "<DataSet")); p++) sets++;
        CHECK_EQ_INT(sets, 3);
    }
    free(pvd);
    snprintf(path, sizeof path, "%s/tissue_00002.vtu", tmpdir);
    char *vtu = slurp(path);
    CHECK(vtu != NULL);
    if (vtu) {
        CHECK(strstr(vtu, "NumberOfPoints=\"5\" NumberOfCells=\"2\"") != NULL);
        /* Node 5 at (1, 1, 1) displaced by 1.0 in y. */
        CHECK(strstr(vtu, "\n1 2 1\n") != NULL);
        CHECK(strstr(vtu, "\n1 2 3 4\n") != NULL);
    }
    free(vtu);
    pt_vtu_series_close(&s);
    CHECK(pt_vtu_series_open(&s, tmpdir, "a/b", err, sizeof err) != 0);
    CHECK(pt_vtu_series_open(&s, "/nonexistent/dir", "x", err, sizeof err) == 0);
    CHECK(pt_vtu_series_add(&s, &m, NULL, 0, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "/nonexistent/dir/x_00000.vtu") != NULL, "message: %s", err);
    CHECK_EQ_INT(s.nframes, 0);
    pt_vtu_series_close(&s);

    CHECK(pt_mesh_load_tet("/nonexistent/a.msh", &back, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "/nonexistent/a.msh") != NULL, "message: %s", err);
    CHECK(pt_mesh_load_tet("mesh.stl", &back, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "unknown tetrahedral mesh extension") != NULL, "message: %s", err);
    pt_surfmesh sm;
    CHECK(pt_mesh_load_surface("mesh.msh", &sm, err, sizeof err) != 0);
    /* A malformed file names the file and the line. */
    snprintf(path, sizeof path, "%s/bad.vtk", tmpdir);
    FILE *f = fopen(path, "w");
    fputs(edit(vtk3, "ASCII", "BINARY"), f);
    fclose(f);
    CHECK(pt_mesh_load_tet(path, &back, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "bad.vtk: vtk line 3") != NULL, "message: %s", err);
    pt_tetmesh_free(&m);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", tmpdir);
    CHECK(system(cmd) == 0);
}

CHECK_MAIN("mesh_io", CASE(reads_tetrahedral_formats), CASE(malformed_tetrahedral_files), CASE(reads_surface_formats),
           CASE(writers_round_trip))
