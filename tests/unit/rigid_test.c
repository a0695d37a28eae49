/* Rigid bodies: implicit damping, gravity, forces at points, a spring-damper, against
 * analytic solutions. */
#include "scene.h"

#include <math.h>
#include <stdio.h>

static pt_model *free_body(double dt, const char *extra)
{
    char json[2048];
    snprintf(json, sizeof json,
             "{\"time_step_s\": %.17g, \"bodies\": [{\"name\": \"head\", \"mass_kg\": 1.5,"
             " \"inertia_kg_m2\": [0.0012, 0.0010, 0.0014] %s}]}",
             dt, extra);
    return scene_compile(json);
}

static void thesis_damping_is_stable_at_1_and_10_ms(void)
{
    /* head 1.5 kg with 9650 N s/m and 3 N m s/deg (thesis Table 4.5): explicit Euler is
       unstable here for dt > 2 m/c = 0.31 ms. Implicit damping decays monotonically and the
       total drift equals the exact m v0 / c (and I w0 / c for the rotation). */
    const double dts[] = {1e-3, 1e-2};
    for (int k = 0; k < 2; k++) {
        pt_model *m = free_body(dts[k], ", \"linear_damping_ns_per_m\": 9650, \"rotational_damping_nms_per_deg\": 3,"
                                        " \"velocity_m_per_s\": [1, 0, 0], \"angular_velocity_deg_per_s\": [0, 5729.578, 0]");
        if (!m) return;
        pt_data *d = pt_data_create(m);
        double prev_v = 1.0, prev_w = d->body_angvel[1];
        int monotone = 1;
        for (int i = 0; i < 2000; i++) {
            pt_step(m, d);
            if (!(d->body_vel[0] >= 0 && d->body_vel[0] <= prev_v)) monotone = 0;
            if (!(d->body_angvel[1] >= 0 && d->body_angvel[1] <= prev_w)) monotone = 0;
            prev_v = d->body_vel[0];
            prev_w = d->body_angvel[1];
        }
        CHECK_MSG(monotone, "dt %g: velocity did not decay monotonically", dts[k]);
        CHECK_REL(d->body_pos[0], 1.5 * 1.0 / 9650.0, 1e-6);
        double c_rot = 3.0 * 180.0 / PT_PI;
        pt_vec3 r = ptu_q_log(ptu_q_load(d->body_quat));
        CHECK_REL(r.y, 0.0010 * (5729.578 * PT_DEG) / c_rot, 1e-5);
        CHECK_EQ_INT(d->warnings, 0);
        pt_data_free(d);
        pt_model_free(m);
    }
}

static void free_fall_matches_the_discrete_solution(void)
{
    char json[] = "{\"time_step_s\": 0.001, \"gravity\": true, \"bodies\": [{\"name\": \"b\", \"mass_kg\": 2,"
                  " \"shape\": {\"type\": \"sphere\", \"size_m\": [0.05, 0, 0]}}]}";
    pt_model *m = scene_compile(json);
    if (!m) return;
    pt_data *d = pt_data_create(m);
    scene_run(m, d, 1.0);
    /* semi-implicit Euler: y_n = -g h^2 n (n + 1) / 2; within g h t / 2 of -g t^2 / 2 */
    double n = 1000, h = 1e-3;
    CHECK_NEAR(d->body_pos[1], -9.81 * h * h * n * (n + 1) / 2, 1e-12);
    CHECK_NEAR(d->body_pos[1], -9.81 * 0.5, 9.81 * h * 1.0 / 2 + 1e-12);
    CHECK_NEAR(d->body_vel[1], -9.81, 1e-9);
    /* the sphere's inertia comes from its shape: 2/5 m r^2 */
    CHECK_NEAR(m->body_inertia[0], 0.4 * 2 * 0.05 * 0.05, 1e-15);
    pt_data_free(d);
    pt_model_free(m);
}

static void force_at_a_point_gives_r_cross_f(void)
{
    pt_model *m = free_body(1e-3, "");
    if (!m) return;
    pt_data *d = pt_data_create(m);
    const double point[3] = {0, 0.1, 0}, force[3] = {2, 0, 0};
    CHECK_EQ_INT(pt_apply_force(m, d, 0, point, force, 1e-3), 0);
    pt_step(m, d);
    /* one step: dv = h F / m; dw = h I^-1 (r x F) = h (0, 0, -0.2) / Izz */
    CHECK_NEAR(d->body_vel[0], 1e-3 * 2 / 1.5, 1e-15);
    CHECK_NEAR(d->body_angvel[2], 1e-3 * -0.2 / 0.0014, 1e-12);
    CHECK_NEAR(d->body_angvel[0], 0, 1e-15);
    /* the force lasted one step: the body now moves freely */
    double w = d->body_angvel[2];
    pt_step(m, d);
    CHECK_NEAR(d->body_angvel[2], w, 1e-12);
    const double bad[3] = {NAN, 0, 0};
    CHECK_EQ_INT(pt_apply_force(m, d, 0, point, bad, 1), PT_ERANGE);
    CHECK_EQ_INT(pt_apply_force(m, d, 5, point, force, 1), PT_ENOENT);
    CHECK_EQ_INT(pt_apply_force(m, d, 0, point, force, -1), PT_ERANGE);
    for (int i = 0; i < PT_MAX_APPLIED; i++) CHECK_EQ_INT(pt_apply_force(m, d, 0, point, force, 1), 0);
    CHECK_EQ_INT(pt_apply_force(m, d, 0, point, force, 1), PT_EFULL);
    pt_data_free(d);
    pt_model_free(m);
}

static void bushing_spring_damper_matches_the_analytic_response(void)
{
    /* The head hangs on a neck along y (k = 3600 N/m, c = 30 N s/m, m = 1.5 kg), released
       2 mm from rest: x(t) = x0 e^(-z w t) (cos wd t + z / sqrt(1 - z^2) sin wd t). */
    const char *json =
        "{\"time_step_s\": 0.00002, \"bodies\": ["
        "{\"name\": \"trunk\", \"mass_kg\": 2.5, \"fixed\": true, \"inertia_kg_m2\": [1, 1, 1]},"
        "{\"name\": \"head\", \"mass_kg\": 1.5, \"inertia_kg_m2\": [0.0012, 0.001, 0.0014], \"position_m\": [0, 0.038, 0]}],"
        "\"neck\": {\"model\": \"NM03\", \"length_m\": 0.036, \"k_compression_n_per_m\": 3600, \"k_tension_n_per_m\": 3600,"
        " \"k_shear_n_per_m\": 3600, \"c_linear_ns_per_m\": 30}}";
    pt_model *m = scene_compile(json);
    if (!m) return;
    pt_data *d = pt_data_create(m);
    double k = 3600, c = 30, mass = 1.5, x0 = 0.002;
    double w = sqrt(k / mass), z = c / (2 * sqrt(k * mass)), wd = w * sqrt(1 - z * z);
    double worst = 0;
    for (int i = 1; i <= 10000; i++) {
        pt_step(m, d);
        if (i % 500) continue;
        double t = d->time;
        double exact = x0 * exp(-z * w * t) * (cos(wd * t) + z / sqrt(1 - z * z) * sin(wd * t));
        double err = fabs((d->body_pos[3 + 1] - 0.036) - exact);
        if (err > worst) worst = err;
    }
    printf("    spring-damper: worst deviation %.3g m over 0.2 s (x0 = 2 mm)\n", worst);
    CHECK_NEAR(worst, 0, 0.01 * x0);
    pt_data_free(d);
    pt_model_free(m);
}

static void stiff_limit_is_stable_at_10_ms(void)
{
    /* A range limit 1000 x stiffer than the spring, at dt = 10 ms with the thesis damping:
       the linearly implicit step keeps it stable and reaches the static angle. */
    const char *json =
        "{\"time_step_s\": 0.01, \"bodies\": ["
        "{\"name\": \"trunk\", \"mass_kg\": 2.5, \"fixed\": true, \"inertia_kg_m2\": [1, 1, 1]},"
        "{\"name\": \"head\", \"mass_kg\": 1.5, \"linear_damping_ns_per_m\": 9650, \"rotational_damping_nms_per_deg\": 3,"
        " \"inertia_kg_m2\": [0.0012, 0.001, 0.0014], \"position_m\": [0, 0.036, 0]}],"
        "\"neck\": {\"preset\": \"NM03-table-4.5\", \"max_lateral_deg\": 1},"
        "\"loads\": [{\"body\": \"head\", \"frame\": \"neck\", \"torque_nm\": [0, 0, 12]}]}";
    pt_model *m = scene_compile(json);
    if (!m) return;
    pt_data *d = pt_data_create(m);
    scene_run(m, d, 60);
    pt_metrics_t x;
    pt_metrics(m, d, &x);
    /* 2 N m/deg up to 1 degree (2 N m), then 2000 N m/deg: 1 + 10 / 2000 degrees */
    CHECK_NEAR(x.neck_lateral / PT_DEG, 1.0 + 10.0 / 2000.0, 1e-4);
    CHECK_EQ_INT(d->warnings, 0);
    pt_data_free(d);
    pt_model_free(m);
}

CHECK_MAIN("rigid", CASE(thesis_damping_is_stable_at_1_and_10_ms), CASE(free_fall_matches_the_discrete_solution),
           CASE(force_at_a_point_gives_r_cross_f), CASE(bushing_spring_damper_matches_the_analytic_response),
           CASE(stiff_limit_is_stable_at_10_ms))
