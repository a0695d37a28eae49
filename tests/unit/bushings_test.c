/* The scenario's bushings section: a mobile sacrum on the pelvis as in thesis Table 4.1, a
 * bushing that lets go at an event, and one at rest in its bodies' turned starting poses. */
#include "scene.h"

#include <math.h>
#include <stdio.h>

static const char *sacrum_json =
    "{\"time_step_s\": 0.002, \"bodies\": ["
    "{\"name\": \"pelvis\", \"mass_kg\": 1, \"fixed\": true, \"inertia_kg_m2\": [1, 1, 1]},"
    "{\"name\": \"sacrum\", \"mass_kg\": 1, \"linear_damping_ns_per_m\": 3650, \"rotational_damping_nms_per_deg\": 0.01,"
    " \"position_m\": [0, 0.05, -0.08], \"shape\": {\"type\": \"box\", \"size_m\": [0.05, 0.05, 0.02]}}],"
    "\"bushings\": [{\"name\": \"sacrum\", \"parent\": \"pelvis\", \"child\": \"sacrum\","
    " \"parent_anchor_m\": [0, 0.05, -0.08], \"source\": \"Table 4.1\","
    " \"k_flexion_nm_per_deg\": 0.0125, \"dead_flexion_deg\": 10, \"k_axial_nm_per_deg\": 0.0125, \"dead_axial_deg\": 10,"
    " \"k_compression_n_per_m\": 3000, \"k_tension_n_per_m\": 3000, \"k_shear_n_per_m\": 3000}],"
    "\"loads\": [{\"body\": \"sacrum\", \"torque_nm\": [%g, %g, 0]}]}";

static double steady(double tx, double ty, int axis)
{
    char json[2048];
    snprintf(json, sizeof json, sacrum_json, tx, ty);
    pt_model *m = scene_compile(json);
    if (!m) return 0;
    pt_data *d = pt_data_create(m);
    scene_run(m, d, 30);
    double a = d->bushing_angle[axis];
    CHECK_EQ_INT(d->warnings, 0);
    CHECK(pt_param_find(m, "sacrum.k_flexion_nm_per_deg") >= 0);
    pt_data_free(d);
    pt_model_free(m);
    return a;
}

static void sacrum_opens_beyond_ten_degrees(void)
{
    /* 0.05 N m beyond the 10 degree dead zone at 0.0125 N m/deg: 14 degrees */
    CHECK_NEAR(steady(0.05, 0, 0) / PT_DEG, 10 + 0.05 / 0.0125, 1e-3);
    CHECK_NEAR(steady(0, 0.025, 1) / PT_DEG, 10 + 0.025 / 0.0125, 1e-3);
    /* extension has no spring (k_e = 0 in Table 4.1): a small torque finds no resistance but
       the body damping, so the sacrum keeps turning */
    CHECK(steady(-0.02, 0, 0) / PT_DEG < -20);
}

static void bushing_lets_go_at_its_event(void)
{
    /* a kinematic head crossing the outlet: the upright spring on the free trunk holds it
       until "head born", then exerts nothing */
    const char *json =
        "{\"time_step_s\": 0.01, \"bodies\": ["
        "{\"name\": \"pelvis\", \"mass_kg\": 1, \"fixed\": true, \"inertia_kg_m2\": [1, 1, 1]},"
        "{\"name\": \"trunk\", \"mass_kg\": 2.5, \"position_m\": [0, 0.2, 0], \"shape\": {\"type\": \"ellipsoid\", \"size_m\": [0.06, 0.1, 0.045]}},"
        "{\"name\": \"head\", \"mass_kg\": 1.5, \"fixed\": true, \"position_m\": [0, -0.2, 0],"
        " \"shape\": {\"type\": \"ellipsoid\", \"size_m\": [0.047, 0.05, 0.0575]}}],"
        "\"bushings\": [{\"name\": \"upright\", \"parent\": \"pelvis\", \"child\": \"trunk\", \"child_anchor_m\": [0, 0, 0],"
        " \"parent_anchor_m\": [0, 0.2, 0], \"release_on\": \"head born\", \"k_shear_n_per_m\": 100,"
        " \"k_compression_n_per_m\": 100, \"k_tension_n_per_m\": 100}],"
        "\"labour\": {\"outlet_y_m\": -0.09, \"interspinous_y_m\": -0.04},"
        "\"loads\": [{\"body\": \"trunk\", \"force_n\": [1, 0, 0]}]}";
    pt_model *m = scene_compile(json);
    if (!m) return;
    pt_data *d = pt_data_create(m);
    /* the head starts below the outlet, so the head is born in the first step and the trunk
       is free from then on: 1 N on 2.5 kg for 1 s */
    scene_run(m, d, 1.0);
    CHECK(pt_event_time(m, d, PT_EV_HEAD_BORN) >= 0);
    CHECK_NEAR(d->body_pos[3 * 1], 0.5 * 0.4 * 1.0, 0.01);
    CHECK_NEAR(d->bushing_force[0], 0, 0);
    pt_data_free(d);
    pt_model_free(m);
    char err[2048];
    const char *bad = "{\"bodies\": [{\"name\": \"a\", \"mass_kg\": 1, \"inertia_kg_m2\": [1, 1, 1]}],"
                      "\"bushings\": [{\"name\": \"neck\", \"parent\": \"a\", \"child\": \"b\", \"release_on\": \"birth\"}]}";
    CHECK(pt_spec_parse(bad, strlen(bad), err, sizeof err) == NULL);
    CHECK_MSG(strstr(err, "bushings[0].child: 'b' is not a body"), "%s", err);
    CHECK_MSG(strstr(err, "bushings[0].release_on: 'birth' is not an event"), "%s", err);
    CHECK_MSG(strstr(err, "bushings[0].name: 'neck' is taken"), "%s", err);
}

/* A bushing is at rest in the bodies' starting poses, however each is turned: a trunk set 40
 * degrees about the vertical and 20 about x from the pelvis (as a fetal position places it) feels
 * no torque from an upright spring until it moves, and one turned further by a load comes back. */
static void bushing_rests_in_the_starting_poses(void)
{
    const double s20 = sin(10 * PT_DEG), c20 = cos(10 * PT_DEG), s40 = sin(20 * PT_DEG), c40 = cos(20 * PT_DEG);
    /* q = q_y(40) q_x(20) */
    double q[4] = {c40 * s20, s40 * c20, -s40 * s20, c40 * c20};
    char json[2048];
    snprintf(json, sizeof json,
             "{\"time_step_s\": 0.002, \"gravity\": false, \"bodies\": ["
             "{\"name\": \"pelvis\", \"mass_kg\": 1, \"fixed\": true, \"inertia_kg_m2\": [1, 1, 1]},"
             "{\"name\": \"trunk\", \"mass_kg\": 2.5, \"rotational_damping_nms_per_deg\": 0.01, \"position_m\": [0, 0.2, 0],"
             " \"orientation\": {\"quat_xyzw\": [%.17g, %.17g, %.17g, %.17g]},"
             " \"shape\": {\"type\": \"ellipsoid\", \"size_m\": [0.06, 0.1, 0.045]}}],"
             "\"bushings\": [{\"name\": \"upright\", \"parent\": \"pelvis\", \"child\": \"trunk\","
             " \"k_flexion_nm_per_deg\": 0.2, \"k_extension_nm_per_deg\": 0.2, \"k_lateral_nm_per_deg\": 0.2,"
             " \"k_compression_n_per_m\": 0, \"k_tension_n_per_m\": 0, \"k_shear_n_per_m\": 0}],"
             "\"loads\": [{\"body\": \"trunk\", \"torque_nm\": [1, 0, 0], \"end_s\": 0.5}]}",
             q[0], q[1], q[2], q[3]);
    pt_model *m = scene_compile(json);
    if (!m) return;
    pt_data *d = pt_data_create(m);
    pt_step(m, d);
    for (int a = 0; a < 3; a++) CHECK_NEAR(d->bushing_angle[a], 0, 1e-3 * PT_DEG);
    /* the 1 N m load bends it by about 1 / 0.2 = 5 degrees; released, it returns to the start */
    scene_run(m, d, 0.5);
    CHECK(d->bushing_angle[0] > 2 * PT_DEG);
    scene_run(m, d, 30);
    for (int a = 0; a < 3; a++) CHECK_NEAR(d->bushing_angle[a], 0, 0.05 * PT_DEG);
    for (int i = 0; i < 4; i++) CHECK_NEAR(fabs(d->body_quat[4 + i]), fabs(q[i]), 1e-3);
    CHECK_EQ_INT(d->warnings, 0);
    pt_data_free(d);
    pt_model_free(m);
}

CHECK_MAIN("bushings", CASE(sacrum_opens_beyond_ten_degrees), CASE(bushing_lets_go_at_its_event),
           CASE(bushing_rests_in_the_starting_poses))
