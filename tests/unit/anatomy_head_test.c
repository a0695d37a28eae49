/* Fetal head and trunk: diameters measured on the mesh by ray casts against the requested ones,
 * closed outward convex surfaces, mass properties of the mesh against the analytic ellipsoid,
 * the foramen magnum behind the centre (so an axial push flexes), and range errors. */
#include <math.h>
#include <string.h>

#include "anatomy_mesh.h"
#include "check.h"
#include "partus/anatomy.h"
#include "partus/error.h"

/* Length of the chord of the mesh through c along unit n, by two ray casts from c. */
static double chord(const pt_trimesh *m, pt_vec3 c, pt_vec3 n)
{
    double t1 = -1, t2 = -1;
    anat_ray_first(m, c, n, &t1);
    anat_ray_first(m, c, ptu_v3_neg(n), &t2);
    return t1 + t2;
}

static pt_vec3 sag(double deg) { return ptu_v3(0, sin(deg * PT_DEG), cos(deg * PT_DEG)); }

static void check_closed_convex(const pt_trimesh *m, double tol)
{
    int nb, nn;
    anat_edge_defects(m, &nb, &nn);
    CHECK_EQ_INT(nb, 0);
    CHECK_EQ_INT(nn, 0);
    CHECK(anat_volume(m) > 0);
    CHECK_MSG(anat_convexity_excess(m) <= tol, "not convex: a vertex lies %.3g m outside a face", anat_convexity_excess(m));
}

static void head_diameters(void)
{
    pt_head_params p;
    pt_head_params_default(&p);
    p.nseg = 128;
    p.nring = 64;
    pt_trimesh m;
    pt_head_info in;
    char err[256] = "";
    CHECK_EQ_INT(pt_anatomy_head(&p, &m, &in, err, sizeof err), 0);
    CHECK_MSG(!err[0], "%s", err);
    /* The tessellation's chords lie inside the ellipsoid by at most ~r (1 - cos(pi/nseg)). */
    double tol = 0.0012;
    CHECK_NEAR(chord(&m, in.centre, ptu_v3(1, 0, 0)), 0.094, tol);
    CHECK_NEAR(chord(&m, in.centre, ptu_v3(0, 0, 1)), 0.115, tol);
    CHECK_NEAR(chord(&m, in.centre, sag(PT_HEAD_SOB_ELEV_DEG)), 0.095, tol);
    CHECK_NEAR(chord(&m, in.centre, sag(PT_HEAD_MV_ELEV_DEG)), 0.135, tol);
    /* Landmarks: face ahead (+z), occiput behind, vertex the highest vertex, chin below the face. */
    CHECK(in.face.z > in.centre.z && in.occiput.z < in.centre.z);
    CHECK(in.chin.y < in.centre.y && in.chin.z > in.centre.z);
    double ymax = -1;
    for (int i = 0; i < m.nvert; i++) ymax = fmax(ymax, m.vert[3 * i + 1]);
    CHECK_NEAR(in.vertex.y, ymax, 0.001);
    CHECK(in.vertex.y > 0.08 && in.vertex.y < 0.13);
    /* Foramen magnum at the origin, on the surface, behind and below the centre of mass:
     * a push along +y there has a moment about x that turns the face down (flexion, -x moment). */
    double t;
    CHECK_EQ_INT(anat_ray_first(&m, in.centre, ptu_v3_normalize(ptu_v3_neg(in.centre)), &t), 0);
    CHECK_NEAR(t, ptu_v3_norm(in.centre), 0.002);
    CHECK(in.centre.z > 0.01 && in.centre.y > 0.02);
    pt_vec3 moment = ptu_v3_cross(ptu_v3_neg(in.centre), ptu_v3(0, 1, 0)); /* r from CoM to FM, x F */
    CHECK(moment.x > 0); /* +x rotation takes +z (face) towards -y (chin to chest) */
    ptu_trimesh_free(&m);
}

static void head_mass_properties(void)
{
    pt_head_params p;
    pt_head_params_default(&p);
    p.nseg = 160;
    p.nring = 80;
    pt_trimesh m;
    pt_head_info in;
    CHECK_EQ_INT(pt_anatomy_head(&p, &m, &in, NULL, 0), 0);
    double vol, I[9];
    pt_vec3 c;
    anat_mass_properties(&m, &vol, &c, I);
    CHECK_REL(vol, in.volume_m3, 0.003);
    CHECK_NEAR(c.y, in.centre.y, 1e-5);
    CHECK_NEAR(c.z, in.centre.z, 1e-5);
    for (int i = 0; i < 9; i++) CHECK_NEAR(I[i] * p.mass_kg / vol, in.inertia[i], 0.005 * in.inertia[0]);
    ptu_trimesh_free(&m);
}

static void head_closed_convex(void)
{
    pt_head_params p;
    pt_head_params_default(&p);
    pt_trimesh m;
    CHECK_EQ_INT(pt_anatomy_head(&p, &m, NULL, NULL, 0), 0);
    check_closed_convex(&m, 1e-9);
    ptu_trimesh_free(&m);
    p.bpd_m = 0.088; /* the thesis's smallest head (4.7.3) */
    CHECK_EQ_INT(pt_anatomy_head(&p, &m, NULL, NULL, 0), 0);
    check_closed_convex(&m, 1e-9);
    ptu_trimesh_free(&m);
}

static void head_errors(void)
{
    pt_head_params p;
    pt_head_params_default(&p);
    pt_trimesh m;
    memset(&m, 0, sizeof m);
    char err[256] = "";
    p.bpd_m = 0.5;
    CHECK_EQ_INT(pt_anatomy_head(&p, &m, NULL, err, sizeof err), PT_ERANGE);
    CHECK_MSG(strstr(err, "bpd_m") != NULL, "%s", err);
    pt_head_params_default(&p);
    p.of_m = 0.08; /* a short OF with a long SOB and MV: no ellipsoid has all three chords */
    p.sob_m = 0.11;
    p.mv_m = 0.14;
    CHECK_EQ_INT(pt_anatomy_head(&p, &m, NULL, err, sizeof err), PT_EINVAL);
    CHECK_MSG(strstr(err, "no ellipsoid") != NULL, "%s", err);
    pt_head_params_default(&p);
    p.mass_kg = NAN;
    CHECK_EQ_INT(pt_anatomy_head(&p, &m, NULL, err, sizeof err), PT_ERANGE);
    CHECK(m.vert == NULL && m.ntri == 0);
}

static void trunk_shapes(void)
{
    pt_trunk_params p;
    pt_trunk_params_default(&p);
    pt_trimesh m;
    pt_trunk_info in;
    char err[256] = "";
    double widths[] = {0.07, 0.11, 0.12, 0.124}; /* the thesis's shoulders (4.4) and the term mean */
    for (int k = 0; k < 4; k++) {
        p.bisacromial_m = widths[k];
        p.variant = PTT_TRUNK_WHOLE;
        CHECK_EQ_INT(pt_anatomy_trunk(&p, &m, &in, err, sizeof err), 0);
        check_closed_convex(&m, 1e-9);
        double lo[3], hi[3];
        ptu_trimesh_bounds(&m, lo, hi);
        CHECK_NEAR(hi[0] - lo[0], widths[k], 1e-9);
        CHECK_NEAR(hi[1], 0, 1e-12);
        CHECK_NEAR(lo[1], -0.22, 1e-12);
        CHECK_NEAR(in.shoulder_l.x - in.shoulder_r.x, widths[k], 1e-12);
        double whole = in.volume_m3;
        ptu_trimesh_free(&m);
        p.variant = PTT_TRUNK_HALF;
        CHECK_EQ_INT(pt_anatomy_trunk(&p, &m, &in, err, sizeof err), 0);
        check_closed_convex(&m, 1e-9);
        ptu_trimesh_bounds(&m, lo, hi);
        CHECK_NEAR(lo[1], -0.11, 1e-12);
        CHECK(in.volume_m3 < whole && in.volume_m3 > 0.5 * whole);
        CHECK(in.centre_of_mass.y < 0 && in.centre_of_mass.y > -0.11);
        ptu_trimesh_free(&m);
    }
}

static void trunk_mass_properties(void)
{
    /* Whole trunk: two half-ellipsoids; volume 2/3 pi a c (b_up + b_down). */
    pt_trunk_params p;
    pt_trunk_params_default(&p);
    p.nseg = 192;
    p.nring = 128;
    pt_trimesh m;
    pt_trunk_info in;
    CHECK_EQ_INT(pt_anatomy_trunk(&p, &m, &in, NULL, 0), 0);
    double v = 2.0 / 3.0 * PT_PI * 0.062 * 0.0475 * 0.22;
    CHECK_REL(in.volume_m3, v, 0.002);
    /* Centroid: each half-ellipsoid's centroid is 3/8 of its semi-axis from the shoulder plane. */
    double yc = -0.03 + (0.03 * 0.375 * 0.03 - 0.19 * 0.375 * 0.19) / 0.22;
    CHECK_NEAR(in.centre_of_mass.y, yc, 2e-4);
    CHECK_NEAR(in.mass_kg, 2.5, 0);
    ptu_trimesh_free(&m);
}

static void trunk_errors(void)
{
    pt_trunk_params p;
    pt_trunk_params_default(&p);
    pt_trimesh m;
    memset(&m, 0, sizeof m);
    char err[256] = "";
    p.variant = 7;
    CHECK_EQ_INT(pt_anatomy_trunk(&p, &m, NULL, err, sizeof err), PT_EINVAL);
    CHECK_MSG(strstr(err, "variant") != NULL, "%s", err);
    pt_trunk_params_default(&p);
    p.bisacromial_m = -0.1;
    CHECK_EQ_INT(pt_anatomy_trunk(&p, &m, NULL, err, sizeof err), PT_ERANGE);
    CHECK_MSG(strstr(err, "bisacromial_m") != NULL, "%s", err);
    CHECK(m.vert == NULL);
}

CHECK_MAIN("anatomy_head", CASE(head_diameters), CASE(head_mass_properties), CASE(head_closed_convex), CASE(head_errors),
           CASE(trunk_shapes), CASE(trunk_mass_properties), CASE(trunk_errors))
