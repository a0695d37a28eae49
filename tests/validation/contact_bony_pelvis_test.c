/* Through pt_step: a sphere a little wider than the inlet's antero-posterior diameter, dropped
 * under gravity into the procedural gynecoid pelvis given as contact meshes by name (both hip
 * bones and the sacrum), comes to rest on the bone at the inlet: no motion over the last half
 * second, shallow penetration at bone-like contact stiffness, centre above the inlet plane and on
 * its axis; a narrower one (11.1 cm, just under the conjugate) sinks further into the brim and
 * rests lower, on more points. Penetration bound: 1.5 mm at 1e5 N/m for the 15 N weight. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "partus/partus.h"

static pt_model *scene(double radius, double y0)
{
    char json[4096], err[1024] = "";
    snprintf(json, sizeof json,
             "{\"name\": \"bony-pelvis\", \"time_step_s\": 0.001, \"gravity\": true,"
             " \"bodies\": ["
             "  {\"name\": \"pelvis\", \"mass_kg\": 10, \"fixed\": true, \"inertia_kg_m2\": [1, 1, 1]},"
             "  {\"name\": \"ball\", \"mass_kg\": 1.5, \"position_m\": [0.002, %g, 0.003],"
             "   \"linear_damping_ns_per_m\": 5, \"rotational_damping_nms_per_deg\": 0.001,"
             "   \"shape\": {\"type\": \"sphere\", \"size_m\": [%g, %g, %g]}}],"
             " \"contact\": {\"stiffness_n_per_m\": 1e5, \"damping_ns_per_m\": 80, \"friction\": 0.3, \"meshes\": ["
             "   {\"body\": \"pelvis\", \"pelvis\": {\"source\": \"gynecoid\", \"bone\": \"hip_left\"}},"
             "   {\"body\": \"pelvis\", \"pelvis\": {\"source\": \"gynecoid\", \"bone\": \"hip_right\"}},"
             "   {\"body\": \"pelvis\", \"pelvis\": {\"source\": \"gynecoid\", \"bone\": \"sacrum\"}}]}}",
             y0, radius, radius, radius);
    pt_spec *s = pt_spec_parse(json, strlen(json), err, sizeof err);
    CHECK_MSG(s != NULL, "spec: %s", err);
    if (!s) return NULL;
    pt_model *m = pt_compile(s, err, sizeof err);
    CHECK_MSG(m != NULL, "compile: %s", err);
    pt_spec_free(s);
    return m;
}

/* Drops the ball, returns its resting centre; fills the last half second's largest kinetic
 * energy and penetration. */
static pt_vec3 drop(double radius, double *ke_max, double *depth_max, int *ncontact)
{
    pt_vec3 rest = {NAN, NAN, NAN};
    pt_model *m = scene(radius, 0.08);
    if (!m) return rest;
    pt_data *d = pt_data_create(m);
    int b = pt_body_index(m, "ball");
    pt_metrics_t mt;
    *ke_max = *depth_max = 0;
    while (d->time < 3.0 - 1e-9) {
        pt_step(m, d);
        if (d->time < 2.5) continue;
        pt_metrics(m, d, &mt);
        *ke_max = fmax(*ke_max, mt.kinetic_energy);
        for (int i = 0; i < pt_contact_count(m, d); i++) {
            pt_contact c;
            pt_contact_get(m, d, i, &c);
            *depth_max = fmax(*depth_max, c.depth);
        }
    }
    *ncontact = pt_contact_count(m, d);
    rest = ptu_v3_load(&d->body_pos[3 * b]);
    CHECK_EQ_INT(d->warnings, 0);
    pt_data_free(d);
    pt_model_free(m);
    return rest;
}

static void balls_rest_on_the_brim(void)
{
    double ke, depth;
    int n;
    /* 12 cm across: wider than the 11.5 cm conjugate, narrower than the 13 cm transverse. */
    pt_vec3 c = drop(0.06, &ke, &depth, &n);
    printf("  12 cm ball at rest at (%.1f, %.1f, %.1f) cm on %d contacts; kinetic energy %.2g J, deepest %.2f mm\n",
           100 * c.x, 100 * c.y, 100 * c.z, n, ke, 1e3 * depth);
    CHECK(n >= 2);
    CHECK_MSG(ke < 1e-6, "still moving: %g J", ke);
    CHECK_MSG(depth < 1.5e-3, "penetration %g m", depth);
    CHECK_MSG(c.y > 0 && c.y < 0.06, "centre at y = %g m", c.y);
    CHECK_MSG(hypot(c.x, c.z) < 0.02, "off the inlet axis by %g m", hypot(c.x, c.z));
    int n2;
    pt_vec3 c2 = drop(0.0555, &ke, &depth, &n2);
    printf("  11.1 cm ball at rest at (%.1f, %.1f, %.1f) cm on %d contacts; kinetic energy %.2g J, deepest %.2f mm\n",
           100 * c2.x, 100 * c2.y, 100 * c2.z, n2, ke, 1e3 * depth);
    CHECK(n2 >= 2);
    CHECK_MSG(ke < 1e-6, "still moving: %g J", ke);
    CHECK_MSG(depth < 1.5e-3, "penetration %g m", depth);
    CHECK_MSG(c2.y < c.y - 0.01 && c2.y > -0.05, "centre at y = %g m (the wide ball's at %g m)", c2.y, c.y);
    CHECK_MSG(hypot(c2.x, c2.z) < 0.02, "off the inlet axis by %g m", hypot(c2.x, c2.z));
}

CHECK_MAIN("contact_bony_pelvis", CASE(balls_rest_on_the_brim))
