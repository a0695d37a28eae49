/* Contact response against hand-computed values: the normal spring and damper, the stick spring
 * up to the Coulomb limit and slip beyond it, equal and opposite wrenches; manifold ids and
 * friction state that persist while a point persists. */
#include <string.h>

#include "check.h"
#include "contact_force.h"

static const pt_contact_params P = {1e4, 20, 0.5, 5e3, 2};

static pt_manifold one_point(double depth)
{
    pt_manifold mf = {.n = 1};
    mf.pt[0].pos = ptu_v3(0.1, 0, 0.2);
    mf.pt[0].normal = ptu_v3(0, 1, 0);
    mf.pt[0].depth = depth;
    return mf;
}

static void normal_spring_and_damper(void)
{
    pt_manifold mf = one_point(1e-3);
    pt_contact_body a = {ptu_v3(0.1, 0.05, 0.2), ptu_v3(0, -0.1, 0), ptu_v3(0, 0, 0)};
    pt_contact_body g = {ptu_v3(0, 0, 0), ptu_v3(0, 0, 0), ptu_v3(0, 0, 0)};
    pt_wrench wa = {0}, wb = {0};
    pt_vec3 f;
    ptu_contact_forces(&P, &mf, 1e-3, &a, &g, &wa, &wb, &f, NULL);
    CHECK_NEAR(f.y, 1e4 * 1e-3 + 20 * 0.1, 1e-12);
    CHECK_NEAR(wa.force.y, f.y, 0);
    CHECK_NEAR(wb.force.y, -f.y, 0);
    /* Separating fast: the damper would pull; the contact gives no force instead. */
    a.vel = ptu_v3(0, 2, 0);
    memset(&wa, 0, sizeof wa);
    ptu_contact_forces(&P, &mf, 1e-3, &a, &g, &wa, &wb, &f, NULL);
    CHECK_NEAR(f.y, 0, 0);
    CHECK_NEAR(ptu_v3_norm(wa.force), 0, 0);
}

/* Sliding at constant speed: the tangential force grows by k_t v dt per step (plus the damper)
 * until it reaches mu fn, then stays there, opposing the motion. */
static void stick_then_slip(void)
{
    pt_manifold mf = one_point(1e-3);
    double v = 0.01, dt = 1e-3, fn = 1e4 * 1e-3;
    pt_contact_body a = {ptu_v3(0.1, 0.05, 0.2), ptu_v3(v, 0, 0), ptu_v3(0, 0, 0)};
    pt_contact_body g = {ptu_v3(0, 0, 0), ptu_v3(0, 0, 0), ptu_v3(0, 0, 0)};
    for (int step = 1; step <= 400; step++) {
        pt_wrench wa = {0}, wb = {0};
        pt_vec3 f;
        ptu_contact_forces(&P, &mf, dt, &a, &g, &wa, &wb, &f, NULL);
        double stick = 5e3 * v * dt * step + 2 * v;
        double want = stick < 0.5 * fn ? stick : 0.5 * fn;
        CHECK_NEAR(-f.x, want, 1e-9);
        CHECK_NEAR(f.y, fn, 1e-12);
    }
    /* Reversing the motion unloads the spring (held at mu fn / k_t after slipping) by k_t v dt,
     * and the damper turns round, before anything slips the other way. */
    a.vel = ptu_v3(-v, 0, 0);
    pt_wrench wa = {0}, wb = {0};
    pt_vec3 f;
    ptu_contact_forces(&P, &mf, dt, &a, &g, &wa, &wb, &f, NULL);
    CHECK_NEAR(f.x, -0.5 * fn + 5e3 * v * dt + 2 * v, 1e-9);
}

/* Momentum and angular momentum: the two wrenches cancel about any point. */
static void wrenches_balance(void)
{
    pt_manifold mf = {.n = 2};
    mf.pt[0] = (pt_manifold_point){.pos = {0.02, -0.01, 0.03}, .normal = ptu_v3_normalize(ptu_v3(0.1, 1, 0.2)), .depth = 2e-3};
    mf.pt[1] = (pt_manifold_point){.pos = {-0.03, -0.012, 0.01}, .normal = ptu_v3(0, 1, 0), .depth = 1e-3};
    pt_contact_body a = {ptu_v3(0, 0.04, 0), ptu_v3(0.2, -0.1, 0.05), ptu_v3(1, 2, -3)};
    pt_contact_body b = {ptu_v3(0.5, -0.3, 0.1), ptu_v3(-0.05, 0, 0.02), ptu_v3(0.3, 0, 0.1)};
    pt_wrench wa = {0}, wb = {0};
    ptu_contact_forces(&P, &mf, 1e-3, &a, &b, &wa, &wb, NULL, NULL);
    pt_vec3 fsum = ptu_v3_add(wa.force, wb.force);
    CHECK_NEAR(ptu_v3_norm(fsum), 0, 1e-12);
    pt_vec3 La = ptu_v3_add(wa.torque, ptu_v3_cross(a.pos, wa.force));
    pt_vec3 Lb = ptu_v3_add(wb.torque, ptu_v3_cross(b.pos, wb.force));
    CHECK_NEAR(ptu_v3_norm(ptu_v3_add(La, Lb)), 0, 1e-12);
    CHECK(ptu_v3_norm(wa.force) > 0);
}

/* A point short of contact that the approach closes within the step: stiffness for the implicit
 * step and the pull k depth that makes its force k times the end-of-step depth; one that stays
 * clear does nothing. Neither reports a force. */
static void speculative_points(void)
{
    pt_manifold mf = one_point(-1e-3);
    pt_contact_body g = {ptu_v3(0, 0, 0), ptu_v3(0, 0, 0), ptu_v3(0, 0, 0)};
    pt_contact_body a = {ptu_v3(0.1, 0.05, 0.2), ptu_v3(0, -2, 0), ptu_v3(0, 0, 0)};
    pt_wrench wa = {0}, wb = {0};
    pt_vec3 f;
    pt_contact_gain gain;
    ptu_contact_forces(&P, &mf, 1e-3, &a, &g, &wa, &wb, &f, &gain);
    CHECK_NEAR(gain.kn, P.stiffness, 0);
    CHECK_NEAR(gain.cn + gain.kt + gain.ct, 0, 0);
    CHECK_NEAR(wa.force.y, P.stiffness * -1e-3, 1e-12);
    CHECK_NEAR(ptu_v3_norm(f), 0, 0);
    a.vel = ptu_v3(0, -0.5, 0); /* covers 0.5 mm of the 1 mm gap */
    memset(&wa, 0, sizeof wa);
    ptu_contact_forces(&P, &mf, 1e-3, &a, &g, &wa, &wb, &f, &gain);
    CHECK_NEAR(gain.kn, 0, 0);
    CHECK_NEAR(ptu_v3_norm(wa.force), 0, 0);
}

static void params_checked(void)
{
    char err[160];
    CHECK_EQ_INT(ptu_contact_params_check(&P, err, sizeof err), 0);
    pt_contact_params bad = P;
    bad.friction = -0.1;
    CHECK(ptu_contact_params_check(&bad, err, sizeof err) < 0);
    CHECK_MSG(strstr(err, "friction"), "error: %s", err);
    bad = P;
    bad.stiffness = 1.0 / 0.0;
    CHECK(ptu_contact_params_check(&bad, err, sizeof err) < 0);
    CHECK_MSG(strstr(err, "stiffness"), "error: %s", err);
    /* Defaults: the static penetration they were sized for. */
    pt_contact_params d = ptu_contact_params_default(2.0, 9.81, 1e-3, 1, 0.3);
    CHECK_NEAR(2.0 * 9.81 / d.stiffness, 1e-3, 1e-15);
}

static pt_contact_raw raw_at(double x, double z, double depth)
{
    return (pt_contact_raw){ptu_v3(x, 0, z), ptu_v3(0, 1, 0), depth, 0, PT_FEATURE_FACE, depth, 1, ptu_v3(0, 1, 0)};
}

static void ids_persist(void)
{
    const pt_manifold_params mp = {0.01, 0.94};
    pt_contact_raw r[3] = {raw_at(0, 0, 1e-3), raw_at(0.05, 0, 1e-3), raw_at(0.0, 0.05, 1e-3)};
    pt_manifold m0, m1, m2;
    int next = 1;
    pt_vec3 pa = ptu_v3(0.01, 0.02, 0.01);
    ptu_manifold_build(r, 3, &mp, NULL, pa, ptu_q_identity(), &next, &m0);
    CHECK_EQ_INT(m0.n, 3);
    CHECK_EQ_INT(next, 4);
    m0.pt[1].tangent = ptu_v3(1e-4, 0, 0);
    /* Everything moves 2 mm with the body: same ids, same spring stretch. */
    pt_contact_raw s[3];
    for (int i = 0; i < 3; i++) s[i] = r[2 - i], s[i].pos.x += 0.002;
    ptu_manifold_build(s, 3, &mp, &m0, ptu_v3_add(pa, ptu_v3(0.002, 0, 0)), ptu_q_identity(), &next, &m1);
    CHECK_EQ_INT(m1.n, 3);
    CHECK_EQ_INT(next, 4);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (m1.pt[i].id == m0.pt[j].id) {
                CHECK_NEAR(m1.pt[i].pos.x - m0.pt[j].pos.x, 0.002, 1e-15);
                CHECK_NEAR(m1.pt[i].tangent.x, m0.pt[j].tangent.x, 0);
            }
    /* A point that jumps farther than the radius is a new point with a fresh id. */
    s[0].pos.z += 0.03;
    ptu_manifold_build(s, 3, &mp, &m1, ptu_v3_add(pa, ptu_v3(0.002, 0, 0)), ptu_q_identity(), &next, &m2);
    CHECK_EQ_INT(next, 5);
}

/* More clusters than a manifold holds: the deepest is kept, then those farthest from the kept
 * ones, so the outline of the patch survives. */
static void reduction_keeps_the_outline(void)
{
    const pt_manifold_params mp = {0.005, 0.94};
    pt_contact_raw r[25];
    int k = 0;
    for (int i = -2; i <= 2; i++)
        for (int j = -2; j <= 2; j++) r[k++] = raw_at(0.02 * i, 0.015 * j, i == 0 && j == 0 ? 2e-3 : 1e-3);
    pt_manifold mf;
    int next = 0;
    ptu_manifold_build(r, 25, &mp, NULL, ptu_v3(0, 0.05, 0), ptu_q_identity(), &next, &mf);
    CHECK_EQ_INT(mf.n, PT_MANIFOLD_MAX);
    CHECK_NEAR(mf.pt[0].depth, 2e-3, 0);
    int corners = 0;
    for (int i = 0; i < mf.n; i++) corners += fabs(mf.pt[i].pos.x) > 0.039 && fabs(mf.pt[i].pos.z) > 0.029;
    CHECK_EQ_INT(corners, 4);
}

/* A point seeded by the previous step keeps the raw contacts near it even when a deeper contact
 * appears within the merge radius: membership does not jump. */
static void seeds_hold_their_members(void)
{
    const pt_manifold_params mp = {0.01, 0.94};
    pt_contact_raw r[2] = {raw_at(0, 0, 1e-3), raw_at(0.012, 0, 1e-3)};
    pt_manifold m0, m1;
    int next = 0;
    ptu_manifold_build(r, 2, &mp, NULL, ptu_v3(0, 0.05, 0), ptu_q_identity(), &next, &m0);
    CHECK_EQ_INT(m0.n, 2);
    pt_contact_raw s[3] = {raw_at(0, 0, 1e-3), raw_at(0.012, 0, 1e-3), raw_at(0.006, 0, 3e-3)};
    ptu_manifold_build(s, 3, &mp, &m0, ptu_v3(0, 0.05, 0), ptu_q_identity(), &next, &m1);
    CHECK_EQ_INT(m1.n, 2);
    CHECK_EQ_INT(next, 2);
    /* the new deep contact lies 6 mm from both seeds and joins the first (nearest, tie to the first) */
    CHECK_NEAR(m1.pt[0].depth, 3e-3, 0);
    CHECK_NEAR(m1.pt[1].pos.x, 0.012, 1e-15);
}

CHECK_MAIN("contact_force", CASE(normal_spring_and_damper), CASE(stick_then_slip), CASE(wrenches_balance), CASE(speculative_points),
           CASE(params_checked), CASE(ids_persist), CASE(reduction_keeps_the_outline),
           CASE(seeds_hold_their_members))
