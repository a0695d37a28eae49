/* The structured generator: volumes, conformity (every interior face shared by exactly two
 * tetrahedra, so only the box's own faces remain on the boundary) and a curved sheet's volume
 * against the annulus formula. */
#include "check.h"
#include "partus/mesh.h"

#include <math.h>
#include <string.h>

static double total_volume(const pt_tetmesh *m)
{
    double v = 0;
    for (int e = 0; e < m->nelem; e++) {
        const int *n = m->elem + 4 * e;
        v += pt_tet_signed_volume(m->node + 3 * n[0], m->node + 3 * n[1], m->node + 3 * n[2], m->node + 3 * n[3]);
    }
    return v;
}

static void box_is_conforming(void)
{
    const ptt_split splits[2] = {PTT_SPLIT5, PTT_SPLIT6};
    for (int s = 0; s < 2; s++) {
        pt_tetmesh m;
        char err[256];
        const double lo[3] = {-1, 0, 2}, hi[3] = {1, 0.5, 2.3};
        CHECK_MSG(pt_mesh_box(&m, lo, hi, 4, 3, 5, splits[s], err, sizeof err) == 0, "%s", err);
        CHECK_EQ_INT(m.nnode, 5 * 4 * 6);
        CHECK_EQ_INT(m.nelem, 4 * 3 * 5 * (int)splits[s]);
        CHECK_REL(total_volume(&m), 2 * 0.5 * 0.3, 1e-12);
        pt_surfmesh b;
        CHECK(pt_tetmesh_boundary(&m, &b, err, sizeof err) == 0);
        /* Two triangles per boundary cell face. */
        CHECK_EQ_INT(b.ntri, 2 * 2 * (4 * 3 + 3 * 5 + 4 * 5));
        /* Outward: the boundary encloses the volume (divergence theorem with x . n / 3). */
        double flux = 0;
        for (int t = 0; t < b.ntri; t++) {
            const double *p = b.vert + 3 * b.tri[3 * t], *q = b.vert + 3 * b.tri[3 * t + 1], *r = b.vert + 3 * b.tri[3 * t + 2];
            double o[3] = {0, 0, 0};
            flux += pt_tet_signed_volume(o, p, q, r);
        }
        CHECK_REL(flux, 0.3, 1e-12);
        pt_surfmesh_free(&b);
        pt_tetmesh_free(&m);
    }
}

static void quarter_cylinder(double u, double v, void *user, double out[3])
{
    double R = *(double *)user;
    out[0] = R * cos(0.5 * M_PI * u);
    out[1] = R * sin(0.5 * M_PI * u);
    out[2] = 0.2 * v;
}

static void sheet_follows_surface(void)
{
    double R = 0.05, t = 0.004;
    pt_tetmesh m;
    char err[256];
    CHECK_MSG(pt_mesh_sheet(&m, quarter_cylinder, &R, 32, 8, 2, t, PTT_SPLIT5, err, sizeof err) == 0, "%s", err);
    /* Annulus sector: (pi/2) R t H; chords lose (pi/2/32)^2/6 of it. */
    CHECK_REL(total_volume(&m), 0.5 * M_PI * R * t * 0.2, 2e-3);
    for (int n = 0; n < m.nnode; n++) {
        double r = hypot(m.node[3 * n], m.node[3 * n + 1]);
        CHECK(r > R - t / 2 - 1e-12 && r < R + t / 2 + 1e-12);
    }
    CHECK(pt_tetmesh_check(&m, 1e-9, err, sizeof err) == 0);
    pt_tetmesh_free(&m);
}

static void rejects_bad_arguments(void)
{
    pt_tetmesh m;
    char err[256];
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, flat[3] = {1, 0, 1};
    CHECK(pt_mesh_box(&m, lo, hi, 0, 1, 1, PTT_SPLIT5, err, sizeof err) != 0);
    CHECK(m.node == NULL);
    CHECK(pt_mesh_box(&m, lo, flat, 1, 1, 1, PTT_SPLIT5, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "hi[1]") != NULL, "message: %s", err);
    CHECK(pt_mesh_box(&m, lo, hi, 1, 1, 1, (ptt_split)7, err, sizeof err) != 0);
    CHECK(pt_mesh_box(&m, lo, hi, 100000, 100000, 10, PTT_SPLIT5, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "too large") != NULL, "message: %s", err);
    double R = 0.05;
    CHECK(pt_mesh_sheet(&m, quarter_cylinder, &R, 4, 4, 1, 0, PTT_SPLIT5, err, sizeof err) != 0);
}

CHECK_MAIN("mesh_gen", CASE(box_is_conforming), CASE(sheet_follows_surface), CASE(rejects_bad_arguments))
