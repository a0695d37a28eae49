/* The thesis's cube (4.5, Table 4.3): a Neo-Hookean cube encastred at its base under a distributed
 * load on its top face, on five meshes from ~130 to ~20,000 tetrahedra.
 *
 * The thesis gives neither the cube's size nor how its load is defined for Table 4.3, so
 * nothing here is tuned to its printed figures (24.4-24.5 mm). The cube is 1 m with K = 1 MPa,
 * G = 66 kPa, rho = 1000 kg/m^3, and 491 N spread uniformly over the top face as a dead traction.
 * The acceptance test is (1) the displacement converges with the mesh and (2) TLED driven to
 * rest agrees with the implicit static solution of the same mesh within 1%. */
#include "check.h"
#include "partus/tled.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define NMESH 5
static const int cells[NMESH] = {3, 5, 8, 12, 16};

typedef struct {
    int nelem;
    double tled_mm, implicit_mm;
    long steps;
} cube_result;

/* Max downward displacement of the top face, mm. */
static double uy_max_mm(const pt_tetmesh *mesh, const double *u)
{
    double w = 0;
    for (int n = 0; n < mesh->nnode; n++)
        if (mesh->node[3 * n + 1] == 1.0) w = fmax(w, -u[3 * n + 1]);
    return 1000.0 * w;
}

static cube_result run_cube(int nc)
{
    cube_result r = {0, 0, 0, 0};
    pt_tetmesh mesh;
    char err[256];
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    CHECK_MSG(pt_mesh_box(&mesh, lo, hi, nc, nc, nc, PTT_SPLIT5, err, sizeof err) == 0, "%s", err);
    int *fixed = malloc(sizeof(int) * mesh.nnode), nf = 0;
    for (int n = 0; n < mesh.nnode; n++)
        if (mesh.node[3 * n + 1] == 0.0) fixed[nf++] = n;
    pt_surfmesh bnd;
    CHECK(pt_tetmesh_boundary(&mesh, &bnd, err, sizeof err) == 0);
    pt_tled_surface_load *sl = malloc(sizeof *sl * bnd.ntri);
    int ns = 0;
    double total = 491.0, area = 1.0;
    for (int t = 0; t < bnd.ntri; t++) {
        const int *v = bnd.tri + 3 * t;
        if (mesh.node[3 * v[0] + 1] == 1.0 && mesh.node[3 * v[1] + 1] == 1.0 && mesh.node[3 * v[2] + 1] == 1.0)
            sl[ns++] = (pt_tled_surface_load){{v[0], v[1], v[2]}, {0, -total / area, 0}};
    }
    pt_tled_def def = pt_tled_default_def();
    def.fixed = fixed, def.nfixed = nf;
    def.surface_loads = sl, def.nsurface_loads = ns;
    /* About the critical damping of the lowest modes (a few hertz): quick to settle. */
    def.damping = 25.0;
    pt_tled_model m;
    CHECK_MSG(pt_tled_compile(&mesh, &def, &m, err, sizeof err) == 0, "%s", err);
    double fy = 0;
    for (int n = 0; n < m.nnode; n++) fy += m.load[3 * n + 1];
    CHECK_REL(fy, -total, 1e-12);
    r.nelem = m.nelem;

    pt_tled_state s;
    pt_tled_scratch w;
    CHECK(pt_tled_state_init(&m, &s) == 0);
    CHECK(pt_tled_scratch_init(&m, &w, &s) == 0);
    /* Drive to rest: advance in 20 ms frames until the top moves less than 1e-6 of itself per frame. */
    double prev = -1;
    for (int frame = 0; frame < 250; frame++) {
        CHECK_EQ_INT(pt_tled_advance(&m, &s, &w, 0.02), 0);
        double now = uy_max_mm(&mesh, s.u);
        if (s.time > 0.5 && fabs(now - prev) < 1e-6 * now) break;
        prev = now;
    }
    r.tled_mm = uy_max_mm(&mesh, s.u);
    r.steps = s.steps;
    CHECK_EQ_INT(s.warnings, 0);

    pt_implicit *im = pt_implicit_create(&m, err, sizeof err);
    CHECK_MSG(im != NULL, "%s", err);
    pt_tled_state si;
    CHECK(pt_tled_state_init(&m, &si) == 0);
    pt_implicit_report rep;
    CHECK_MSG(pt_implicit_static(&m, im, &si, NULL, &rep, err, sizeof err) == 0, "%s", err);
    r.implicit_mm = uy_max_mm(&mesh, si.u);
    pt_tled_state_free(&si);
    pt_implicit_free(im);
    pt_tled_scratch_free(&w);
    pt_tled_state_free(&s);
    pt_tled_model_free(&m);
    pt_surfmesh_free(&bnd);
    free(sl);
    free(fixed);
    pt_tetmesh_free(&mesh);
    return r;
}

static cube_result results[NMESH];

static void converges_and_matches_implicit(void)
{
    for (int k = 0; k < NMESH; k++) results[k] = run_cube(cells[k]);
    const cube_result *fine = results + NMESH - 1;
    printf("Cube 1 m, 491 N on the top face, K = 1 MPa, G = 66 kPa (cf. thesis Table 4.3)\n");
    printf("%10s %14s %16s %14s %12s %8s\n", "# elements", "Uy,max (mm)", "Error (mm)", "implicit (mm)",
           "TLED-impl %", "steps");
    for (int k = 0; k < NMESH; k++) {
        const cube_result *r = results + k;
        printf("%10d %14.4f %16.4f %14.4f %12.4f %8ld\n", r->nelem, r->tled_mm, fabs(r->tled_mm - fine->tled_mm),
               r->implicit_mm, 100.0 * (r->tled_mm - r->implicit_mm) / r->implicit_mm, r->steps);
    }
    for (int k = 0; k < NMESH; k++) {
        CHECK(results[k].tled_mm > 0);
        CHECK_REL(results[k].tled_mm, results[k].implicit_mm, 0.01);
    }
    /* Convergence: the distance to the finest mesh shrinks with every refinement, and the
     * successive changes shrink too. */
    for (int k = 0; k + 2 < NMESH; k++) {
        double dk = fabs(results[k].implicit_mm - fine->implicit_mm);
        double dk1 = fabs(results[k + 1].implicit_mm - fine->implicit_mm);
        CHECK_MSG(dk1 < dk, "mesh %d is %g mm from the finest, mesh %d %g mm", k + 1, dk1, k, dk);
        double ck = fabs(results[k + 1].implicit_mm - results[k].implicit_mm);
        double ck1 = fabs(results[k + 2].implicit_mm - results[k + 1].implicit_mm);
        CHECK_MSG(ck1 < ck, "change %g mm after refinement %d is not below %g mm", ck1, k + 1, ck);
    }
}

CHECK_MAIN("tled_cube", CASE(converges_and_matches_implicit))
