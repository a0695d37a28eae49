/* Through pt_step: a head-shaped ellipsoid released into a pelvis-like funnel comes to rest
 * without jitter, and fast bodies do not pass through surfaces at the largest time step a
 * scenario may have. */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "partus/partus.h"

/* The fetal head of the neck bench scenario: 1.5 kg, semi-axes 47, 50, 57.5 mm. A light body
 * damping (5 N s/m, 0.001 N m s/deg, far below the thesis's 9650 N s/m) stands for the tissue
 * around the head: without any, a head on two points rolls like a pendulum for ever, since
 * rolling does no work at the contacts. Energy that flickering contacts pumped in would still
 * show. */
static pt_model *scene_with(double dt, const char *body, const char *mesh, double y0, double vy0, const char *extra,
                            double stiffness)
{
    char json[4096], err[1024] = "";
    snprintf(json, sizeof json,
             "{\"name\": \"contact-scene\", \"time_step_s\": %g, \"gravity\": true,"
             " \"bodies\": ["
             "  {\"name\": \"pelvis\", \"mass_kg\": 10, \"fixed\": true, \"inertia_kg_m2\": [1, 1, 1]},"
             "  {\"name\": \"head\", \"mass_kg\": 1.5, \"position_m\": [0.003, %g, -0.002], %s"
             "   \"velocity_m_per_s\": [0, %g, 0], \"orientation\": {\"axis\": [1, 0.2, 0], \"angle_deg\": 20},"
             "   \"shape\": %s}],"
             " \"contact\": {\"stiffness_n_per_m\": %g, \"damping_ns_per_m\": 80, \"friction\": 0.3,"
             "   \"meshes\": [{\"body\": \"pelvis\", %s}]}}",
             dt, y0, extra, vy0, body, stiffness, mesh);
    pt_spec *s = pt_spec_parse(json, strlen(json), err, sizeof err);
    CHECK_MSG(s != NULL, "spec: %s", err);
    if (!s) return NULL;
    pt_model *m = pt_compile(s, err, sizeof err);
    CHECK_MSG(m != NULL, "compile: %s", err);
    pt_spec_free(s);
    return m;
}

static pt_model *scene(double dt, const char *body, const char *mesh, double y0, double vy0)
{
    return scene_with(dt, body, mesh, y0, vy0,
                      "\"linear_damping_ns_per_m\": 5, \"rotational_damping_nms_per_deg\": 0.001,", 2e4);
}

static const char *HEAD = "{\"type\": \"ellipsoid\", \"size_m\": [0.047, 0.05, 0.0575]}";
/* Inlet radius 80 mm narrowing to 30 mm over 100 mm: the head wedges about half way down. */
static const char *FUNNEL = "\"funnel\": {\"top_radius_m\": 0.08, \"bottom_radius_m\": 0.03, \"height_m\": 0.1,"
                            " \"wall_m\": 0.01, \"segments\": 96, \"rings\": 24}";

static double deepest(const pt_model *m, const pt_data *d)
{
    double worst = 0;
    for (int i = 0; i < pt_contact_count(m, d); i++) {
        pt_contact c;
        pt_contact_get(m, d, i, &c);
        worst = fmax(worst, c.depth);
    }
    return worst;
}

static void head_comes_to_rest_in_funnel(void)
{
    pt_model *m = scene(1e-3, HEAD, FUNNEL, 0.09, 0);
    if (!m) return;
    pt_data *d = pt_data_create(m);
    int h = pt_body_index(m, "head");
    pt_metrics_t mt;
    while (d->time < 2.5 - 1e-9) pt_step(m, d);
    /* The last half second: at rest, no jitter, the same contact points throughout. */
    int ids[64], nid = pt_contact_count(m, d), changed = 0;
    for (int i = 0; i < nid && i < 64; i++) {
        pt_contact c;
        pt_contact_get(m, d, i, &c);
        ids[i] = c.id;
    }
    double ke_max = 0, depth_max = 0, y0 = d->body_pos[3 * h + 1];
    while (d->time < 3.0 - 1e-9) {
        pt_step(m, d);
        pt_metrics(m, d, &mt);
        ke_max = fmax(ke_max, mt.kinetic_energy);
        depth_max = fmax(depth_max, deepest(m, d));
        if (pt_contact_count(m, d) != nid) changed = 1;
        for (int i = 0; i < nid && i < 64 && !changed; i++) {
            pt_contact c;
            pt_contact_get(m, d, i, &c);
            changed |= c.id != ids[i];
        }
    }
    double drift = d->body_pos[3 * h + 1] - y0;
    printf("  head at rest at y = %.4f m on %d contact points: max kinetic energy %.3g J over the last 0.5 s,"
           " deepest penetration %.3g mm, drift %.3g m\n",
           d->body_pos[3 * h + 1], nid, ke_max, 1e3 * depth_max, drift);
    CHECK(nid >= 2);
    CHECK_MSG(ke_max < 1e-6, "kinetic energy %g J", ke_max);
    CHECK_EQ_INT(changed, 0);
    /* Stated tolerance: penetration under 1 mm (the static load is ~15 N over several points). */
    CHECK_MSG(depth_max < 1e-3, "penetration %g m", depth_max);
    /* Resting inside the funnel, not fallen through: centre above the narrow end. */
    CHECK(d->body_pos[3 * h + 1] > -0.05 && d->body_pos[3 * h + 1] < 0.05);
    CHECK_EQ_INT(d->warnings, 0);
    pt_data_free(d);
    pt_model_free(m);
}

/* 0.05 s is the largest time step a scenario file accepts (spec: time_step_s <= 0.05). */
static void no_tunnelling_at_largest_step(void)
{
    const double dts[] = {0.05, 0.02, 0.005};
    for (int k = 0; k < 3; k++) {
        /* A ball thrown down at 5 m/s onto a floor: at 0.05 s it covers three of its diameters
         * per step. Its centre must never go below the floor, and it must end resting on it
         * (the soft penalty lets it sink up to v sqrt(m/k) = 43 mm at impact, more than its
         * radius, so the test is the floor's plane, not the radius). */
        pt_model *m = scene(dts[k], "{\"type\": \"sphere\", \"size_m\": [0.04, 0.04, 0.04]}",
                            "\"grid\": {\"size_m\": [2, 0, 2], \"cells\": [9, 0, 9]}", 0.5, -5.0);
        if (!m) return;
        pt_data *d = pt_data_create(m);
        int h = pt_body_index(m, "head");
        double ymin = 1;
        while (d->time < 3.0 - 1e-9) {
            pt_step(m, d);
            ymin = fmin(ymin, d->body_pos[3 * h + 1]);
        }
        double yend = d->body_pos[3 * h + 1];
        printf("  dt %.3f s: ball (r 40 mm) lowest centre height %.4f m, at rest at %.4f m\n", dts[k], ymin, yend);
        CHECK_MSG(ymin > 0, "dt %g: the centre went to %g m, through the floor", dts[k], ymin);
        CHECK_NEAR(yend, 0.04 - 1.5 * 9.81 / 2e4, 2e-4);
        pt_data_free(d);
        pt_model_free(m);
        /* The head driven into the funnel by the thesis's largest expulsion force (220 N) against
         * its body damping (9650 N s/m, 3 N m s/deg) and bone-stiff contact (1e5 N/m) stops in
         * it: the 60 mm outlet is 34 mm narrower than the head. */
        m = scene_with(dts[k], HEAD, FUNNEL, 0.03, 0,
                       "\"linear_damping_ns_per_m\": 9650, \"rotational_damping_nms_per_deg\": 3,", 1e5);
        if (!m) return;
        d = pt_data_create(m);
        double push[3] = {0, -220, 0};
        ymin = 1;
        while (d->time < 3.0 - 1e-9) {
            if (pt_apply_force(m, d, h, &d->body_pos[3 * h], push, m->dt) != PT_OK) CHECK(0);
            pt_step(m, d);
            ymin = fmin(ymin, d->body_pos[3 * h + 1]);
        }
        printf("  dt %.3f s: head pushed with 220 N, lowest centre %.4f m, end %.4f m, deepest %.2f mm\n", dts[k],
               ymin, d->body_pos[3 * h + 1], 1e3 * deepest(m, d));
        CHECK_MSG(ymin > -0.03, "dt %g: head centre reached %g m, through the funnel", dts[k], ymin);
        CHECK(fabs(d->body_pos[3 * h]) < 0.08 && fabs(d->body_pos[3 * h + 2]) < 0.08);
        pt_data_free(d);
        pt_model_free(m);
    }
}

CHECK_MAIN("contact_pelvis", CASE(head_comes_to_rest_in_funnel), CASE(no_tunnelling_at_largest_step))
