/* Scenario validation: every error names its JSON path, unit and range, and all errors of
 * a file are reported together. */
#include "scene.h"

#include <string.h>

static int contains(const char *hay, const char *needle) { return strstr(hay, needle) != NULL; }

static char err[8192];

static pt_spec *parse(const char *json)
{
    return pt_spec_parse(json, strlen(json), err, sizeof err);
}

static void every_error_at_once_with_path_unit_and_range(void)
{
    pt_spec *s = parse("{\"time_step_s\": 0.5, \"bodies\": ["
                       "{\"name\": \"a\", \"mass_kg\": 0, \"inertia_kg_m2\": [1, 1, 1]},"
                       "{\"name\": \"b\", \"mass_kg\": 1, \"inertia_kg_m2\": [1, \"x\", 1], \"colour\": 3}]}");
    CHECK(s == NULL);
    CHECK_MSG(contains(err, "time_step_s: 0.5 s is outside the allowed range 1e-06 to 0.05 s"), "%s", err);
    CHECK_MSG(contains(err, "bodies[0].mass_kg: 0 kg is outside the allowed range 0.001 to 1000 kg"), "%s", err);
    CHECK_MSG(contains(err, "bodies[1].inertia_kg_m2[1]: is a string; expected a number in kg m^2"), "%s", err);
    CHECK_MSG(contains(err, "bodies[1].colour: unknown field"), "%s", err);
    int lines = 1;
    for (const char *c = err; *c; c++) lines += *c == '\n';
    CHECK_EQ_INT(lines, 4);
}

static void malformed_json_gives_line_and_column(void)
{
    CHECK(parse("{\"bodies\": [\n {\"name\": \"a\",,}]}") == NULL);
    CHECK_MSG(contains(err, "not valid JSON at line 2"), "%s", err);
    CHECK(parse("") == NULL);
    CHECK(parse("[1, 2]") == NULL);
    CHECK_MSG(contains(err, "expected an object"), "%s", err);
    CHECK(parse("{\"bodies\": [{\"name\": \"a\", \"mass_kg\": 1, \"inertia_kg_m2\": [1,1,1]}], \"bodies\": []}") == NULL);
}

static void neck_errors_name_the_preset_and_bodies(void)
{
    const char *bodies = "\"bodies\": [{\"name\": \"trunk\", \"mass_kg\": 2, \"inertia_kg_m2\": [1, 1, 1]},"
                         "{\"name\": \"head\", \"mass_kg\": 1, \"inertia_kg_m2\": [1, 1, 1]}]";
    char json[1024];
    snprintf(json, sizeof json, "{%s, \"neck\": {\"preset\": \"NM09\"}}", bodies);
    CHECK(parse(json) == NULL);
    CHECK_MSG(contains(err, "neck.preset: 'NM09' is not a neck preset; known: NM01-table-3.7"), "%s", err);
    snprintf(json, sizeof json, "{%s, \"neck\": {\"model\": \"NM03\", \"child\": \"skull\"}}", bodies);
    CHECK(parse(json) == NULL);
    CHECK_MSG(contains(err, "neck.child: 'skull' is not a body of this scenario"), "%s", err);
    snprintf(json, sizeof json, "{%s, \"neck\": {\"preset\": \"NM03-table-4.5\", \"dead_flexion_deg\": 20, \"max_flexion_deg\": 10}}", bodies);
    CHECK(parse(json) == NULL);
    CHECK_MSG(contains(err, "must exceed its dead zone"), "%s", err);
    snprintf(json, sizeof json, "{%s, \"neck\": {\"preset\": \"NM03-table-4.5\", \"k_flexion_nm_per_deg\": -1}}", bodies);
    CHECK(parse(json) == NULL);
    CHECK_MSG(contains(err, "neck.k_flexion_nm_per_deg: -1 N m/deg is outside the allowed range 0 to 10000 N m/deg"), "%s", err);
    snprintf(json, sizeof json, "{%s, \"neck\": {\"preset\": \"NM03-table-4.5\", \"lower\": {}}}", bodies);
    CHECK(parse(json) == NULL);
    CHECK_MSG(contains(err, "only the two-pivot model NM04"), "%s", err);
    /* and a valid one, with an override in the thesis's units */
    snprintf(json, sizeof json, "{%s, \"neck\": {\"preset\": \"NM03-table-4.5\", \"k_flexion_nm_per_deg\": 0.02}}", bodies);
    pt_spec *s = parse(json);
    CHECK_MSG(s != NULL, "%s", err);
    pt_model *m = s ? pt_compile(s, err, sizeof err) : NULL;
    if (m) {
        pt_data *d = pt_data_create(m);
        int i = pt_param_find(m, "neck.k_flexion_nm_per_deg");
        CHECK(i >= 0);
        CHECK_NEAR(pt_param_get(m, d, i), 0.02, 1e-15);
        CHECK_NEAR(pt_param_get(m, d, pt_param_find(m, "neck.k_extension_nm_per_deg")), 0.04, 1e-15);
        pt_data_free(d);
    }
    pt_model_free(m);
    pt_spec_free(s);
}

static void loads_and_shapes_are_checked(void)
{
    CHECK(parse("{\"bodies\": [{\"name\": \"a\", \"mass_kg\": 1, \"shape\": {\"type\": \"cone\", \"size_m\": [1, 1, 1]}}],"
                "\"loads\": [{\"body\": \"b\", \"frame\": \"neck\", \"start_s\": 2, \"end_s\": 1}]}") == NULL);
    CHECK_MSG(contains(err, "bodies[0].shape.type: 'cone' is not a shape"), "%s", err);
    CHECK_MSG(contains(err, "loads[0].body: 'b' is not a body of this scenario"), "%s", err);
    CHECK_MSG(contains(err, "loads[0].end_s: 1 s is before start_s 2 s"), "%s", err);
    CHECK_MSG(contains(err, "frame 'neck' needs a neck section"), "%s", err);
    CHECK(parse("{\"bodies\": [{\"name\": \"a\", \"mass_kg\": 1}]}") == NULL);
    CHECK_MSG(contains(err, "bodies[0].inertia_kg_m2: missing; give the principal moments"), "%s", err);
}

static void runtime_parameters_are_range_checked(void)
{
    char e2[256];
    pt_spec *s = pt_spec_load("assets/scenarios/neck-bench.json", err, sizeof err);
    pt_model *m = s ? pt_compile(s, err, sizeof err) : NULL;
    CHECK_MSG(m != NULL, "%s", err);
    if (!m) { pt_spec_free(s); return; }
    pt_data *d = pt_data_create(m);
    for (int i = 0; i < 100; i++) pt_step(m, d);
    uint64_t h = pt_state_hash(m, d);
    CHECK_EQ_INT(pt_param_set(m, d, "neck.k_flexion_nm_per_deg", -3, e2, sizeof e2), PT_ERANGE);
    CHECK_MSG(contains(e2, "outside the allowed range 0 to 10000 N m/deg"), "%s", e2);
    CHECK_EQ_INT(pt_param_set(m, d, "neck.k_flexion_nm_per_deg", NAN, e2, sizeof e2), PT_ERANGE);
    CHECK_EQ_INT(pt_param_set(m, d, "neck.nonsense", 1, e2, sizeof e2), PT_ENOENT);
    CHECK_MSG(contains(e2, "'neck.nonsense' is not a parameter"), "%s", e2);
    CHECK(pt_state_hash(m, d) == h);
    /* a valid change acts: double the flexion stiffness, half the steady flexion angle */
    CHECK_EQ_INT(pt_param_set(m, d, "neck.k_flexion_nm_per_deg", 0.02, e2, sizeof e2), PT_OK);
    CHECK_EQ_INT(pt_param_set(m, d, "head.rotational_damping_nms_per_deg", 0.005, e2, sizeof e2), PT_OK);
    scene_run(m, d, 7.9);
    pt_metrics_t x;
    pt_metrics(m, d, &x);
    CHECK_NEAR(x.neck_flexion / PT_DEG, 0.2 / 0.02, 0.01);
    const pt_param_info *p = pt_param_info_at(m, pt_param_find(m, "neck.dead_axial_deg"));
    CHECK(p && strcmp(p->unit, "deg") == 0 && p->max == 180);
    CHECK(pt_param_info_at(m, m->nparam) == NULL);
    pt_data_free(d);
    pt_model_free(m);
    pt_spec_free(s);
}

CHECK_MAIN("spec", CASE(every_error_at_once_with_path_unit_and_range), CASE(malformed_json_gives_line_and_column),
           CASE(neck_errors_name_the_preset_and_bodies), CASE(loads_and_shapes_are_checked),
           CASE(runtime_parameters_are_range_checked))
