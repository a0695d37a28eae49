/* A point's depth inside a convex primitive and the normal at its closest surface point, against
 * points placed at a known depth below a known surface point (moved in along the normal there),
 * against brute force over a dense sampling of the surface, and under mirroring. */
#include <math.h>

#include "check.h"
#include "contact_shape.h"

static const double AX[3] = {0.047, 0.0575, 0.0475}; /* the term head: BPD, SOB and OF halves */

static double uniform(unsigned *seed)
{
    *seed = *seed * 1664525u + 1013904223u;
    return (*seed >> 8) / 16777216.0;
}

/* A surface point of the ellipsoid and its unit outward normal, from a direction. */
static pt_vec3 surface(pt_vec3 d, pt_vec3 *normal)
{
    double k = 1 / sqrt(d.x * d.x / (AX[0] * AX[0]) + d.y * d.y / (AX[1] * AX[1]) + d.z * d.z / (AX[2] * AX[2]));
    pt_vec3 p = ptu_v3_scale(d, k);
    *normal = ptu_v3_normalize(ptu_v3(p.x / (AX[0] * AX[0]), p.y / (AX[1] * AX[1]), p.z / (AX[2] * AX[2])));
    return p;
}

static pt_vec3 random_direction(unsigned *seed)
{
    double u = 2 * uniform(seed) - 1, t = 2 * PT_PI * uniform(seed), r = sqrt(1 - u * u);
    return ptu_v3(r * cos(t), r * sin(t), u);
}

/* Moved in along the normal by less than the smallest radius of curvature (a_min^2 / a_max =
 * 3.8 cm), a surface point stays the closest one: depth and normal are known. */
static void ellipsoid_depth_of_points_below_known_surface_points(void)
{
    pt_convex e = {.type = PTT_CONVEX_ELLIPSOID, .size = {AX[0], AX[1], AX[2]}};
    pt_convex_pose c = {&e, {0.01, -0.02, 0.03}, ptu_q_normalize((pt_quat){0.2, -0.3, 0.1, 0.9}), 0};
    unsigned seed = 7;
    double worst_n = 0, worst_d = 0;
    for (int i = 0; i < 5000; i++) {
        pt_vec3 g, s = surface(random_direction(&seed), &g);
        double depth = 1e-4 + 0.02 * uniform(&seed), d;
        pt_vec3 p = ptu_v3_add(c.pos, ptu_q_rotate(c.quat, ptu_v3_madd(s, g, -depth))), n;
        CHECK_EQ_INT(ptu_convex_depth(&c, p, &n, &d), 1);
        worst_n = fmax(worst_n, ptu_v3_norm(ptu_v3_sub(n, ptu_q_rotate(c.quat, g))));
        worst_d = fmax(worst_d, fabs(d - depth));
    }
    printf("worst normal error %.2g, worst depth error %.2g m\n", worst_n, worst_d);
    CHECK(worst_n < 1e-9);
    CHECK(worst_d < 1e-12);
}

/* Any interior point, the centre's neighbourhood included (where the closest point is far from
 * where a ray from the centre leaves): the depth is the smallest distance to 200k surface points,
 * to within their spacing. */
static void ellipsoid_depth_is_the_smallest_distance_to_the_surface(void)
{
    pt_convex e = {.type = PTT_CONVEX_ELLIPSOID, .size = {AX[0], AX[1], AX[2]}};
    pt_convex_pose c = {&e, {0, 0, 0}, ptu_q_identity(), 0};
    enum { NS = 200000 };
    static pt_vec3 pts[NS];
    unsigned seed = 11;
    for (int i = 0; i < NS; i++) {
        pt_vec3 g;
        pts[i] = surface(random_direction(&seed), &g);
    }
    for (int i = 0; i < 200; i++) {
        pt_vec3 p = ptu_v3(AX[0] * (2 * uniform(&seed) - 1), AX[1] * (2 * uniform(&seed) - 1), AX[2] * (2 * uniform(&seed) - 1));
        if (i < 3) p = ptu_v3(0, 0.001 * i, 0); /* on the smallest axis's plane, near the centre */
        pt_vec3 n;
        double d;
        if (ptu_convex_depth(&c, p, &n, &d) != 1) continue;
        double best = INFINITY;
        for (int k = 0; k < NS; k++) best = fmin(best, ptu_v3_norm(ptu_v3_sub(pts[k], p)));
        CHECK_MSG(d <= best + 1e-12 && d > best - 3e-4, "point %d: depth %g, brute force %g", i, d, best);
        /* the way out leads to the surface */
        pt_vec3 q = ptu_v3_madd(p, n, d);
        CHECK_NEAR(q.x * q.x / (AX[0] * AX[0]) + q.y * q.y / (AX[1] * AX[1]) + q.z * q.z / (AX[2] * AX[2]), 1, 1e-9);
    }
}

/* Mirrored points get mirrored normals and equal depths, to rounding. */
static void mirrored_points_give_mirrored_normals(void)
{
    pt_convex e = {.type = PTT_CONVEX_ELLIPSOID, .size = {AX[0], AX[1], AX[2]}};
    pt_convex_pose c = {&e, {0, 0.01, 0}, ptu_q_axis_angle(ptu_v3(1, 0, 0), 0.7), 0};
    unsigned seed = 3;
    for (int i = 0; i < 2000; i++) {
        pt_vec3 g, s = surface(random_direction(&seed), &g);
        pt_vec3 p = ptu_v3_add(c.pos, ptu_q_rotate(c.quat, ptu_v3_madd(s, g, -0.005 * uniform(&seed) - 1e-4)));
        pt_vec3 pm = ptu_v3(-p.x, p.y, p.z), n, nm;
        double d, dm;
        CHECK_EQ_INT(ptu_convex_depth(&c, p, &n, &d), 1);
        CHECK_EQ_INT(ptu_convex_depth(&c, pm, &nm, &dm), 1);
        CHECK_NEAR(ptu_v3_norm(ptu_v3_sub(nm, ptu_v3(-n.x, n.y, n.z))), 0, 1e-12);
        CHECK_NEAR(dm, d, 1e-15);
    }
}

static void primitives_by_hand(void)
{
    pt_vec3 n;
    double d;
    pt_convex_pose at = {NULL, {0, 0, 0}, ptu_q_identity(), 0};
    pt_convex sphere = {.type = PTT_CONVEX_SPHERE, .size = {0.02}};
    at.shape = &sphere;
    CHECK_EQ_INT(ptu_convex_depth(&at, ptu_v3(0, 0.015, 0), &n, &d), 1);
    CHECK_NEAR(d, 0.005, 1e-15);
    CHECK_NEAR(n.y, 1, 1e-15);
    CHECK_EQ_INT(ptu_convex_depth(&at, ptu_v3(0, 0.021, 0), &n, &d), 0);
    pt_convex box = {.type = PTT_CONVEX_BOX, .size = {0.01, 0.02, 0.03}};
    at.shape = &box;
    CHECK_EQ_INT(ptu_convex_depth(&at, ptu_v3(0.008, 0.0, -0.025), &n, &d), 1);
    CHECK_NEAR(d, 0.002, 1e-15); /* the +x face, 2 mm away; the -z face is 5 mm */
    CHECK_NEAR(n.x, 1, 0);
    pt_convex capsule = {.type = PTT_CONVEX_CAPSULE, .size = {0.01, 0.02}};
    at.shape = &capsule;
    CHECK_EQ_INT(ptu_convex_depth(&at, ptu_v3(0, 0.027, 0.001), &n, &d), 1);
    CHECK_NEAR(d, 0.01 - sqrt(0.007 * 0.007 + 0.001 * 0.001), 1e-15);
    pt_convex cylinder = {.type = PTT_CONVEX_CYLINDER, .size = {0.01, 0.02}};
    at.shape = &cylinder;
    CHECK_EQ_INT(ptu_convex_depth(&at, ptu_v3(0.006, 0.019, 0), &n, &d), 1);
    CHECK_NEAR(d, 0.001, 1e-15); /* the cap, 1 mm away; the side is 4 mm */
    CHECK_NEAR(n.y, 1, 0);
    /* no closed form: a hull, or a shape grown by a margin */
    double pts[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    pt_convex hull = {.type = PTT_CONVEX_HULL, .npoint = 4, .point = pts};
    at.shape = &hull;
    CHECK_EQ_INT(ptu_convex_depth(&at, ptu_v3(0.1, 0.1, 0.1), &n, &d), -1);
    at.shape = &sphere;
    at.margin = 0.001;
    CHECK_EQ_INT(ptu_convex_depth(&at, ptu_v3(0, 0.015, 0), &n, &d), -1);
}

CHECK_MAIN("contact_shape_depth", CASE(ellipsoid_depth_of_points_below_known_surface_points),
           CASE(ellipsoid_depth_is_the_smallest_distance_to_the_surface), CASE(mirrored_points_give_mirrored_normals),
           CASE(primitives_by_hand))
