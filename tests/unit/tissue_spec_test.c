/* The scenario's "tissues" section: every mistake is named by its JSON path, a tissue that
 * cannot be built is named at compile time, and its runtime parameters are range-checked. */
#include "eigen_reference.h"
#include "scene.h"
#include "tissue_model.h"
#include "tled_internal.h"

#include <math.h>
#include <omp.h>
#include <string.h>

static int contains(const char *hay, const char *needle) { return strstr(hay, needle) != NULL; }

static char err[8192];

#define BALL "{\"name\": \"ball\", \"mass_kg\": 1, \"position_m\": [0, 0.05, 0], \"shape\": {\"type\": \"sphere\", \"size_m\": [0.02, 0, 0]}}"
#define BOX "\"box\": {\"lo_m\": [-0.03, 0, -0.03], \"hi_m\": [0.03, 0.02, 0.03], \"cells\": [3, 2, 3]}"

static pt_spec *parse(const char *json) { return pt_spec_parse(json, strlen(json), err, sizeof err); }

static void section_errors_name_their_paths(void)
{
    CHECK(parse("{\"bodies\": [" BALL "], \"tissues\": {\"name\": \"x\"}}") == NULL);
    CHECK_MSG(contains(err, "tissues: expected a list of at most 8 tissues"), "%s", err);
    CHECK(parse("{\"bodies\": [" BALL "], \"tissues\": [{\"name\": \"pf\", " BOX ", \"friction\": -1,"
                " \"contact_bodies\": [\"ball\", \"nobody\", 3], \"mesh\": \"missing.msh\"},"
                " {\"name\": \"pf\", " BOX ", \"stiffness\": 1}]}") == NULL);
    CHECK_MSG(contains(err, "tissues[0].friction: -1 is outside the allowed range 0 to 10"), "%s", err);
    CHECK_MSG(contains(err, "tissues[0].contact_bodies[1]: 'nobody' is not a body of this scenario"), "%s", err);
    CHECK_MSG(contains(err, "tissues[0].contact_bodies[2]: expected a body name"), "%s", err);
    CHECK_MSG(contains(err, "tissues[0].mesh: give exactly one of"), "%s", err);
    CHECK_MSG(contains(err, "tissues[0].mesh: cannot read"), "%s", err);
    CHECK_MSG(contains(err, "tissues[1].name: 'pf' names an earlier tissue too"), "%s", err);
    CHECK_MSG(contains(err, "tissues[1].stiffness: unknown field"), "%s", err);
}

static void build_errors_name_the_tissue(void)
{
    /* a fixed body cannot be pushed by the tissue */
    pt_spec *s = parse("{\"bodies\": [" BALL ", {\"name\": \"wall\", \"mass_kg\": 1, \"fixed\": true,"
                       " \"shape\": {\"type\": \"box\", \"size_m\": [0.1, 0.1, 0.1]}}],"
                       " \"tissues\": [{\"name\": \"pf\", " BOX ", \"contact_bodies\": [\"wall\"]}]}");
    CHECK_MSG(s != NULL, "%s", err);
    if (!s) return;
    CHECK(pt_compile(s, err, sizeof err) == NULL);
    CHECK_MSG(contains(err, "tissue 'pf': contact body 'wall' must move and have a shape"), "%s", err);
    pt_spec_free(s);
}

static void runtime_parameters_and_info(void)
{
    pt_model *m = scene_compile("{\"bodies\": [" BALL "], \"tissues\": [{\"name\": \"pf\", " BOX
                                ", \"shear_pa\": 50000, \"fix_plane\": {\"normal\": [0, 1, 0], \"offset_m\": 0}}]}");
    if (!m) return;
    pt_data *d = pt_data_create(m);
    CHECK_EQ_INT(pt_tissue_count(m), 1);
    CHECK_EQ_INT(pt_tissue_index(m, "pf"), 0);
    CHECK_EQ_INT(pt_tissue_index(m, "cervix"), -1);
    pt_tissue_info ti;
    CHECK_EQ_INT(pt_tissue_get(m, 0, &ti), PT_OK);
    CHECK_EQ_INT(pt_tissue_get(m, 1, &ti), PT_ERANGE);
    pt_tissue_get(m, 0, &ti);
    CHECK_EQ_INT(ti.nnode, 4 * 3 * 4);
    CHECK_EQ_INT(ti.nelem, 3 * 2 * 3 * 5);
    CHECK_EQ_INT(ti.nfixed, 16);      /* the bottom layer of 4 x 4 nodes */
    CHECK_EQ_INT(ti.ntri, 2 * 2 * (9 + 6 + 6)); /* six faces of the box, two triangles a cell face */
    CHECK_NEAR(pt_param_get(m, d, pt_param_find(m, "pf.shear_pa")), 50000, 0);
    char e2[256];
    CHECK_EQ_INT(pt_param_set(m, d, "pf.bulk_pa", 1e9, e2, sizeof e2), PT_ERANGE);
    CHECK_EQ_INT(pt_param_set(m, d, "pf.friction", 0.4, e2, sizeof e2), PT_OK);
    CHECK_EQ_INT(pt_param_set(m, d, "pf.damping_per_s", -1, e2, sizeof e2), PT_ERANGE);
    int elem = 0;
    CHECK_NEAR(pt_tissue_max_stretch(m, d, 0, &elem), 1.0, 1e-12);
    CHECK(elem >= 0);
    /* a prescribed uniform stretch of 1.2 along x is reported as such */
    double *u = d->tissue_u;
    for (int n = 0; n < ti.nnode; n++) u[3 * n] = 0.2 * ti.x0[3 * n];
    CHECK_NEAR(pt_tissue_max_stretch(m, d, 0, NULL), 1.2, 1e-9);
    /* and by the one-pass summary, with the element and the inverted count (none) */
    pt_tissue_strain sn;
    CHECK_EQ_INT(pt_tissue_strain_get(m, d, 0, &sn), PT_OK);
    CHECK_NEAR(sn.max_stretch, 1.2, 1e-9);
    CHECK(sn.max_stretch_elem >= 0);
    CHECK_EQ_INT(sn.inverted, 0);
    CHECK_EQ_INT(pt_tissue_strain_get(m, d, 1, &sn), PT_ERANGE);
    CHECK(pt_tissue_displacement(m, d, 1) == NULL);
    pt_data_free(d);
    pt_model_free(m);
}

/* "element" picks the tetrahedron: a bad name is refused with the choices; "anp" compiles to
 * the average nodal pressure element and steps in pt_step (a ball dropped on the tissue) with no
 * rollback. */
static void element_choice(void)
{
    CHECK(parse("{\"bodies\": [" BALL "], \"tissues\": [{\"name\": \"pf\", " BOX ", \"element\": \"quadratic\"}]}") ==
          NULL);
    CHECK_MSG(contains(err, "tissues[0].element: 'quadratic' is not an element; use linear"), "%s", err);
    CHECK(parse("{\"bodies\": [" BALL "], \"tissues\": [{\"name\": \"pf\", " BOX ", \"element\": 2}]}") == NULL);
    CHECK_MSG(contains(err, "tissues[0].element"), "%s", err);
    const char *names[2] = {"linear", "anp"};
    for (int k = 0; k < 2; k++) {
        char json[1024];
        snprintf(json, sizeof json,
                 "{\"gravity\": true, \"bodies\": [" BALL "], \"tissues\": [{\"name\": \"pf\", " BOX
                 ", \"element\": \"%s\", \"damping_per_s\": 60, \"fix_plane\": {\"normal\": [0, 1, 0], \"offset_m\": 0}}]}",
                 names[k]);
        pt_model *m = scene_compile(json);
        if (!m) return;
        CHECK_EQ_INT(m->tissues->tissue[0].tled.element, k ? PTT_TLED_ANP : PTT_TLED_LINEAR);
        pt_data *d = pt_data_create(m);
        pt_tissue_info ti;
        pt_tissue_get(m, 0, &ti);
        double sink = 0;
        for (int s = 0; s < 300; s++) {
            pt_step(m, d);
            const double *u = pt_tissue_displacement(m, d, 0);
            for (int n = 0; n < ti.nnode; n++) sink = fmax(sink, -u[3 * n + 1]);
        }
        pt_tissue_status st;
        CHECK_EQ_INT(pt_tissue_status_get(m, d, 0, &st), PT_OK);
        CHECK_EQ_INT(st.rollbacks, 0);
        CHECK(st.substeps > 0);
        CHECK_MSG(sink > 1e-4, "%s: the ball pressed the tissue down %g m", names[k], sink);
        pt_data_free(d);
        pt_model_free(m);
    }
}

/* "mass_scaling" picks how target_dt_s is reached: a bad name is refused with the choices;
 * "selective" reaches the same substep with less added mass than "uniform" on a mesh whose
 * elements differ in size (the generated box's cells are 2 cm by 1 cm). */
static void mass_scaling_choice(void)
{
    CHECK(parse("{\"bodies\": [" BALL "], \"tissues\": [{\"name\": \"pf\", " BOX ", \"mass_scaling\": \"lumped\"}]}") ==
          NULL);
    CHECK_MSG(contains(err, "tissues[0].mass_scaling: 'lumped' is not a mass scaling; use uniform"), "%s", err);
    double scale[2], substep[2];
    const char *names[2] = {"uniform", "selective"};
    for (int k = 0; k < 2; k++) {
        char json[1024];
        snprintf(json, sizeof json,
                 "{\"bodies\": [" BALL "], \"tissues\": [{\"name\": \"pf\", " BOX
                 ", \"target_dt_s\": 0.001, \"mass_scaling\": \"%s\"}]}", names[k]);
        pt_model *m = scene_compile(json);
        if (!m) return;
        pt_tissue_info ti;
        pt_tissue_get(m, 0, &ti);
        scale[k] = ti.mass_scale, substep[k] = ti.dt_substep;
        pt_model_free(m);
    }
    CHECK_REL(substep[0], 0.001, 1e-12);
    CHECK_REL(substep[1], 0.001, 1e-12);
    CHECK_MSG(scale[1] > 1 && scale[1] < scale[0], "selective %g, uniform %g", scale[1], scale[0]);
}

/* Element e's largest stretch by power iteration, and its volume ratio into J. */
static double element_stretch(const pt_tled_model *tl, const double *u, int e, double *J)
{
    double X[9], g[4][3], C[9];
    ptu_tled_element_F(tl, e, u, X, g);
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) C[3 * a + b] = X[a] * X[b] + X[3 + a] * X[3 + b] + X[6 + a] * X[6 + b];
    *J = ptu_det3(X);
    return sqrt(power_largest(C));
}

/* The largest stretch and the inverted elements over every element. */
static void strain_by_power_iteration(const pt_tled_model *tl, const double *u, double *largest, int *inverted)
{
    *largest = 0, *inverted = 0;
    for (int e = 0; e < tl->nelem; e++) {
        double J;
        *largest = fmax(*largest, element_stretch(tl, u, e, &J));
        *inverted += !(J > tl->min_jacobian);
    }
}

/* On a mesh large enough to share among threads (8960 elements), the strain summary is the same
 * on two threads as on one, to the bit and the element, and agrees with every element's stretch
 * found by power iteration (which skips none). u_x = a x^3 / (3 x_max) stretches by
 * 1 + a x^2 / x_max, most at both ends of the block, which the two threads hold. The largest
 * element stretch lies between that at the end elements' inner sides and at the block's ends.
 * With one node pushed through the layer above it, elements invert, counted alike. */
static void strain_summary_is_the_same_on_any_thread_count(void)
{
    pt_model *m = scene_compile("{\"bodies\": [" BALL "], \"tissues\": [{\"name\": \"pf\", \"box\": {\"lo_m\": [-0.07, 0, -0.08], "
                                "\"hi_m\": [0.07, 0.02, 0.08], \"cells\": [14, 8, 16]}}]}");
    if (!m) return;
    pt_data *d = pt_data_create(m);
    pt_tissue_info ti;
    pt_tissue_get(m, 0, &ti);
    CHECK_EQ_INT(ti.nelem, 14 * 8 * 16 * 5);
    CHECK(ti.nelem >= m->tissues->tissue[0].tled.parallel_min_elems);
    const double a = 2.0, xmax = 0.07, h = 0.01; /* 1/m: 1.14 at the ends; m */
    double *u = d->tissue_u;
    int mid = -1;
    for (int n = 0; n < ti.nnode; n++) {
        const double *x = ti.x0 + 3 * n;
        u[3 * n] = a * x[0] * x[0] * x[0] / (3 * xmax);
        u[3 * n + 1] = 1e-4 * sin(40 * x[2]);
        if (fabs(x[0]) < 1e-9 && fabs(x[1] - 0.01) < 1e-9 && fabs(x[2]) < 1e-9) mid = n;
    }
    int threads = omp_get_max_threads();
    pt_tissue_strain one, two;
    for (int pushed = 0; pushed < 2; pushed++) {
        if (pushed && mid >= 0) u[3 * mid + 1] += 0.02;
        omp_set_num_threads(1);
        pt_tissue_strain_get(m, d, 0, &one);
        omp_set_num_threads(2);
        pt_tissue_strain_get(m, d, 0, &two);
        CHECK_EQ_INT(two.inverted, one.inverted);
        CHECK_EQ_INT(two.max_stretch_elem, one.max_stretch_elem);
        CHECK_MSG(two.max_stretch == one.max_stretch, "%.17g against %.17g", two.max_stretch, one.max_stretch);
        const pt_tled_model *tl = &m->tissues->tissue[0].tled;
        double ref;
        int ref_inverted;
        strain_by_power_iteration(tl, u, &ref, &ref_inverted);
        CHECK_EQ_INT(one.inverted, ref_inverted);
        CHECK_MSG(fabs(one.max_stretch - ref) < 1e-9, "%.17g against %.17g", one.max_stretch, ref);
        double J;
        CHECK(one.max_stretch_elem >= 0 && fabs(element_stretch(tl, u, one.max_stretch_elem, &J) - ref) < 1e-9);
        if (!pushed) {
            CHECK_EQ_INT(one.inverted, 0);
            CHECK_MSG(one.max_stretch > 1 + a * (xmax - h) * (xmax - h) / xmax && one.max_stretch < 1 + a * xmax + 1e-3,
                      "%.6f", one.max_stretch);
        }
    }
    omp_set_num_threads(threads);
    CHECK(mid >= 0);
    CHECK(one.inverted > 0);
    pt_data_free(d);
    pt_model_free(m);
}

CHECK_MAIN("tissue_spec", CASE(section_errors_name_their_paths), CASE(build_errors_name_the_tissue),
           CASE(runtime_parameters_and_info), CASE(element_choice), CASE(mass_scaling_choice),
           CASE(strain_summary_is_the_same_on_any_thread_count))
