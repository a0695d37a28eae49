/* A scene step ends in a state with no inverted tissue element: when the explicit update of its
 * last substep inverts one, the step is refused and the tissue goes back to the step's start, so
 * that a later refused step has a good state to return to. */
#include "scene.h"

#include <math.h>

/* A 6 x 2 x 6 cm block whose bottom face is held, stepped at 0.1 ms: one TLED substep per step,
 * so that the update of a step's only substep is its last. */
static const char *block_json =
    "{\"time_step_s\": 0.0001, \"gravity\": false, \"bodies\": ["
    " {\"name\": \"ball\", \"mass_kg\": 1, \"fixed\": true, \"position_m\": [0, 1, 0],"
    "  \"shape\": {\"type\": \"sphere\", \"size_m\": [0.01, 0, 0]}}],"
    " \"tissues\": [{\"name\": \"block\", \"box\": {\"lo_m\": [-0.03, 0, -0.03], \"hi_m\": [0.03, 0.02, 0.03],"
    "  \"cells\": [3, 2, 3]}, \"fix_plane\": {\"normal\": [0, 1, 0], \"offset_m\": 0}, \"contact_bodies\": []}]}";

/* Six times the signed volume of the tetrahedron of corners c[0..3]. */
static double volume6(const double c[4][3])
{
    double p[3], q[3], r[3];
    for (int k = 0; k < 3; k++) p[k] = c[1][k] - c[0][k], q[k] = c[2][k] - c[0][k], r[k] = c[3][k] - c[0][k];
    return p[0] * (q[1] * r[2] - q[2] * r[1]) - p[1] * (q[0] * r[2] - q[2] * r[0]) + p[2] * (q[0] * r[1] - q[1] * r[0]);
}

/* Elements whose volume ratio J is at most 0.01, the engine's limit for an inverted element. */
static int inverted_elements(const pt_model *m, const pt_data *d)
{
    pt_tissue_info ti;
    pt_tissue_get(m, 0, &ti);
    const double *u = pt_tissue_displacement(m, d, 0);
    int n = 0;
    for (int e = 0; e < ti.nelem; e++) {
        double now[4][3], ref[4][3];
        for (int a = 0; a < 4; a++)
            for (int k = 0; k < 3; k++) {
                int node = ti.elem[4 * e + a];
                ref[a][k] = ti.x0[3 * node + k];
                now[a][k] = ref[a][k] + u[3 * node + k];
            }
        n += !(volume6(now) / volume6(ref) > 0.01);
    }
    return n;
}

/* A top corner node thrown down at 300 m/s passes through the 2 cm block in one substep. */
static void a_step_that_inverts_the_tissue_is_refused(void)
{
    pt_model *m = scene_compile(block_json);
    if (!m) return;
    pt_tissue_info ti;
    pt_tissue_get(m, 0, &ti);
    CHECK(ti.dt_substep >= 0.0001);
    pt_data *d = pt_data_create(m);
    int top = -1;
    for (int n = 0; n < ti.nnode && top < 0; n++)
        if (ti.x0[3 * n + 1] == 0.02 && ti.x0[3 * n] == 0.03 && ti.x0[3 * n + 2] == 0.03) top = n;
    CHECK(top >= 0);
    if (top < 0) goto done;
    d->tissue_u_prev[3 * top + 1] = 0.03; /* 3 cm above where it is, one substep ago */
    pt_step(m, d);
    CHECK_EQ_INT((int)d->warnings, 1);
    CHECK_EQ_INT(inverted_elements(m, d), 0);
    /* the node's speed is gone with the refused step: the block rests from then on */
    for (int i = 0; i < 100; i++) pt_step(m, d);
    CHECK_EQ_INT((int)d->warnings, 1);
    CHECK_EQ_INT(inverted_elements(m, d), 0);
    CHECK(fabs(pt_tissue_displacement(m, d, 0)[3 * top + 1]) < 1e-3);
done:
    pt_data_free(d);
    pt_model_free(m);
}

CHECK_MAIN("tissue_step", CASE(a_step_that_inverts_the_tissue_is_refused))
