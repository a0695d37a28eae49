/* A block on an incline through pt_step: below the friction angle atan(mu) it sticks (no creep),
 * above it slides with the analytic acceleration g (sin a - mu cos a). */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "partus/partus.h"

static const double MU = 0.5, G = 9.81, HY = 0.025;

static pt_model *incline(double angle_deg, double dt)
{
    char json[2048], err[1024] = "";
    double a = angle_deg * PT_DEG;
    /* The block starts resting on the slope: its centre HY along the slope's normal. */
    double px = -sin(a) * HY, py = cos(a) * HY;
    snprintf(json, sizeof json,
             "{\"name\": \"incline\", \"time_step_s\": %g, \"gravity\": true,"
             " \"bodies\": ["
             "  {\"name\": \"slope\", \"mass_kg\": 10, \"fixed\": true, \"inertia_kg_m2\": [1, 1, 1],"
             "   \"orientation\": {\"axis\": [0, 0, 1], \"angle_deg\": %.17g}},"
             "  {\"name\": \"block\", \"mass_kg\": 1, \"position_m\": [%.17g, %.17g, 0],"
             "   \"orientation\": {\"axis\": [0, 0, 1], \"angle_deg\": %.17g},"
             "   \"shape\": {\"type\": \"box\", \"size_m\": [0.05, %g, 0.04]}}],"
             " \"contact\": {\"stiffness_n_per_m\": 1e5, \"damping_ns_per_m\": 300, \"friction\": %g,"
             "   \"meshes\": [{\"body\": \"slope\", \"grid\": {\"size_m\": [4, 0, 1], \"cells\": [7, 0, 3]}}]}}",
             dt, angle_deg, px, py, angle_deg, HY, MU);
    pt_spec *s = pt_spec_parse(json, strlen(json), err, sizeof err);
    CHECK_MSG(s != NULL, "spec: %s", err);
    if (!s) return NULL;
    pt_model *m = pt_compile(s, err, sizeof err);
    CHECK_MSG(m != NULL, "compile: %s", err);
    pt_spec_free(s);
    return m;
}

/* Down-slope coordinate of the block (m) and its speed along the slope (m/s). */
static double along(const pt_data *d, double a, int b, const double *v)
{
    const double *p = v ? v : &d->body_pos[3 * b];
    return -(cos(a) * p[0] + sin(a) * p[1]);
}

static void run(double angle_deg, double seconds, double *slide, double *accel, int *contacts)
{
    pt_model *m = incline(angle_deg, 1e-3);
    if (!m) return;
    pt_data *d = pt_data_create(m);
    int b = pt_body_index(m, "block");
    double a = angle_deg * PT_DEG;
    /* Let the contact settle for 0.1 s, then measure. */
    double start = along(d, a, b, NULL);
    while (d->time < 0.1 - 1e-9) pt_step(m, d);
    double x0 = along(d, a, b, NULL);
    printf("  settling moved the block %.3g m down the slope\n", x0 - start);
    int steps = (int)(seconds / m->dt + 0.5), half = steps / 2;
    double v_half = 0;
    for (int i = 0; i < steps; i++) {
        pt_step(m, d);
        if (i + 1 == half) v_half = along(d, a, b, &d->body_vel[3 * b]);
    }
    double v_end = along(d, a, b, &d->body_vel[3 * b]);
    *slide = along(d, a, b, NULL) - x0;
    *accel = (v_end - v_half) / ((steps - half) * m->dt);
    *contacts = pt_contact_count(m, d);
    CHECK_EQ_INT(d->warnings, 0);
    pt_data_free(d);
    pt_model_free(m);
}

static void sticks_below_friction_angle(void)
{
    double limit = atan(MU) / PT_DEG; /* 26.57 degrees */
    const double angles[] = {10, 20, limit - 2};
    for (int i = 0; i < 3; i++) {
        double slide, accel;
        int nc;
        run(angles[i], 2.0, &slide, &accel, &nc);
        printf("  incline %.2f deg (friction angle %.2f): slide %.3g m in 2 s, acceleration %.3g m/s^2, %d points\n",
               angles[i], limit, slide, accel, nc);
        CHECK_EQ_INT(nc, 4);
        /* Sticking: no creep beyond a micrometre over two seconds. */
        CHECK_MSG(fabs(slide) < 1e-6, "slid %g m at %g deg", slide, angles[i]);
    }
}

static void slides_above_friction_angle(void)
{
    double limit = atan(MU) / PT_DEG;
    const double angles[] = {limit + 2, 35, 45};
    for (int i = 0; i < 3; i++) {
        double a = angles[i] * PT_DEG, slide, accel;
        int nc;
        run(angles[i], 0.6, &slide, &accel, &nc);
        double want = G * (sin(a) - MU * cos(a));
        printf("  incline %.2f deg: acceleration %.4f m/s^2, analytic %.4f\n", angles[i], accel, want);
        CHECK_REL(accel, want, 0.02);
        CHECK(slide > 0);
    }
}

CHECK_MAIN("contact_incline", CASE(sticks_below_friction_angle), CASE(slides_above_friction_angle))
