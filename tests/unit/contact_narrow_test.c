/* Narrow phase and manifold against exact answers: a sphere, box, capsule and ellipsoid on a flat
 * tessellated floor (the depth is the height deficit, the normal the floor's, wherever the body
 * sits over the triangles), and a sphere on a sharp edge of a cube (normal along the bisector). */
#include <string.h>

#include "check.h"
#include "contact_manifold.h"

enum { CAND = 4096, RAW = 512 };
static int cand[CAND];
static pt_contact_raw raw[RAW];

static const pt_manifold_params mparams = {0.01, 0.94};

static int collide(const pt_convex_pose *c, const pt_trimesh *m, const pt_bvh *b, pt_manifold *mf)
{
    int trunc = 0, id = 0;
    int n = ptu_collide_convex_mesh(c, m, b, cand, CAND, raw, RAW, &trunc);
    CHECK_EQ_INT(trunc, 0);
    ptu_manifold_build(raw, n, &mparams, NULL, c->pos, c->quat, &id, mf);
    return n;
}

static void sphere_anywhere_on_floor(void)
{
    pt_trimesh m;
    pt_bvh b;
    CHECK_EQ_INT(ptu_trimesh_grid(&m, 10, 10, 1.0, 1.0), 0);
    CHECK_EQ_INT(ptu_bvh_build(&b, &m, NULL, 0), 0);
    pt_convex s = {.type = PTT_CONVEX_SPHERE, .size = {0.05}};
    double r = 0.05, depth = 1e-3;
    int bad = 0;
    /* Over a cell's interior, its diagonal, its edges and a vertex shared by six triangles. */
    for (int i = 0; i <= 10; i++)
        for (int j = 0; j <= 10; j++) {
            pt_convex_pose c = {&s, ptu_v3(0.1 * i / 10.0, r - depth, 0.1 * j / 10.0), ptu_q_identity(), 0};
            pt_manifold mf;
            collide(&c, &m, &b, &mf);
            if (mf.n != 1) {
                bad++;
                continue;
            }
            CHECK_NEAR(mf.pt[0].depth, depth, 1e-12);
            CHECK_NEAR(mf.pt[0].normal.y, 1.0, 1e-12);
            CHECK_NEAR(mf.pt[0].pos.x, c.pos.x, 1e-12);
            CHECK_NEAR(mf.pt[0].pos.z, c.pos.z, 1e-12);
            CHECK_NEAR(mf.pt[0].pos.y, -0.5 * depth, 1e-12);
        }
    CHECK_EQ_INT(bad, 0);
    /* Above the floor: nothing; centre below the floor (behind the one-sided triangles): nothing. */
    pt_convex_pose up = {&s, ptu_v3(0.03, r + 1e-4, 0.02), ptu_q_identity(), 0};
    CHECK_EQ_INT(ptu_collide_convex_mesh(&up, &m, &b, cand, CAND, raw, RAW, NULL), 0);
    pt_convex_pose below = {&s, ptu_v3(0.03, -0.01, 0.02), ptu_q_identity(), 0};
    CHECK_EQ_INT(ptu_collide_convex_mesh(&below, &m, &b, cand, CAND, raw, RAW, NULL), 0);
    ptu_bvh_free(&b);
    ptu_trimesh_free(&m);
}

/* Area of the convex hull of the manifold's points in the x-z plane (gift wrapping). */
static double hull_area(const pt_manifold *mf)
{
    int start = 0, hull[PT_MANIFOLD_MAX + 1], nh = 0;
    for (int i = 1; i < mf->n; i++)
        if (mf->pt[i].pos.x < mf->pt[start].pos.x) start = i;
    int cur = start;
    do {
        hull[nh++] = cur;
        int next = (cur + 1) % mf->n;
        for (int i = 0; i < mf->n; i++) {
            const pt_vec3 *o = &mf->pt[cur].pos, *a = &mf->pt[next].pos, *b = &mf->pt[i].pos;
            double cr = (a->x - o->x) * (b->z - o->z) - (a->z - o->z) * (b->x - o->x);
            if (cr < 0) next = i;
        }
        cur = next;
    } while (cur != start && nh <= PT_MANIFOLD_MAX);
    double area = 0;
    for (int i = 0; i < nh; i++) {
        const pt_vec3 *p = &mf->pt[hull[i]].pos, *q = &mf->pt[hull[(i + 1) % nh]].pos;
        area += p->x * q->z - q->x * p->z;
    }
    return 0.5 * fabs(area);
}

/* A box rests on its four bottom corners on coarse triangles (corners inside them), and on fine
 * ones on points spread over its footprint (floor vertices inside the box). */
static void box_on_floor_four_corners(void)
{
    double hx = 0.03, hy = 0.02, hz = 0.04, depth = 1e-3;
    pt_convex s = {.type = PTT_CONVEX_BOX, .size = {hx, hy, hz}};
    for (int fine = 0; fine < 2; fine++) {
        pt_trimesh m;
        pt_bvh b;
        CHECK_EQ_INT(fine ? ptu_trimesh_grid(&m, 100, 100, 1.0, 1.0) : ptu_trimesh_grid(&m, 2, 2, 1.0, 1.0), 0);
        CHECK_EQ_INT(ptu_bvh_build(&b, &m, NULL, 0), 0);
        pt_quat yaw = ptu_q_axis_angle(ptu_v3(0, 1, 0), 30 * PT_DEG);
        pt_convex_pose c = {&s, ptu_v3(0.2123, hy - depth, 0.1929), yaw, 0}; /* no floor vertex under it */
        pt_manifold mf;
        collide(&c, &m, &b, &mf);
        if (fine) CHECK_MSG(mf.n >= 4, "%d points", mf.n);
        else CHECK_EQ_INT(mf.n, 4);
        for (int i = 0; i < mf.n; i++) {
            CHECK_NEAR(mf.pt[i].depth, depth, 1e-12);
            CHECK_NEAR(mf.pt[i].normal.y, 1.0, 1e-12);
        }
        double footprint = 4 * hx * hz;
        /* On the fine floor the points are clusters averaged over the 1 cm merge radius, one grid
         * spacing, so they sit up to a spacing inside the corners. */
        if (fine) CHECK_MSG(hull_area(&mf) > 0.5 * footprint, "area %g of %g", hull_area(&mf), footprint);
        else CHECK_NEAR(hull_area(&mf), footprint, 1e-12);
        ptu_bvh_free(&b);
        ptu_trimesh_free(&m);
    }
}

/* A capsule lying flat rests on both end spheres, not on one. */
static void capsule_lying_on_floor(void)
{
    pt_trimesh m;
    pt_bvh b;
    CHECK_EQ_INT(ptu_trimesh_grid(&m, 7, 7, 1.0, 1.0), 0);
    CHECK_EQ_INT(ptu_bvh_build(&b, &m, NULL, 0), 0);
    pt_convex s = {.type = PTT_CONVEX_CAPSULE, .size = {0.02, 0.06}};
    pt_convex_pose c = {&s, ptu_v3(0.01, 0.02 - 5e-4, 0.02), ptu_q_axis_angle(ptu_v3(0, 0, 1), PT_PI / 2), 0};
    pt_manifold mf;
    collide(&c, &m, &b, &mf);
    CHECK_EQ_INT(mf.n, 2);
    double xs = 0;
    for (int i = 0; i < mf.n; i++) {
        CHECK_NEAR(mf.pt[i].depth, 5e-4, 1e-12);
        xs += mf.pt[i].pos.x;
        CHECK_NEAR(fabs(mf.pt[i].pos.x - 0.01), 0.06, 1e-12);
    }
    CHECK_NEAR(xs, 0.02, 1e-12);
    ptu_bvh_free(&b);
    ptu_trimesh_free(&m);
}

static void tilted_ellipsoid_on_floor(void)
{
    pt_trimesh m;
    pt_bvh b;
    CHECK_EQ_INT(ptu_trimesh_grid(&m, 20, 20, 1.0, 1.0), 0);
    CHECK_EQ_INT(ptu_bvh_build(&b, &m, NULL, 0), 0);
    pt_convex s = {.type = PTT_CONVEX_ELLIPSOID, .size = {0.045, 0.065, 0.055}};
    pt_quat q = ptu_q_normalize(ptu_q_mul(ptu_q_axis_angle(ptu_v3(0, 0, 1), 0.4), ptu_q_axis_angle(ptu_v3(1, 0, 0), 0.3)));
    pt_convex_pose c = {&s, ptu_v3(0.013, 0, 0.021), q, 0};
    double lo[3], hi[3];
    ptu_convex_aabb(&c, lo, hi);
    c.pos.y = -lo[1] - 2e-3; /* the lowest point 2 mm below the floor */
    pt_manifold mf;
    collide(&c, &m, &b, &mf);
    CHECK_EQ_INT(mf.n, 1);
    CHECK_NEAR(mf.pt[0].depth, 2e-3, 1e-12);
    pt_vec3 low = ptu_convex_support(&c, ptu_v3(0, -1, 0));
    CHECK_NEAR(mf.pt[0].pos.x, low.x, 1e-12);
    CHECK_NEAR(mf.pt[0].pos.z, low.z, 1e-12);
    ptu_bvh_free(&b);
    ptu_trimesh_free(&m);
}

/* On the sharp edge of a cube the contact takes the edge's normal, from MPR. */
static void sphere_on_sharp_edge(void)
{
    double v[24], a = 0.05;
    for (int i = 0; i < 8; i++) v[3 * i] = i & 1 ? a : -a, v[3 * i + 1] = i & 2 ? a : -a, v[3 * i + 2] = i & 4 ? a : -a;
    int t[36] = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
    pt_trimesh m;
    pt_bvh b;
    CHECK_EQ_INT(ptu_trimesh_init(&m, v, 8, t, 12, PT_TRIMESH_ACTIVE_EDGE_ANGLE, NULL, 0), 0);
    CHECK_EQ_INT(ptu_bvh_build(&b, &m, NULL, 0), 0);
    pt_convex s = {.type = PTT_CONVEX_SPHERE, .size = {0.02}};
    double depth = 1e-3;
    pt_vec3 dir = ptu_v3_normalize(ptu_v3(1, 1, 0));
    pt_convex_pose c = {&s, ptu_v3_madd(ptu_v3(a, a, 0.01), dir, 0.02 - depth), ptu_q_identity(), 0};
    pt_manifold mf;
    collide(&c, &m, &b, &mf);
    CHECK_EQ_INT(mf.n, 1);
    CHECK_NEAR(mf.pt[0].depth, depth, 1e-6);
    CHECK_NEAR(ptu_v3_dot(mf.pt[0].normal, dir), 1.0, 1e-6);
    ptu_bvh_free(&b);
    ptu_trimesh_free(&m);
}

static void hull_support_and_box(void)
{
    /* A hull of an octahedron: support and bounds against the points themselves. */
    double pts[18] = {0.03, 0, 0, -0.03, 0, 0, 0, 0.05, 0, 0, -0.05, 0, 0, 0, 0.02, 0, 0, -0.02};
    pt_convex s = {.type = PTT_CONVEX_HULL, .npoint = 6, .point = pts};
    char err[128];
    CHECK_EQ_INT(ptu_convex_check(&s, err, sizeof err), 0);
    pt_convex_pose c = {&s, ptu_v3(1, 2, 3), ptu_q_axis_angle(ptu_v3(0, 0, 1), PT_PI / 2), 0};
    pt_vec3 p = ptu_convex_support(&c, ptu_v3(1, 0, 0));
    CHECK_NEAR(p.x, 1.05, 1e-12); /* body +y turned onto world +x */
    double lo[3], hi[3];
    ptu_convex_aabb(&c, lo, hi);
    CHECK_NEAR(hi[0] - lo[0], 0.1, 1e-12);
    CHECK_NEAR(hi[1] - lo[1], 0.06, 1e-12);
    CHECK_NEAR(hi[2] - lo[2], 0.04, 1e-12);
    pt_convex bad = {.type = PTT_CONVEX_ELLIPSOID, .size = {0.05, -1, 0.05}};
    CHECK(ptu_convex_check(&bad, err, sizeof err) < 0);
    CHECK_MSG(strstr(err, "size[1]"), "error: %s", err);
    pt_convex few = {.type = PTT_CONVEX_HULL, .npoint = 3, .point = pts};
    CHECK(ptu_convex_check(&few, err, sizeof err) < 0);
}

/* A buffer too small is reported, not overrun. */
static void truncation_reported(void)
{
    pt_trimesh m;
    pt_bvh b;
    CHECK_EQ_INT(ptu_trimesh_grid(&m, 100, 100, 1.0, 1.0), 0);
    CHECK_EQ_INT(ptu_bvh_build(&b, &m, NULL, 0), 0);
    pt_convex s = {.type = PTT_CONVEX_SPHERE, .size = {0.1}};
    pt_convex_pose c = {&s, ptu_v3(0, 0.09, 0), ptu_q_identity(), 0};
    int trunc = 0;
    int n = ptu_collide_convex_mesh(&c, &m, &b, cand, 8, raw, RAW, &trunc);
    CHECK(trunc == 1 && n <= 8);
    n = ptu_collide_convex_mesh(&c, &m, &b, cand, CAND, raw, 5, &trunc);
    CHECK(trunc == 1 && n == 5);
    ptu_bvh_free(&b);
    ptu_trimesh_free(&m);
}

/* Grown by a margin, a body short of the floor yields a contact of negative depth: the gap. */
static void margin_gives_the_gap(void)
{
    pt_trimesh m;
    pt_bvh b;
    CHECK_EQ_INT(ptu_trimesh_grid(&m, 10, 10, 1.0, 1.0), 0);
    CHECK_EQ_INT(ptu_bvh_build(&b, &m, NULL, 0), 0);
    pt_convex s = {.type = PTT_CONVEX_SPHERE, .size = {0.05}};
    pt_convex_pose c = {&s, ptu_v3(0.031, 0.05 + 1e-3, 0.047), ptu_q_identity(), 2e-3};
    pt_manifold mf;
    collide(&c, &m, &b, &mf);
    CHECK_EQ_INT(mf.n, 1);
    CHECK_NEAR(mf.pt[0].depth, -1e-3, 1e-12);
    CHECK_NEAR(mf.pt[0].pos.y, 0.5e-3, 1e-12);
    pt_convex bx = {.type = PTT_CONVEX_BOX, .size = {0.03, 0.02, 0.04}};
    pt_convex_pose cb = {&bx, ptu_v3(0.031, 0.02 + 1e-3, 0.047), ptu_q_identity(), 2e-3};
    collide(&cb, &m, &b, &mf);
    CHECK_EQ_INT(mf.n, 4);
    for (int i = 0; i < mf.n; i++) CHECK_NEAR(mf.pt[i].depth, -1e-3, 1e-12);
    /* Beyond the margin: nothing. */
    c.margin = 0.5e-3;
    CHECK_EQ_INT(ptu_collide_convex_mesh(&c, &m, &b, cand, CAND, raw, RAW, NULL), 0);
    ptu_bvh_free(&b);
    ptu_trimesh_free(&m);
}

CHECK_MAIN("contact_narrow", CASE(sphere_anywhere_on_floor), CASE(box_on_floor_four_corners), CASE(capsule_lying_on_floor),
           CASE(tilted_ellipsoid_on_floor), CASE(sphere_on_sharp_edge), CASE(hull_support_and_box),
           CASE(truncation_reported), CASE(margin_gives_the_gap))
