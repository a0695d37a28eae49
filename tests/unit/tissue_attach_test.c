/* Tissue nodes held to a moving bone follow it: the fixed nodes that lie on a body's collision
 * mesh are carried rigidly by that body's pose, while nodes held next to a fixed body, or too far
 * from every mesh, stay where they are. */
#include "scene.h"

#include <math.h>

/* A 6 x 2 x 6 cm block whose bottom face (y = 0) is held; a plate carries a grid at gap_m below
 * that face and drifts and turns freely (a ball far above is the body the contact section
 * needs). */
static char json[4096];
static const char *scenario(int plate_fixed, double gap_m)
{
    snprintf(json, sizeof json,
             "{\"time_step_s\": 0.001, \"gravity\": false, \"bodies\": ["
             " {\"name\": \"plate\", \"mass_kg\": 1, \"fixed\": %s, \"inertia_kg_m2\": [0.001, 0.001, 0.001],"
             "  \"position_m\": [0, %g, 0], \"velocity_m_per_s\": [0.002, -0.01, 0],"
             "  \"angular_velocity_deg_per_s\": [0, 10, 4]},"
             " {\"name\": \"ball\", \"mass_kg\": 1, \"position_m\": [0, 1, 0], \"shape\": {\"type\": \"sphere\", \"size_m\": [0.01, 0, 0]}}],"
             " \"contact\": {\"bodies\": [\"ball\"], \"meshes\": [{\"body\": \"plate\", \"grid\": {\"size_m\": [0.1, 0, 0.1], \"cells\": [4, 0, 4]}}]},"
             " \"tissues\": [{\"name\": \"block\", \"box\": {\"lo_m\": [-0.03, 0, -0.03], \"hi_m\": [0.03, 0.02, 0.03],"
             "  \"cells\": [3, 2, 3]}, \"fix_plane\": {\"normal\": [0, 1, 0], \"offset_m\": 0}, \"contact_bodies\": []}]}",
             plate_fixed ? "true" : "false", -gap_m);
    return json;
}

/* Largest distance between a held node and where the plate's pose carries it. */
static double worst_follow_error(const pt_model *m, const pt_data *d, double gap_m, int *held)
{
    pt_tissue_info ti;
    pt_tissue_get(m, 0, &ti);
    const double *u = pt_tissue_displacement(m, d, 0);
    pt_quat q = ptu_q_load(&d->body_quat[0]);
    pt_vec3 c = ptu_v3_load(&d->body_pos[0]);
    double worst = 0;
    *held = 0;
    for (int n = 0; n < ti.nnode; n++) {
        pt_vec3 x0 = ptu_v3_load(ti.x0 + 3 * n);
        if (x0.y != 0) continue;
        (*held)++;
        pt_vec3 want = ptu_v3_add(c, ptu_q_rotate(q, ptu_v3_sub(x0, ptu_v3(0, -gap_m, 0))));
        pt_vec3 got = ptu_v3_add(x0, ptu_v3_load(u + 3 * n));
        worst = fmax(worst, ptu_v3_norm(ptu_v3_sub(got, want)));
    }
    return worst;
}

static void held_nodes_follow_a_moving_bone(void)
{
    pt_model *m = scene_compile(scenario(0, 0.002));
    if (!m) return;
    pt_data *d = pt_data_create(m);
    scene_run(m, d, 0.5);
    int held;
    double err = worst_follow_error(m, d, 0.002, &held);
    CHECK_EQ_INT(held, 16);
    CHECK_MSG(err < 1e-9, "held nodes are %.3g m from where the plate carries them", err);
    /* the plate has moved 5 mm and turned 5 degrees, so following it is not standing still */
    const double *u = pt_tissue_displacement(m, d, 0);
    CHECK(fabs(u[1] + 0.005) < 0.002);
    CHECK_EQ_INT((int)d->warnings, 0);
    pt_data_free(d);
    pt_model_free(m);
}

static void nodes_near_a_fixed_body_or_far_from_bone_stay(void)
{
    double gaps[2] = {0.0, 0.02};
    int fixed[2] = {1, 0};
    for (int k = 0; k < 2; k++) {
        pt_model *m = scene_compile(scenario(fixed[k], gaps[k]));
        if (!m) return;
        pt_data *d = pt_data_create(m);
        scene_run(m, d, 0.3);
        pt_tissue_info ti;
        pt_tissue_get(m, 0, &ti);
        const double *u = pt_tissue_displacement(m, d, 0);
        double moved = 0;
        for (int n = 0; n < ti.nnode; n++)
            if (ti.x0[3 * n + 1] == 0) moved = fmax(moved, ptu_v3_norm(ptu_v3_load(u + 3 * n)));
        CHECK_MSG(moved == 0, "case %d: a held node moved %.3g m", k, moved);
        pt_data_free(d);
        pt_model_free(m);
    }
}

CHECK_MAIN("tissue_attach", CASE(held_nodes_follow_a_moving_bone), CASE(nodes_near_a_fixed_body_or_far_from_bone_stay))
