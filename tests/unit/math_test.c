/* vec3, quaternion, mat3 and swing-twist against hand-computed cases. */
#include "check.h"
#include "partus/math.h"

static void check_v3(pt_vec3 a, pt_vec3 b, double tol)
{
    CHECK_NEAR(a.x, b.x, tol);
    CHECK_NEAR(a.y, b.y, tol);
    CHECK_NEAR(a.z, b.z, tol);
}

static void cross_and_dot(void)
{
    check_v3(ptu_v3_cross(ptu_v3(1, 0, 0), ptu_v3(0, 1, 0)), ptu_v3(0, 0, 1), 0);
    check_v3(ptu_v3_cross(ptu_v3(1, 2, 3), ptu_v3(4, 5, 6)), ptu_v3(-3, 6, -3), 1e-15);
    CHECK_NEAR(ptu_v3_dot(ptu_v3(1, 2, 3), ptu_v3(4, 5, 6)), 32, 0);
    CHECK_NEAR(ptu_v3_norm(ptu_v3(3, 4, 12)), 13, 1e-15);
}

static void rotate_quarter_turns(void)
{
    /* 90 degrees about z takes x to y; about x takes y to z; about y takes z to x. */
    check_v3(ptu_q_rotate(ptu_q_axis_angle(ptu_v3(0, 0, 1), PT_PI / 2), ptu_v3(1, 0, 0)), ptu_v3(0, 1, 0), 1e-15);
    check_v3(ptu_q_rotate(ptu_q_axis_angle(ptu_v3(1, 0, 0), PT_PI / 2), ptu_v3(0, 1, 0)), ptu_v3(0, 0, 1), 1e-15);
    check_v3(ptu_q_rotate(ptu_q_axis_angle(ptu_v3(0, 1, 0), PT_PI / 2), ptu_v3(0, 0, 1)), ptu_v3(1, 0, 0), 1e-15);
    /* 120 degrees about (1,1,1) permutes the axes x -> y -> z. */
    pt_vec3 d = ptu_v3_normalize(ptu_v3(1, 1, 1));
    check_v3(ptu_q_rotate(ptu_q_axis_angle(d, 2 * PT_PI / 3), ptu_v3(1, 0, 0)), ptu_v3(0, 1, 0), 1e-15);
    check_v3(ptu_q_unrotate(ptu_q_axis_angle(d, 2 * PT_PI / 3), ptu_v3(0, 1, 0)), ptu_v3(1, 0, 0), 1e-15);
}

static void product_order(void)
{
    /* mul(a, b) applies b first: 90 about x, then 90 about z takes y -> z -> z. */
    pt_quat a = ptu_q_axis_angle(ptu_v3(0, 0, 1), PT_PI / 2);
    pt_quat b = ptu_q_axis_angle(ptu_v3(1, 0, 0), PT_PI / 2);
    check_v3(ptu_q_rotate(ptu_q_mul(a, b), ptu_v3(0, 1, 0)), ptu_v3(0, 0, 1), 1e-15);
    /* and x -> x -> y */
    check_v3(ptu_q_rotate(ptu_q_mul(a, b), ptu_v3(1, 0, 0)), ptu_v3(0, 1, 0), 1e-15);
}

static void matrix_agrees_with_quaternion(void)
{
    pt_quat q = ptu_q_normalize((pt_quat){0.3, -0.2, 0.5, 0.7});
    pt_mat3 r = ptu_q_to_m3(q);
    pt_vec3 v = ptu_v3(0.4, -1.1, 2.5);
    check_v3(ptu_m3_mulv(r, v), ptu_q_rotate(q, v), 1e-14);
    check_v3(ptu_m3_tmulv(r, v), ptu_q_unrotate(q, v), 1e-14);
    CHECK_NEAR(ptu_m3_det(r), 1.0, 1e-14);
    pt_mat3 inv;
    CHECK(ptu_m3_inverse(r, &inv, 1e-30));
    pt_mat3 rt = ptu_m3_transpose(r);
    for (int i = 0; i < 9; i++) CHECK_NEAR(inv.m[i], rt.m[i], 1e-14);
    CHECK(!ptu_m3_inverse(ptu_m3_diag(1, 0, 1), &inv, 1e-30));
}

static void log_exp_roundtrip(void)
{
    pt_vec3 r = ptu_v3(0.3, -1.2, 0.8);
    check_v3(ptu_q_log(ptu_q_exp(r)), r, 1e-14);
    check_v3(ptu_q_log(ptu_q_identity()), ptu_v3(0, 0, 0), 0);
    /* -q is the same rotation: log picks the angle in [0, pi]. */
    pt_quat q = ptu_q_exp(r);
    check_v3(ptu_q_log((pt_quat){-q.x, -q.y, -q.z, -q.w}), r, 1e-14);
}

static void integrate_constant_spin(void)
{
    /* 1000 steps of 1 ms at 0.5 pi rad/s about y: a quarter turn. */
    pt_quat q = ptu_q_identity();
    for (int i = 0; i < 1000; i++) q = ptu_q_integrate(q, ptu_v3(0, 0.5 * PT_PI, 0), 1e-3);
    check_v3(ptu_q_rotate(q, ptu_v3(0, 0, 1)), ptu_v3(1, 0, 0), 1e-12);
}

static void swing_twist_pure_cases(void)
{
    pt_vec3 y = ptu_v3(0, 1, 0);
    pt_quat s, t;
    /* pure twist of 40 degrees */
    ptu_swing_twist(ptu_q_axis_angle(y, 40 * PT_DEG), y, &s, &t);
    CHECK_NEAR(ptu_twist_angle(t, y), 40 * PT_DEG, 1e-14);
    check_v3(ptu_q_log(s), ptu_v3(0, 0, 0), 1e-14);
    /* pure swing of -30 degrees about x */
    ptu_swing_twist(ptu_q_axis_angle(ptu_v3(1, 0, 0), -30 * PT_DEG), y, &s, &t);
    CHECK_NEAR(ptu_twist_angle(t, y), 0, 1e-14);
    check_v3(ptu_q_log(s), ptu_v3(-30 * PT_DEG, 0, 0), 1e-14);
}

static void swing_twist_after_quarter_turn(void)
{
    /* Turn 90 degrees about the neck axis y, then bend 25 degrees about the turned x axis.
     * Projecting the turned x axis onto the fixed one gives zero here (the axis is lost);
     * the decomposition keeps both angles. */
    pt_vec3 y = ptu_v3(0, 1, 0);
    pt_quat turn = ptu_q_axis_angle(y, PT_PI / 2);
    pt_quat q = ptu_q_mul(turn, ptu_q_axis_angle(ptu_v3(1, 0, 0), 25 * PT_DEG));
    pt_vec3 turned_x = ptu_q_rotate(q, ptu_v3(1, 0, 0));
    CHECK_NEAR(ptu_v3_dot(turned_x, ptu_v3(1, 0, 0)), 0, 1e-15);
    pt_quat s, t;
    ptu_swing_twist(q, y, &s, &t);
    CHECK_NEAR(ptu_twist_angle(t, y), PT_PI / 2, 1e-14);
    check_v3(ptu_q_log(s), ptu_v3(25 * PT_DEG, 0, 0), 1e-14);
    /* Same with a lateral bend of 90 degrees about z after the quarter turn. */
    q = ptu_q_mul(turn, ptu_q_axis_angle(ptu_v3(0, 0, 1), PT_PI / 2));
    ptu_swing_twist(q, y, &s, &t);
    CHECK_NEAR(ptu_twist_angle(t, y), PT_PI / 2, 1e-14);
    check_v3(ptu_q_log(s), ptu_v3(0, 0, PT_PI / 2), 1e-14);
    /* 90 degrees of flexion, then the twist: Euler angles in y-x order would be singular
     * here; the decomposition still returns twist and swing. */
    q = ptu_q_mul(ptu_q_axis_angle(y, -35 * PT_DEG), ptu_q_axis_angle(ptu_v3(1, 0, 0), PT_PI / 2));
    ptu_swing_twist(q, y, &s, &t);
    CHECK_NEAR(ptu_twist_angle(t, y), -35 * PT_DEG, 1e-14);
    check_v3(ptu_q_log(s), ptu_v3(PT_PI / 2, 0, 0), 1e-14);
}

CHECK_MAIN("math",
           CASE(cross_and_dot), CASE(rotate_quarter_turns), CASE(product_order),
           CASE(matrix_agrees_with_quaternion), CASE(log_exp_roundtrip),
           CASE(integrate_constant_spin), CASE(swing_twist_pure_cases),
           CASE(swing_twist_after_quarter_turn))
