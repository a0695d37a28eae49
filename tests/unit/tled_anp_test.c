/* The average nodal pressure tetrahedron: its forces are the gradient of its energy (central
 * differences of pt_tled_strain_energy, which sums the nodal volumetric energy apart from the
 * kernel), it is objective, its explicit step is bit-identical for any thread count, the
 * implicit solver's tangent for it converges in a few Newton iterations onto the explicit
 * solution at rest, and a bad formulation is refused. */
#include "check.h"
#include "partus/tled.h"
#include "tled_gradient.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

/* A 3 x 2 x 2 box of 0.1 m cells with interior and surface nodes moved (deterministic LCG). */
static pt_tetmesh jittered_box(void)
{
    pt_tetmesh m;
    char err[256];
    const double lo[3] = {0, 0, 0}, hi[3] = {0.3, 0.2, 0.2};
    CHECK_MSG(pt_mesh_box(&m, lo, hi, 3, 2, 2, PTT_SPLIT5, err, sizeof err) == 0, "%s", err);
    unsigned long long r = 99;
    for (int k = 0; k < 3 * m.nnode; k++) {
        r = r * 6364136223846793005ULL + 1442695040888963407ULL;
        m.node[k] += 0.015 * ((double)(r >> 11) / 9007199254740992.0 - 0.5);
    }
    CHECK_MSG(pt_tetmesh_check(&m, 1e-9, err, sizeof err) == 0, "%s", err);
    return m;
}

static void compile_anp(const pt_tetmesh *mesh, pt_tled_def def, pt_tled_model *m)
{
    char err[256];
    def.element = PTT_TLED_ANP;
    def.material.bulk = 50 * def.material.shear; /* nu = 0.49 */
    CHECK_MSG(pt_tled_compile(mesh, &def, m, err, sizeof err) == 0, "%s", err);
}

static void forces_are_energy_gradient(void)
{
    pt_tetmesh mesh = jittered_box();
    pt_tled_model m;
    compile_anp(&mesh, pt_tled_default_def(), &m);
    int n3 = 3 * m.nnode;
    double *u = malloc(sizeof(double) * n3), *f = malloc(sizeof(double) * n3), *fe = malloc(sizeof(double) * 12 * m.nelem);
    unsigned long long r = 7;
    for (int k = 0; k < n3; k++) {
        r = r * 6364136223846793005ULL + 1442695040888963407ULL;
        u[k] = 0.01 * ((double)(r >> 11) / 9007199254740992.0 - 0.5) + 0.05 * m.x0[k] * (k % 3 == 1 ? -1 : 0.5);
    }
    CHECK_EQ_INT(pt_tled_internal_forces(&m, u, fe, f), 0);
    double fmax_ = 0, errmax = tled_energy_gradient_error(&m, u, f);
    for (int k = 0; k < n3; k++) fmax_ = fmax(fmax_, fabs(f[k]));
    CHECK(fmax_ > 10);
    CHECK_MSG(errmax <= 1e-6 * fmax_, "force differs from the energy gradient by %g (max force %g)", errmax, fmax_);
    /* The nodal volumetric energy is not the elements' one: the formulations differ here. */
    pt_tled_model lin;
    pt_tled_def def = pt_tled_default_def();
    def.material.bulk = m.material.bulk;
    char err[256];
    CHECK_MSG(pt_tled_compile(&mesh, &def, &lin, err, sizeof err) == 0, "%s", err);
    CHECK(pt_tled_strain_energy(&lin, u) > 1.01 * pt_tled_strain_energy(&m, u));
    pt_tled_model_free(&lin);
    free(u), free(f), free(fe);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
}

static void rigid_motion_is_force_free(void)
{
    pt_tetmesh mesh = jittered_box();
    pt_tled_model m;
    compile_anp(&mesh, pt_tled_default_def(), &m);
    double *u = malloc(sizeof(double) * 3 * m.nnode), *f = malloc(sizeof(double) * 3 * m.nnode),
           *fe = malloc(sizeof(double) * 12 * m.nelem);
    double c = cos(0.7), s = sin(0.7);
    for (int n = 0; n < m.nnode; n++) {
        const double *X = m.x0 + 3 * n;
        u[3 * n] = c * X[0] + s * X[2] + 0.2 - X[0];
        u[3 * n + 1] = -0.4;
        u[3 * n + 2] = -s * X[0] + c * X[2] - X[2];
    }
    CHECK_EQ_INT(pt_tled_internal_forces(&m, u, fe, f), 0);
    double fm = 0;
    for (int k = 0; k < 3 * m.nnode; k++) fm = fmax(fm, fabs(f[k]));
    /* against the force of a unit strain on a cell face, G (0.1 m)^2 ~ 660 N */
    CHECK_NEAR(fm, 0.0, 1e-8);
    free(u), free(f), free(fe);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
}

/* Fixed at x = 0, loaded at x = 0.3 sideways and along. */
static void loaded(pt_tetmesh *mesh, pt_tled_model *m, int parallel)
{
    *mesh = jittered_box();
    int *fixed = malloc(sizeof(int) * mesh->nnode), nf = 0, nl = 0;
    pt_tled_nodal_load *loads = malloc(sizeof *loads * mesh->nnode);
    for (int n = 0; n < mesh->nnode; n++) {
        double x = mesh->node[3 * n];
        if (x < 0.01) fixed[nf++] = n;
        if (x > 0.29) loads[nl++] = (pt_tled_nodal_load){n, {2, -3, 1}};
    }
    pt_tled_def def = pt_tled_default_def();
    def.fixed = fixed, def.nfixed = nf, def.loads = loads, def.nloads = nl;
    def.damping = 40;
    if (parallel) def.parallel_min_elems = 0;
    compile_anp(mesh, def, m);
    free(fixed);
    free(loads);
}

static void threads_bit_identical(void)
{
    pt_tetmesh mesh;
    pt_tled_model m;
    loaded(&mesh, &m, 1);
    double *ref = malloc(sizeof(double) * 3 * m.nnode);
    const int counts[3] = {1, 2, 4};
    int saved = omp_get_max_threads();
    for (int t = 0; t < 3; t++) {
        omp_set_num_threads(counts[t]);
        pt_tled_state s;
        pt_tled_scratch w;
        CHECK(pt_tled_state_init(&m, &s) == 0);
        CHECK(pt_tled_scratch_init(&m, &w, &s) == 0);
        for (int k = 0; k < 40; k++) CHECK_EQ_INT(pt_tled_advance(&m, &s, &w, 3.5 * m.dt_stable), 0);
        double umax = 0;
        for (int k = 0; k < 3 * m.nnode; k++) umax = fmax(umax, fabs(s.u[k]));
        CHECK(umax > 1e-4);
        if (t == 0) memcpy(ref, s.u, sizeof(double) * 3 * m.nnode);
        else CHECK_MSG(memcmp(ref, s.u, sizeof(double) * 3 * m.nnode) == 0, "%d threads differ from 1", counts[t]);
        pt_tled_scratch_free(&w);
        pt_tled_state_free(&s);
    }
    omp_set_num_threads(saved);
    free(ref);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
}

/* Newton with the assembled tangent (elements plus the nodal volumetric part) converges in a few
 * iterations; explicit TLED driven to rest (damped) lands on the same state. */
static void implicit_matches_explicit_at_rest(void)
{
    pt_tetmesh mesh;
    pt_tled_model m;
    loaded(&mesh, &m, 0);
    char err[256];
    pt_implicit *im = pt_implicit_create(&m, err, sizeof err);
    CHECK_MSG(im != NULL, "%s", err);
    pt_tled_state st;
    CHECK(pt_tled_state_init(&m, &st) == 0);
    pt_implicit_report rep;
    CHECK_MSG(pt_implicit_static(&m, im, &st, NULL, &rep, err, sizeof err) == 0, "%s", err);
    CHECK_MSG(rep.iterations <= 5 && rep.increments == 1, "%d iterations over %d increments", rep.iterations,
              rep.increments);
    pt_tled_state s;
    pt_tled_scratch w;
    CHECK(pt_tled_state_init(&m, &s) == 0);
    CHECK(pt_tled_scratch_init(&m, &w, &s) == 0);
    for (int k = 0; k < 2000; k++) CHECK_EQ_INT(pt_tled_advance(&m, &s, &w, 1e-3), 0);
    double diff = 0, ref = 0;
    for (int k = 0; k < 3 * m.nnode; k++) diff = fmax(diff, fabs(s.u[k] - st.u[k])), ref = fmax(ref, fabs(st.u[k]));
    CHECK(ref > 1e-3);
    CHECK_MSG(diff <= 1e-6 * ref, "explicit at rest %g from implicit (max %g)", diff, ref);
    pt_tled_scratch_free(&w);
    pt_tled_state_free(&s);
    pt_tled_state_free(&st);
    pt_implicit_free(im);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
}

static void rejects_unknown_formulation(void)
{
    pt_tetmesh mesh = jittered_box();
    pt_tled_def def = pt_tled_default_def();
    def.element = (ptt_tled_element)7;
    pt_tled_model m;
    char err[256] = "";
    CHECK(pt_tled_compile(&mesh, &def, &m, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "element formulation 7") != NULL, "message: %s", err);
    CHECK(m.x0 == NULL && m.nelem == 0);
    pt_tetmesh_free(&mesh);
}

CHECK_MAIN("tled_anp", CASE(forces_are_energy_gradient), CASE(rigid_motion_is_force_free), CASE(threads_bit_identical),
           CASE(implicit_matches_explicit_at_rest), CASE(rejects_unknown_formulation))
