/* AABB tree: box queries and closest points equal brute force over every triangle; the signed
 * distance from the pseudonormals matches a sphere's analytic one. */
#include <stdlib.h>
#include <string.h>

#include "bvh.h"
#include "check.h"

static double urand(unsigned *s, double lo, double hi)
{
    *s = *s * 1664525u + 1013904223u;
    return lo + (hi - lo) * ((*s >> 8) / 16777216.0);
}

static int tri_box_overlap(const pt_trimesh *m, int t, const double lo[3], const double hi[3])
{
    for (int k = 0; k < 3; k++) {
        double a = m->vert[3 * m->tri[3 * t] + k], b = m->vert[3 * m->tri[3 * t + 1] + k],
               c = m->vert[3 * m->tri[3 * t + 2] + k];
        if (fmax(a, fmax(b, c)) < lo[k] || fmin(a, fmin(b, c)) > hi[k]) return 0;
    }
    return 1;
}

static int cmp_int(const void *a, const void *b) { return *(const int *)a - *(const int *)b; }

static void query_matches_brute_force(void)
{
    pt_trimesh m;
    pt_bvh b;
    char err[256];
    CHECK_EQ_INT(ptu_trimesh_funnel(&m, 0.07, 0.05, 0.1, 0.01, 96, 40), 0);
    CHECK_EQ_INT(ptu_bvh_build(&b, &m, err, sizeof err), 0);
    CHECK(b.nnode <= 2 * m.ntri);
    int *got = malloc((size_t)m.ntri * sizeof(int)), *want = malloc((size_t)m.ntri * sizeof(int));
    unsigned seed = 7;
    for (int trial = 0; trial < 200; trial++) {
        double lo[3], hi[3];
        for (int k = 0; k < 3; k++) {
            double c = urand(&seed, -0.09, 0.09), h = urand(&seed, 0.0, 0.03);
            lo[k] = c - h;
            hi[k] = c + h;
        }
        int n = ptu_bvh_query(&b, &m, lo, hi, got, m.ntri), nw = 0;
        for (int t = 0; t < m.ntri; t++)
            if (tri_box_overlap(&m, t, lo, hi)) want[nw++] = t;
        CHECK_EQ_INT(n, nw);
        qsort(got, (size_t)n, sizeof(int), cmp_int);
        CHECK(n != nw || memcmp(got, want, (size_t)n * sizeof(int)) == 0);
        /* With a bounding sphere as well: those of the box that also come within its radius. */
        double ctr[3] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])}, rad = 0.6 * (hi[0] - lo[0]);
        int nb = ptu_bvh_query_bounded(&b, &m, lo, hi, ctr, rad, got, m.ntri), nwb = 0;
        for (int i = 0; i < nw; i++) {
            int f;
            const int *v = m.tri + 3 * want[i];
            pt_vec3 q = ptu_closest_on_triangle(ptu_v3_load(ctr), ptu_v3_load(m.vert + 3 * v[0]),
                                                ptu_v3_load(m.vert + 3 * v[1]), ptu_v3_load(m.vert + 3 * v[2]), &f);
            nwb += ptu_v3_norm(ptu_v3_sub(q, ptu_v3_load(ctr))) <= rad;
        }
        CHECK_EQ_INT(nb, nwb);
        /* A short buffer still reports the full count and fills what fits. */
        int few[3];
        CHECK_EQ_INT(ptu_bvh_query(&b, &m, lo, hi, few, 3), nw);
    }
    free(got);
    free(want);
    ptu_bvh_free(&b);
    ptu_trimesh_free(&m);
}

static void closest_matches_brute_force(void)
{
    pt_trimesh m;
    pt_bvh b;
    CHECK_EQ_INT(ptu_trimesh_ellipsoid(&m, 0.05, 0.07, 0.06, 40, 20), 0);
    CHECK_EQ_INT(ptu_bvh_build(&b, &m, NULL, 0), 0);
    unsigned seed = 11;
    for (int trial = 0; trial < 300; trial++) {
        double p[3] = {urand(&seed, -0.1, 0.1), urand(&seed, -0.1, 0.1), urand(&seed, -0.1, 0.1)};
        pt_closest c;
        int t = ptu_bvh_closest(&b, &m, p, 1.0, &c);
        double best = INFINITY;
        for (int i = 0; i < m.ntri; i++) {
            int f;
            const int *v = m.tri + 3 * i;
            pt_vec3 q = ptu_closest_on_triangle(ptu_v3_load(p), ptu_v3_load(m.vert + 3 * v[0]),
                                                ptu_v3_load(m.vert + 3 * v[1]), ptu_v3_load(m.vert + 3 * v[2]), &f);
            best = fmin(best, ptu_v3_norm(ptu_v3_sub(q, ptu_v3_load(p))));
        }
        CHECK(t >= 0);
        CHECK_NEAR(c.dist, best, 1e-15);
    }
    /* Nothing within a radius that is too small. */
    double far[3] = {1, 1, 1};
    pt_closest c;
    CHECK_EQ_INT(ptu_bvh_closest(&b, &m, far, 0.5, &c), -1);
    ptu_bvh_free(&b);
    ptu_trimesh_free(&m);
}

/* Sign from the pseudonormal of the closest feature: inside points of a sphere mesh come out
 * inside, and |distance| is the radial distance to within the tessellation's sag. */
static void signed_distance_of_sphere(void)
{
    pt_trimesh m;
    pt_bvh b;
    double r = 0.05;
    CHECK_EQ_INT(ptu_trimesh_ellipsoid(&m, r, r, r, 64, 32), 0);
    CHECK_EQ_INT(ptu_bvh_build(&b, &m, NULL, 0), 0);
    double sag = r * (1 - cos(PT_PI / 32)); /* largest gap between the sphere and its polygon */
    unsigned seed = 3;
    int wrong = 0;
    for (int trial = 0; trial < 2000; trial++) {
        pt_vec3 d = ptu_v3_normalize(ptu_v3(urand(&seed, -1, 1), urand(&seed, -1, 1), urand(&seed, -1, 1)));
        double rho = urand(&seed, 0.2 * r, 1.8 * r);
        if (fabs(rho - r) < 2 * sag) continue;
        double p[3];
        ptu_v3_store(p, ptu_v3_scale(d, rho));
        pt_closest c;
        ptu_bvh_closest(&b, &m, p, 1.0, &c);
        double side = ptu_v3_dot(ptu_v3_sub(ptu_v3_load(p), ptu_v3_load(c.point)), ptu_v3_load(c.normal));
        double sd = side < 0 ? -c.dist : c.dist;
        if ((sd < 0) != (rho < r)) wrong++;
        CHECK_NEAR(sd, rho - r, sag);
    }
    CHECK_EQ_INT(wrong, 0);
    ptu_bvh_free(&b);
    ptu_trimesh_free(&m);
}

static void features_of_triangle(void)
{
    pt_vec3 a = {0, 0, 0}, bb = {1, 0, 0}, c = {0, 1, 0};
    int f;
    pt_vec3 q = ptu_closest_on_triangle(ptu_v3(0.2, 0.2, 1), a, bb, c, &f);
    CHECK_EQ_INT(f, PT_FEATURE_FACE);
    CHECK_NEAR(q.z, 0, 1e-15);
    q = ptu_closest_on_triangle(ptu_v3(0.5, -1, 0), a, bb, c, &f);
    CHECK_EQ_INT(f, PT_FEATURE_EDGE0);
    CHECK_NEAR(q.x, 0.5, 1e-15);
    q = ptu_closest_on_triangle(ptu_v3(1, 1, 0), a, bb, c, &f);
    CHECK_EQ_INT(f, PT_FEATURE_EDGE0 + 1);
    CHECK_NEAR(q.x, 0.5, 1e-15);
    q = ptu_closest_on_triangle(ptu_v3(-1, 0.5, 0), a, bb, c, &f);
    CHECK_EQ_INT(f, PT_FEATURE_EDGE0 + 2);
    q = ptu_closest_on_triangle(ptu_v3(2, -1, 0), a, bb, c, &f);
    CHECK_EQ_INT(f, PT_FEATURE_VERT0 + 1);
    q = ptu_closest_on_triangle(ptu_v3(-1, 2, 0), a, bb, c, &f);
    CHECK_EQ_INT(f, PT_FEATURE_VERT0 + 2);
    q = ptu_closest_on_triangle(ptu_v3(-1, -1, 0), a, bb, c, &f);
    CHECK_EQ_INT(f, PT_FEATURE_VERT0);
}

/* A degenerate input (every centroid in one place) still builds a valid, complete tree. */
static void coincident_centroids(void)
{
    enum { N = 50 };
    double v[3 * 3 * N];
    int t[3 * N];
    for (int i = 0; i < N; i++) {
        double s = 0.01 * (i + 1);
        double tri[9] = {-s, -s, 0, 2 * s, -s, 0, -s, 2 * s, 0};
        memcpy(v + 9 * i, tri, sizeof tri);
        for (int k = 0; k < 3; k++) t[3 * i + k] = 3 * i + k;
    }
    pt_trimesh m;
    pt_bvh b;
    CHECK_EQ_INT(ptu_trimesh_init(&m, v, 3 * N, t, N, 0.1, NULL, 0), 0);
    CHECK_EQ_INT(ptu_bvh_build(&b, &m, NULL, 0), 0);
    double lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
    int out[N];
    CHECK_EQ_INT(ptu_bvh_query(&b, &m, lo, hi, out, N), N);
    ptu_bvh_free(&b);
    ptu_trimesh_free(&m);
}

CHECK_MAIN("bvh", CASE(query_matches_brute_force), CASE(closest_matches_brute_force), CASE(signed_distance_of_sphere),
           CASE(features_of_triangle), CASE(coincident_centroids))
