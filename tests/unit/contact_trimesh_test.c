/* Triangle meshes: OBJ reading (and its errors), orientation of the procedural meshes checked by
 * their enclosed volume against the analytic one, pseudonormals and active edges. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "trimesh.h"

/* Enclosed volume by the divergence theorem; positive when the triangles face outwards. */
static double signed_volume(const pt_trimesh *m)
{
    double v = 0;
    for (int t = 0; t < m->ntri; t++) {
        pt_vec3 a = ptu_v3_load(m->vert + 3 * m->tri[3 * t]), b = ptu_v3_load(m->vert + 3 * m->tri[3 * t + 1]),
                c = ptu_v3_load(m->vert + 3 * m->tri[3 * t + 2]);
        v += ptu_v3_dot(a, ptu_v3_cross(b, c)) / 6.0;
    }
    return v;
}

static const char cube_obj[] =
    "# unit cube, quads, with texture and normal indices on some faces\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "vt 0 0\nvn 0 0 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1/1/1 2/1/1 6/1/1 5/1/1\nf 3 4 8 7\nf 2 3 7 6\nf -4 -1 -5 -8\n";

static void obj_cube(void)
{
    pt_trimesh m;
    char err[256] = "";
    CHECK_EQ_INT(ptu_trimesh_parse_obj(&m, cube_obj, strlen(cube_obj), err, sizeof err), 0);
    CHECK_MSG(err[0] == 0, "error: %s", err);
    CHECK_EQ_INT(m.nvert, 8);
    CHECK_EQ_INT(m.ntri, 12);
    CHECK_NEAR(signed_volume(&m), 1.0, 1e-12);
    /* Every cube edge is a 90-degree convex crease, so every edge is active. */
    int active = 0;
    for (int i = 0; i < 3 * m.ntri; i++) active += m.edge_flags[i] & PT_EDGE_ACTIVE;
    CHECK_EQ_INT(active, 36 - 12); /* the diagonal of each quad is flat */
    /* Corner (0,0,0): angle-weighted pseudonormal is the diagonal direction. */
    double k = -1 / sqrt(3.0);
    CHECK_NEAR(m.vert_normal[0], k, 1e-12);
    CHECK_NEAR(m.vert_normal[1], k, 1e-12);
    CHECK_NEAR(m.vert_normal[2], k, 1e-12);
    double lo[3], hi[3];
    ptu_trimesh_bounds(&m, lo, hi);
    CHECK_NEAR(lo[0], 0, 0);
    CHECK_NEAR(hi[2], 1, 0);
    ptu_trimesh_free(&m);
}

static void expect_error(const char *text, const char *needle)
{
    pt_trimesh m;
    memset(&m, 0x5a, sizeof m);
    char err[256] = "";
    int rc = ptu_trimesh_parse_obj(&m, text, strlen(text), err, sizeof err);
    CHECK_MSG(rc < 0, "accepted bad input %s", text);
    CHECK_MSG(strstr(err, needle) != NULL, "error \"%s\" lacks \"%s\"", err, needle);
    CHECK(m.ntri == 0 && m.vert == NULL && m.tri == NULL);
}

static void obj_bad_input(void)
{
    expect_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "line 4: face refers to vertex 4 of 3");
    expect_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "line 4");
    expect_error("v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "line 1: expected 'v x y z'");
    expect_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "line 4: a face needs at least 3 corners");
    expect_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 x 3\n", "line 4: bad face corner 'x'");
    expect_error("v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces");
    expect_error("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", "zero area");
    expect_error("v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "line 1");
    char err[256] = "";
    pt_trimesh m;
    CHECK(ptu_trimesh_load_obj(&m, "/nonexistent/dir/mesh.obj", err, sizeof err) < 0);
    CHECK_MSG(strstr(err, "/nonexistent/dir/mesh.obj") && strstr(err, "No such file"), "error: %s", err);
}

static void obj_file_round_trip(void)
{
    char path[] = "/tmp/partus_trimesh_XXXXXX";
    int fd = mkstemp(path);
    CHECK(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs(cube_obj, f);
    fclose(f);
    pt_trimesh m;
    char err[256] = "";
    CHECK_EQ_INT(ptu_trimesh_load_obj(&m, path, err, sizeof err), 0);
    CHECK_EQ_INT(m.ntri, 12);
    CHECK_NEAR(signed_volume(&m), 1.0, 1e-12);
    ptu_trimesh_free(&m);
    remove(path);
}

static void procedural_volumes(void)
{
    pt_trimesh m;
    /* Ellipsoid: a polyhedron inscribed in it, converging on 4/3 pi abc. */
    double a = 0.05, b = 0.07, c = 0.06, exact = 4.0 / 3.0 * PT_PI * a * b * c;
    CHECK_EQ_INT(ptu_trimesh_ellipsoid(&m, a, b, c, 64, 32), 0);
    CHECK_EQ_INT(m.ntri, 2 * 64 * 31);
    double v64 = signed_volume(&m);
    ptu_trimesh_free(&m);
    CHECK_EQ_INT(ptu_trimesh_ellipsoid(&m, a, b, c, 128, 64), 0);
    double v128 = signed_volume(&m);
    ptu_trimesh_free(&m);
    CHECK(v64 < v128 && v128 < exact);
    CHECK_REL(v128, exact, 2e-3);
    /* Funnel: volume of the wall = difference of two frustums, exact for the polygonal section. */
    double rt = 0.07, rb = 0.05, h = 0.1, w = 0.01;
    int nseg = 48;
    CHECK_EQ_INT(ptu_trimesh_funnel(&m, rt, rb, h, w, nseg, 10), 0);
    CHECK_EQ_INT(m.ntri, 4 * nseg * 10 + 4 * nseg);
    /* Polygon area factor n/2 sin(2 pi/n) instead of pi; frustum volume h/3 (A1 + A2 + sqrt(A1 A2)). */
    double f = 0.5 * nseg * sin(2 * PT_PI / nseg);
#define FRUSTUM(r1, r2) (h / 3.0 * f * ((r1) * (r1) + (r2) * (r2) + (r1) * (r2)))
    CHECK_REL(signed_volume(&m), FRUSTUM(rt + w, rb + w) - FRUSTUM(rt, rb), 1e-10);
#undef FRUSTUM
    ptu_trimesh_free(&m);
}

static void grid_edges_inactive(void)
{
    pt_trimesh m;
    CHECK_EQ_INT(ptu_trimesh_grid(&m, 4, 3, 1.0, 0.6), 0);
    CHECK_EQ_INT(m.ntri, 24);
    int boundary = 0, active = 0;
    for (int t = 0; t < m.ntri; t++) {
        CHECK_NEAR(m.tri_normal[3 * t + 1], 1.0, 1e-15);
        for (int e = 0; e < 3; e++) active += m.edge_flags[3 * t + e] & PT_EDGE_ACTIVE;
    }
    /* Only the outline is active: 2 * (4 + 3) boundary edges. */
    boundary = 2 * (4 + 3);
    CHECK_EQ_INT(active, boundary);
    ptu_trimesh_free(&m);
}

static void init_rejects_bad_arrays(void)
{
    pt_trimesh m;
    char err[256];
    double v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    int t[3] = {0, 1, 3};
    CHECK(ptu_trimesh_init(&m, v, 3, t, 1, 0.1, err, sizeof err) < 0);
    CHECK_MSG(strstr(err, "triangle 0 refers to vertex 3"), "error: %s", err);
    CHECK(ptu_trimesh_init(&m, v, 3, t, 0, 0.1, err, sizeof err) < 0);
    CHECK_MSG(strstr(err, "0 triangles"), "error: %s", err);
}

CHECK_MAIN("contact_trimesh", CASE(obj_cube), CASE(obj_bad_input), CASE(obj_file_round_trip), CASE(procedural_volumes),
           CASE(grid_edges_inactive), CASE(init_rejects_bad_arrays))
