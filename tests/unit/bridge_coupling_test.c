/* Workspace mapping and virtual coupling: boxes map onto boxes, power is the same on both
 * sides, and the linear model the device renders equals the coupling force it linearises. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "coupling.h"
#include "script.h"

static ptb_caps touch(void)
{
    ptb_caps c;
    ptb_caps_preset("touch", &c);
    return c;
}

static void device_box_onto_scene_box(void)
{
    ptb_caps c = touch();
    ptb_workspace w;
    char err[128];
    double lo[3] = {-0.1, 0.0, 0.2}, hi[3] = {0.1, 0.3, 0.27};
    CHECK(ptb_workspace_fit(&w, &c, lo, hi, ptu_m3_identity(), err, sizeof err) == 0);
    /* The 160 x 120 x 70 mm corners land on the scene box's corners. */
    double s[3], d[3];
    ptb_workspace_to_scene(&w, c.workspace_min_m, s);
    for (int i = 0; i < 3; i++) CHECK_NEAR(s[i], lo[i], 1e-12);
    ptb_workspace_to_scene(&w, c.workspace_max_m, s);
    for (int i = 0; i < 3; i++) CHECK_NEAR(s[i], hi[i], 1e-12);
    CHECK_NEAR(w.scale[0], 0.2 / 0.16, 1e-12);
    CHECK_NEAR(w.scale[1], 0.3 / 0.12, 1e-12);
    CHECK_NEAR(w.scale[2], 1.0, 1e-12);
    double x[3] = {0.013, -0.021, 0.004};
    ptb_workspace_to_scene(&w, x, s);
    ptb_workspace_to_device(&w, s, d);
    for (int i = 0; i < 3; i++) CHECK_NEAR(d[i], x[i], 1e-15);

    /* Turned a quarter about the vertical: the device's x (160 mm) spans the scene's z. */
    pt_mat3 r = ptu_q_to_m3(ptu_q_axis_angle(ptu_v3(0, 1, 0), M_PI / 2));
    CHECK(ptb_workspace_fit(&w, &c, lo, hi, r, err, sizeof err) == 0);
    CHECK_NEAR(w.scale[0], 0.07 / 0.16, 1e-12);
    CHECK_NEAR(w.scale[2], 0.2 / 0.07, 1e-12);
    ptb_workspace_to_scene(&w, x, s);
    ptb_workspace_to_device(&w, s, d);
    for (int i = 0; i < 3; i++) CHECK_NEAR(d[i], x[i], 1e-15);

    CHECK(ptb_workspace_fit(&w, &c, hi, lo, ptu_m3_identity(), err, sizeof err) < 0 && strstr(err, "empty"));
    CHECK(ptb_workspace_fit(&w, &c, lo, hi, ptu_m3_diag(1, 1, -1), err, sizeof err) < 0 && strstr(err, "reflection"));
    CHECK(ptb_workspace_fit(&w, &c, lo, hi, ptu_m3_diag(2, 1, 1), err, sizeof err) < 0 && strstr(err, "rotation"));
}

static void power_is_the_same_on_both_sides(void)
{
    ptb_caps c = touch();
    ptb_workspace w;
    char err[128];
    double lo[3] = {-0.2, -0.05, 0}, hi[3] = {0.2, 0.05, 0.1};
    pt_mat3 r = ptu_q_to_m3(ptu_q_normalize((pt_quat){0.1, 0.7, -0.2, 0.6}));
    CHECK(ptb_workspace_fit(&w, &c, lo, hi, r, err, sizeof err) == 0);
    double v_dev[3] = {0.3, -0.1, 0.2}, f_scene[3] = {-1.0, 2.0, 0.5}, v_scene[3], f_dev[3];
    ptb_workspace_vel_to_scene(&w, v_dev, v_scene);
    ptb_workspace_force_to_device(&w, f_scene, f_dev);
    double p_dev = f_dev[0] * v_dev[0] + f_dev[1] * v_dev[1] + f_dev[2] * v_dev[2];
    double p_scene = f_scene[0] * v_scene[0] + f_scene[1] * v_scene[1] + f_scene[2] * v_scene[2];
    CHECK_NEAR(p_dev, p_scene, 1e-14);
}

static void model_equals_the_coupling_it_linearises(void)
{
    ptb_caps c = touch();
    ptb_workspace w;
    char err[128];
    double lo[3] = {-0.1, 0.0, -0.05}, hi[3] = {0.1, 0.2, 0.05};
    CHECK(ptb_workspace_fit(&w, &c, lo, hi, ptu_m3_identity(), err, sizeof err) == 0);
    ptb_coupling cp = ptb_coupling_for_device(&w, &c);
    /* Seen from the device the coupling is as stiff as the device allows on its stiffest axis. */
    double smax = fmax(w.scale[0], fmax(w.scale[1], w.scale[2]));
    CHECK_NEAR(cp.k_n_per_m * smax * smax, 400, 1e-9);
    double grasp[3] = {0.01, 0.12, 0.0}, grasp_vel[3] = {0.02, 0, -0.01};
    double x_dev[3] = {0.004, 0.01, -0.002}, v_dev[3] = {0.01, 0.0, 0.03};
    double proxy[3], proxy_vel[3], f_body[3], f_expect[3], minus[3];
    ptb_workspace_to_scene(&w, x_dev, proxy);
    ptb_workspace_vel_to_scene(&w, v_dev, proxy_vel);
    ptb_coupling_force(&cp, proxy, proxy_vel, grasp, grasp_vel, f_body);
    for (int i = 0; i < 3; i++) minus[i] = -f_body[i];
    ptb_workspace_force_to_device(&w, minus, f_expect);
    ptb_model m;
    ptb_coupling_model(&cp, &w, grasp, grasp_vel, &m);
    double ka[3], kx[3], ba[3], bv[3];
    ptb_sym3_mulv(m.k_n_per_m, m.anchor_m, ka);
    ptb_sym3_mulv(m.k_n_per_m, x_dev, kx);
    ptb_sym3_mulv(m.b_ns_per_m, m.anchor_vel_m_s, ba);
    ptb_sym3_mulv(m.b_ns_per_m, v_dev, bv);
    CHECK(sqrt(f_body[0] * f_body[0] + f_body[1] * f_body[1] + f_body[2] * f_body[2]) < cp.max_force_n);
    for (int i = 0; i < 3; i++) CHECK_NEAR(m.force_n[i] + ka[i] - kx[i] + ba[i] - bv[i], f_expect[i], 1e-12);
}

static void coupling_force_bounded(void)
{
    ptb_coupling cp = {.k_n_per_m = 1e4, .b_ns_per_m = 0, .max_force_n = 3.3};
    double f[3];
    ptb_coupling_force(&cp, (double[3]){0.1, 0, 0}, (double[3]){0, 0, 0}, (double[3]){0, 0.1, 0},
                       (double[3]){0, 0, 0}, f);
    CHECK_NEAR(sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]), 3.3, 1e-12);
    CHECK_NEAR(f[0], -f[1], 1e-12);
    CHECK(f[0] > 0);
}

CHECK_MAIN("bridge_coupling", CASE(device_box_onto_scene_box), CASE(power_is_the_same_on_both_sides),
           CASE(model_equals_the_coupling_it_linearises), CASE(coupling_force_bounded))
