/* Patch test: a constant-strain (here finite, homogeneous) deformation x = F X is reproduced
 * exactly on a distorted mesh, by the linear and by the average nodal pressure tetrahedron
 * (every nodal volume ratio is then det F, so the nodal pressure is the element's). Interior
 * nodes carry no force under the exact field; with the boundary prescribed, the implicit solver
 * and TLED driven to rest both recover F X inside. */
#include "check.h"
#include "partus/tled.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double F[9] = {1.2, 0.1, 0.05, -0.05, 0.9, 0.1, 0.02, 0.03, 1.1};

/* A 4 x 4 x 4 box with interior nodes moved by up to 25% of a cell (deterministic LCG). */
static void distorted_box(pt_tetmesh *mesh, unsigned char *interior)
{
    char err[256];
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    CHECK_MSG(pt_mesh_box(mesh, lo, hi, 4, 4, 4, PTT_SPLIT6, err, sizeof err) == 0, "%s", err);
    unsigned long long r = 12345;
    for (int n = 0; n < mesh->nnode; n++) {
        double *p = mesh->node + 3 * n;
        interior[n] = p[0] > 0 && p[0] < 1 && p[1] > 0 && p[1] < 1 && p[2] > 0 && p[2] < 1;
        if (!interior[n]) continue;
        for (int i = 0; i < 3; i++) {
            r = r * 6364136223846793005ULL + 1442695040888963407ULL;
            p[i] += 0.25 * 0.25 * (((double)(r >> 11) / 9007199254740992.0) - 0.5) * 2.0;
        }
    }
    CHECK_MSG(pt_tetmesh_check(mesh, 1e-6, err, sizeof err) == 0, "%s", err);
}

static void exact_field(const pt_tetmesh *mesh, double *u)
{
    for (int n = 0; n < mesh->nnode; n++) {
        const double *X = mesh->node + 3 * n;
        for (int i = 0; i < 3; i++) u[3 * n + i] = F[3 * i] * X[0] + F[3 * i + 1] * X[1] + F[3 * i + 2] * X[2] - X[i];
    }
}

static void interior_nodes_carry_no_force(ptt_tled_element element)
{
    pt_tetmesh mesh;
    unsigned char interior[125];
    distorted_box(&mesh, interior);
    pt_tled_def def = pt_tled_default_def();
    def.element = element;
    pt_tled_model m;
    char err[256];
    CHECK_MSG(pt_tled_compile(&mesh, &def, &m, err, sizeof err) == 0, "%s", err);
    double *u = malloc(sizeof(double) * 3 * m.nnode), *fe = malloc(sizeof(double) * 12 * m.nelem),
           *f = malloc(sizeof(double) * 3 * m.nnode);
    exact_field(&mesh, u);
    CHECK_EQ_INT(pt_tled_internal_forces(&m, u, fe, f), 0);
    double fbound = 0, finner = 0;
    for (int n = 0; n < m.nnode; n++)
        for (int i = 0; i < 3; i++) {
            if (interior[n]) finner = fmax(finner, fabs(f[3 * n + i]));
            else fbound = fmax(fbound, fabs(f[3 * n + i]));
        }
    CHECK(fbound > 100);
    CHECK_MSG(finner <= 1e-11 * fbound, "interior force %g against boundary force %g", finner, fbound);
    /* The boundary forces carry the analytic stress: sum_n f_n (x) X_n = V P with P = F S the
     * first Piola-Kirchhoff stress and V = 1 the volume; the total force is zero. */
    double S[9], P[9], moment[9] = {0}, sum[3] = {0, 0, 0};
    pt_tled_pk2(&m.material, F, S);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) P[3 * i + j] = F[3 * i] * S[j] + F[3 * i + 1] * S[3 + j] + F[3 * i + 2] * S[6 + j];
    for (int n = 0; n < m.nnode; n++)
        for (int i = 0; i < 3; i++) {
            sum[i] += f[3 * n + i];
            for (int j = 0; j < 3; j++) moment[3 * i + j] += f[3 * n + i] * mesh.node[3 * n + j];
        }
    double pmax = 0;
    for (int k = 0; k < 9; k++) pmax = fmax(pmax, fabs(P[k]));
    for (int i = 0; i < 3; i++) CHECK_NEAR(sum[i], 0.0, 1e-10 * fbound);
    for (int k = 0; k < 9; k++) CHECK_NEAR(moment[k], P[k], 1e-10 * pmax);
    free(u), free(fe), free(f);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
}

/* Boundary prescribed to F X, interior free: both solvers must find F X inside. */
static void solvers_recover_homogeneous_field(ptt_tled_element element)
{
    pt_tetmesh mesh;
    unsigned char interior[125];
    distorted_box(&mesh, interior);
    double *ue = malloc(sizeof(double) * 3 * mesh.nnode);
    exact_field(&mesh, ue);
    pt_tled_dirichlet *d = malloc(sizeof *d * mesh.nnode);
    int nd = 0;
    for (int n = 0; n < mesh.nnode; n++)
        if (!interior[n]) d[nd++] = (pt_tled_dirichlet){n, 7, {ue[3 * n], ue[3 * n + 1], ue[3 * n + 2]}};
    pt_tled_def def = pt_tled_default_def();
    def.element = element;
    def.dirichlet = d, def.ndirichlet = nd;
    def.damping = 60;
    pt_tled_model m;
    char err[256];
    CHECK_MSG(pt_tled_compile(&mesh, &def, &m, err, sizeof err) == 0, "%s", err);

    pt_implicit *im = pt_implicit_create(&m, err, sizeof err);
    CHECK_MSG(im != NULL, "%s", err);
    pt_tled_state s;
    CHECK(pt_tled_state_init(&m, &s) == 0);
    CHECK_MSG(pt_implicit_static(&m, im, &s, NULL, NULL, err, sizeof err) == 0, "%s", err);
    double e_imp = 0;
    for (int k = 0; k < 3 * m.nnode; k++) e_imp = fmax(e_imp, fabs(s.u[k] - ue[k]));
    CHECK_MSG(e_imp <= 1e-10, "implicit misses F X by %g m", e_imp);
    pt_implicit_free(im);
    pt_tled_state_free(&s);

    pt_tled_scratch w;
    CHECK(pt_tled_state_init(&m, &s) == 0);
    CHECK(pt_tled_scratch_init(&m, &w, &s) == 0);
    for (int f = 1; f <= 300; f++) {
        s.load_scale = fmin(1.0, f / 100.0);
        CHECK_EQ_INT(pt_tled_advance(&m, &s, &w, 0.005), 0);
    }
    double e_tled = 0;
    for (int k = 0; k < 3 * m.nnode; k++) e_tled = fmax(e_tled, fabs(s.u[k] - ue[k]));
    CHECK_MSG(e_tled <= 1e-8, "TLED at rest misses F X by %g m", e_tled);
    pt_tled_scratch_free(&w);
    pt_tled_state_free(&s);
    pt_tled_model_free(&m);
    free(d);
    free(ue);
    pt_tetmesh_free(&mesh);
}

static void linear_interior_nodes_carry_no_force(void) { interior_nodes_carry_no_force(PTT_TLED_LINEAR); }
static void anp_interior_nodes_carry_no_force(void) { interior_nodes_carry_no_force(PTT_TLED_ANP); }
static void linear_solvers_recover_homogeneous_field(void) { solvers_recover_homogeneous_field(PTT_TLED_LINEAR); }
static void anp_solvers_recover_homogeneous_field(void) { solvers_recover_homogeneous_field(PTT_TLED_ANP); }

CHECK_MAIN("tled_patch", CASE(linear_interior_nodes_carry_no_force), CASE(anp_interior_nodes_carry_no_force),
           CASE(linear_solvers_recover_homogeneous_field), CASE(anp_solvers_recover_homogeneous_field))
