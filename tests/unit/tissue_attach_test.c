/* Tissue nodes that lie on a moving body's collision mesh are left free, while nodes held next to
 * a fixed body, or too far from every mesh, stay held. */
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

/* Largest displacement of a node of the block's bottom face. */
static double bottom_moved(const pt_model *m, const pt_data *d)
{
    pt_tissue_info ti;
    pt_tissue_get(m, 0, &ti);
    const double *u = pt_tissue_displacement(m, d, 0);
    double moved = 0;
    for (int n = 0; n < ti.nnode; n++)
        if (ti.x0[3 * n + 1] == 0) moved = fmax(moved, ptu_v3_norm(ptu_v3_load(u + 3 * n)));
    return moved;
}

/* On a moving plate the 16 bottom nodes are free: nothing holds the block, so it stays where it
 * is while the plate drifts 5 mm away under it. */
static void nodes_on_a_moving_bone_are_free(void)
{
    pt_model *m = scene_compile(scenario(0, 0.002));
    if (!m) return;
    pt_tissue_info ti;
    pt_tissue_get(m, 0, &ti);
    CHECK_EQ_INT(ti.nfixed, 0);
    pt_data *d = pt_data_create(m);
    scene_run(m, d, 0.5);
    CHECK(fabs(d->body_pos[1] + 0.002 + 0.005) < 0.001);
    double moved = bottom_moved(m, d);
    CHECK_MSG(moved < 1e-9, "a free bottom node moved %.3g m", moved);
    CHECK_EQ_INT((int)d->warnings, 0);
    pt_data_free(d);
    pt_model_free(m);
}

/* Next to a fixed plate, or 2 cm from a moving one, the 16 bottom nodes stay held. */
static void nodes_near_a_fixed_body_or_far_from_bone_stay(void)
{
    double gaps[2] = {0.0, 0.02};
    int fixed[2] = {1, 0};
    for (int k = 0; k < 2; k++) {
        pt_model *m = scene_compile(scenario(fixed[k], gaps[k]));
        if (!m) return;
        pt_tissue_info ti;
        pt_tissue_get(m, 0, &ti);
        CHECK_EQ_INT(ti.nfixed, 16);
        pt_data *d = pt_data_create(m);
        scene_run(m, d, 0.3);
        double moved = bottom_moved(m, d);
        CHECK_MSG(moved == 0, "case %d: a held node moved %.3g m", k, moved);
        pt_data_free(d);
        pt_model_free(m);
    }
}

CHECK_MAIN("tissue_attach", CASE(nodes_on_a_moving_bone_are_free), CASE(nodes_near_a_fixed_body_or_far_from_bone_stay))
