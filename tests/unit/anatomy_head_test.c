/* Fetal head and trunk: diameters measured on the mesh by ray casts against the requested ones,
 * closed outward convex surfaces, mass properties of the mesh against the analytic ellipsoid,
 * the foramen magnum behind the centre (so an axial push flexes), and range errors. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "anatomy_mesh.h"
#include "check.h"
#include "partus/anatomy.h"
#include "partus/error.h"
#include "partus/partus.h"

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

static void presets_file(void)
{
    char path[1024], err[256] = "";
    const char *root = getenv("PARTUS_ROOT");
    snprintf(path, sizeof path, "%s/assets/anatomy/fetus-presets.json", root ? root : ".");
    pt_head_params h, hd;
    pt_head_params_default(&hd);
    CHECK_EQ_INT(pt_head_params_load(path, "term", &h, err, sizeof err), 0);
    CHECK_MSG(!err[0], "%s", err);
    CHECK_NEAR(h.bpd_m, hd.bpd_m, 1e-12);
    CHECK_NEAR(h.of_m, hd.of_m, 1e-12);
    CHECK_NEAR(h.sob_m, hd.sob_m, 1e-12);
    CHECK_NEAR(h.mv_m, hd.mv_m, 1e-12);
    CHECK_NEAR(h.mass_kg, hd.mass_kg, 1e-12);
    CHECK_NEAR(h.fm_posterior_m, hd.fm_posterior_m, 1e-12);
    CHECK_EQ_INT(pt_head_params_load(path, "thesis_8.8", &h, err, sizeof err), 0);
    CHECK_NEAR(h.bpd_m, 0.088, 1e-12);
    CHECK_NEAR(h.of_m, hd.of_m, 0);
    CHECK_EQ_INT(pt_head_params_load(path, "luck_05P", &h, err, sizeof err), 0);
    CHECK_NEAR(h.mass_kg, 0.665, 1e-12); /* thesis Table 3.10 */
    pt_trunk_params t, td;
    pt_trunk_params_default(&td);
    CHECK_EQ_INT(pt_trunk_params_load(path, "term", &t, err, sizeof err), 0);
    CHECK_NEAR(t.bisacromial_m, td.bisacromial_m, 1e-12);
    CHECK_NEAR(t.chest_depth_m, td.chest_depth_m, 1e-12);
    CHECK_NEAR(t.length_m, td.length_m, 1e-12);
    CHECK_NEAR(t.shoulder_drop_m, td.shoulder_drop_m, 1e-12);
    CHECK_NEAR(t.mass_kg, td.mass_kg, 1e-12);
    CHECK_EQ_INT(t.variant, td.variant);
    CHECK_EQ_INT(pt_trunk_params_load(path, "thesis_half", &t, err, sizeof err), 0);
    CHECK_EQ_INT(t.variant, PTT_TRUNK_HALF);
    CHECK_NEAR(t.bisacromial_m, 0.12, 1e-12);
    CHECK_EQ_INT(pt_trunk_params_load(path, "luck_nm02", &t, err, sizeof err), 0);
    CHECK_NEAR(t.mass_kg, 2.085, 1e-12);
    /* Every preset builds. */
    const char *heads[] = {"term", "thesis_8.8", "ismail_9.07", "ismail_9.55", "luck_05P"};
    for (int i = 0; i < 5; i++) {
        pt_trimesh m;
        CHECK_EQ_INT(pt_head_params_load(path, heads[i], &h, err, sizeof err), 0);
        CHECK_EQ_INT(pt_anatomy_head(&h, &m, NULL, err, sizeof err), 0);
        ptu_trimesh_free(&m);
    }
    CHECK_EQ_INT(pt_head_params_load(path, "giant", &h, err, sizeof err), PT_ENOENT);
    CHECK_MSG(strstr(err, "head.giant") != NULL, "%s", err);
    CHECK_EQ_INT(pt_trunk_params_load("/nonexistent.json", "term", &t, err, sizeof err), PT_EINVAL);
}

static void presets_bad_fields(void)
{
    char path[] = "/tmp/partus-fetus-XXXXXX";
    int fd = mkstemp(path);
    CHECK(fd >= 0);
    const char text[] = "{\"head\": {\"a\": {\"bpd\": 9}, \"b\": {\"bpd_cm\": \"9\"}},"
                        " \"trunk\": {\"c\": {\"variant\": \"third\"}}}";
    CHECK(write(fd, text, sizeof text - 1) == (ssize_t)(sizeof text - 1));
    close(fd);
    pt_head_params h;
    pt_head_params_default(&h);
    pt_head_params keep = h;
    pt_trunk_params t;
    char err[256] = "";
    CHECK_EQ_INT(pt_head_params_load(path, "a", &h, err, sizeof err), PT_EINVAL);
    CHECK_MSG(strstr(err, "unknown field \"bpd\"") != NULL, "%s", err);
    CHECK_EQ_INT(pt_head_params_load(path, "b", &h, err, sizeof err), PT_EINVAL);
    CHECK_MSG(strstr(err, "b.bpd_cm is not a number") != NULL, "%s", err);
    CHECK_NEAR(h.bpd_m, keep.bpd_m, 0); /* left as it was */
    CHECK_EQ_INT(pt_trunk_params_load(path, "c", &t, err, sizeof err), PT_EINVAL);
    CHECK_MSG(strstr(err, "variant") != NULL, "%s", err);
    unlink(path);
}


/* The head as a scenario body shape: the placed ellipsoid of pt_head_ellipsoid has the same four
 * diameters as the head mesh, measured as chords of the analytic ellipsoid, and a bad diameter
 * is refused by its JSON path. */
static double ellipsoid_chord(const double semi[3], pt_quat q, pt_vec3 n)
{
    pt_vec3 l = ptu_q_unrotate(q, n);
    double s = l.x * l.x / (semi[0] * semi[0]) + l.y * l.y / (semi[1] * semi[1]) + l.z * l.z / (semi[2] * semi[2]);
    return 2 / sqrt(s);
}

static void head_as_body_shape(void)
{
    const char *json = "{\"bodies\": [{\"name\": \"head\", \"mass_kg\": 1.5, \"shape\": {\"type\": \"head\", \"bpd_m\": 0.09}}]}";
    char err[1024];
    pt_spec *s = pt_spec_parse(json, strlen(json), err, sizeof err);
    CHECK_MSG(s != NULL, "%s", err);
    pt_model *m = s ? pt_compile(s, err, sizeof err) : NULL;
    CHECK_MSG(m != NULL, "%s", err);
    if (!m) return;
    pt_quat q = ptu_q_load(&m->body_shape_quat[0]);
    const double *semi = &m->body_size[0];
    CHECK_EQ_INT(m->body_shape[0], PT_SHAPE_ELLIPSOID);
    double e = PT_HEAD_SOB_ELEV_DEG * PT_DEG, f = PT_HEAD_MV_ELEV_DEG * PT_DEG;
    CHECK_NEAR(ellipsoid_chord(semi, q, ptu_v3(1, 0, 0)), 0.09, 1e-12);
    CHECK_NEAR(ellipsoid_chord(semi, q, ptu_v3(0, 0, 1)), 0.115, 1e-12);
    CHECK_NEAR(ellipsoid_chord(semi, q, ptu_v3(0, sin(e), cos(e))), 0.095, 1e-12);
    CHECK_NEAR(ellipsoid_chord(semi, q, ptu_v3(0, sin(f), cos(f))), 0.135, 1e-12);
    /* moments about the head axes from the turned ellipsoid: I_yy + I_zz unchanged by the turn */
    const double *I = &m->body_inertia[0];
    double a = semi[0], b = semi[1], c = semi[2];
    CHECK_NEAR(I[1] + I[2], 0.2 * 1.5 * ((a * a + c * c) + (a * a + b * b)), 1e-12);
    pt_model_free(m);
    pt_spec_free(s);
    const char *bad = "{\"bodies\": [{\"name\": \"head\", \"mass_kg\": 1.5, \"shape\": {\"type\": \"head\", \"sob_m\": 0.2, \"size_m\": [1, 1, 1]}}]}";
    CHECK(pt_spec_parse(bad, strlen(bad), err, sizeof err) == NULL);
    CHECK_MSG(strstr(err, "bodies[0].shape.sob_m") != NULL, "%s", err);
    CHECK_MSG(strstr(err, "bodies[0].shape.size_m: unknown field") != NULL, "%s", err);
}

CHECK_MAIN("anatomy_head", CASE(head_diameters), CASE(head_mass_properties), CASE(head_closed_convex), CASE(head_errors),
           CASE(trunk_shapes), CASE(trunk_mass_properties), CASE(trunk_errors), CASE(presets_file),
           CASE(presets_bad_fields), CASE(head_as_body_shape))
