/* The procedural pelvis: for the four Caldwell-Moloy presets and a Visible-Human-like request,
 * closed outward bones within the triangle budget, the pelvimetry measured on the meshes within
 * 2 mm (1 degree) of the request, the same diameters again by a second method (ray casts between
 * the bone surfaces), the frame convention, bones that do not interpenetrate but meet at the
 * joints, the presets file against the embedded presets, and bad input rejected. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "anatomy_mesh.h"
#include "bvh.h"
#include "check.h"
#include "partus/anatomy.h"
#include "partus/error.h"

static void check_requested(const pt_pelvis *p, const pt_pelvimetry *q)
{
    const double tol = 0.002;
    CHECK_NEAR(p->measured.conjugate_m, q->conjugate_m, tol);
    CHECK_NEAR(p->measured.inlet_transverse_m, q->inlet_transverse_m, tol);
    CHECK_NEAR(p->measured.interspinous_m, q->interspinous_m, tol);
    CHECK_NEAR(p->measured.intertuberous_m, q->intertuberous_m, tol);
    CHECK_NEAR(p->measured.outlet_ap_m, q->outlet_ap_m, tol);
    CHECK_NEAR(p->measured.sacral_depth_m, q->sacral_depth_m, tol);
    CHECK_NEAR(p->measured.subpubic_angle_rad / PT_DEG, q->subpubic_angle_rad / PT_DEG, 1.0);
}

static double ray(const pt_trimesh *m, pt_vec3 o, pt_vec3 d)
{
    double t = NAN;
    anat_ray_first(m, o, d, &t);
    return t;
}

/* Second method: distances between the bone surfaces along the landmark lines. */
static void check_by_rays(const pt_pelvis *p)
{
    const pt_pelvis_landmarks *l = &p->lm;
    pt_vec3 mid = ptu_v3_scale(ptu_v3_add(l->spine_l, l->spine_r), 0.5);
    double is = ray(p->bone[PTT_HIP_LEFT], mid, ptu_v3(1, 0, 0)) + ray(p->bone[PTT_HIP_RIGHT], mid, ptu_v3(-1, 0, 0));
    CHECK_NEAR(is, p->measured.interspinous_m, 0.002);
    /* Conjugate: from the promontory along +z onto the back of the left pubis, 8 mm off the midline. */
    pt_vec3 o = ptu_v3_add(l->promontory, ptu_v3(0.008, 0, 0));
    CHECK_NEAR(ray(p->bone[PTT_HIP_LEFT], o, ptu_v3(0, 0, 1)), p->measured.conjugate_m, 0.003);
    /* Inlet transverse on its own line, cast from the midline. */
    pt_vec3 c = ptu_v3(0, -PT_INLET_TRANSVERSE_BELOW_M, l->promontory.z + PT_INLET_TRANSVERSE_FRACTION * (l->symph_top.z - l->promontory.z));
    double it = ray(p->bone[PTT_HIP_LEFT], c, ptu_v3(1, 0, 0)) + ray(p->bone[PTT_HIP_RIGHT], c, ptu_v3(-1, 0, 0));
    CHECK_NEAR(it, p->measured.inlet_transverse_m, 0.002);
}

static void check_frame(const pt_pelvis *p)
{
    const pt_pelvis_landmarks *l = &p->lm;
    CHECK_NEAR(l->promontory.x, 0, 1e-9);
    CHECK_NEAR(l->promontory.y, 0, 1e-9);
    CHECK_NEAR(l->symph_top.x, 0, 1e-9);
    CHECK_NEAR(l->symph_top.y, 0, 1e-9);
    CHECK(l->symph_top.z > 0.04 && l->promontory.z < -0.04);
    CHECK(l->spine_l.x > 0.03 && l->spine_r.x < -0.03);
    CHECK_NEAR(l->spine_l.x, -l->spine_r.x, 0.002); /* a symmetric pelvis, centred */
    CHECK(l->spine_l.y < -0.03 && l->tuber_l.y < -0.03 && l->coccyx_tip.y < -0.03);
    CHECK(l->inlet_transverse_l.x > 0 && l->inlet_transverse_r.x < 0);
    /* Built standing with the inlet at 60 degrees; the landmarks' plane differs by a few. */
    CHECK_NEAR(p->extra.inlet_angle_rad / PT_DEG, 60.0, 5.0);
    CHECK(p->sacroiliac.origin.z < l->promontory.z && p->sacroiliac.x_axis.x > 0.99);
    CHECK(ptu_v3_norm(ptu_v3_sub(p->sacrococcygeal.origin, l->coccyx_tip)) > 0.02);
}

/* Vertices of a inside b (by the pseudonormal sign of the closest point) and the gap between them. */
static void contact(const pt_trimesh *a, const pt_trimesh *b, int *inside, double *gap)
{
    pt_bvh t;
    CHECK_EQ_INT(ptu_bvh_build(&t, b, NULL, 0), 0);
    *inside = 0;
    *gap = INFINITY;
    for (int i = 0; i < a->nvert; i++) {
        pt_closest c;
        if (ptu_bvh_closest(&t, b, a->vert + 3 * i, 0.05, &c) < 0) continue;
        pt_vec3 d = ptu_v3_sub(ptu_v3_load(a->vert + 3 * i), ptu_v3_load(c.point));
        if (ptu_v3_dot(d, ptu_v3_load(c.normal)) < 0) (*inside)++;
        if (c.dist < *gap) *gap = c.dist;
    }
    ptu_bvh_free(&t);
}

/* No folds on the surfaces that face the inlet axis (those the fetus can reach): just off each
 * such vertex along its pseudonormal lies outside, just behind it inside. */
static int folded_vertices(const pt_trimesh *m)
{
    pt_bvh t;
    CHECK_EQ_INT(ptu_bvh_build(&t, m, NULL, 0), 0);
    int bad = 0;
    for (int i = 0; i < m->nvert; i++) {
        pt_vec3 v = ptu_v3_load(m->vert + 3 * i), n = ptu_v3_load(m->vert_normal + 3 * i);
        if (n.x * v.x + n.z * v.z >= 0) continue;
        for (int s = -1; s <= 1; s += 2) {
            double q[3];
            ptu_v3_store(q, ptu_v3_madd(v, n, s * 0.0003));
            pt_closest c;
            if (ptu_bvh_closest(&t, m, q, 0.01, &c) < 0) continue;
            double side = ptu_v3_dot(ptu_v3_sub(ptu_v3_load(q), ptu_v3_load(c.point)), ptu_v3_load(c.normal));
            if (side * s < 0) {
                bad++;
                break;
            }
        }
    }
    ptu_bvh_free(&t);
    return bad;
}

static void check_bones(const pt_pelvis *p)
{
    int total = 0;
    /* Known defect: where the hip's ring turns from the sciatic notch up into the sacroiliac
     * joint a handful of vertices (out of ~3,300) fold over; none elsewhere. */
    for (int b = 0; b < PTT_PELVIS_NBONE; b++) {
        int bad = folded_vertices(p->bone[b]);
        CHECK_MSG(bad <= (b <= PTT_HIP_RIGHT ? 8 : 0), "bone %d: %d vertices on a fold", b, bad);
    }
    for (int b = 0; b < PTT_PELVIS_NBONE; b++) {
        int nb, nn;
        anat_edge_defects(p->bone[b], &nb, &nn);
        CHECK_EQ_INT(nb, 0);
        CHECK_EQ_INT(nn, 0);
        CHECK(anat_volume(p->bone[b]) > 0);
        total += p->bone[b]->ntri;
    }
    CHECK_MSG(total >= 10000 && total <= 20000, "%d triangles", total);
    /* Separate bodies: no bone inside another; joints a couple of millimetres apart. */
    int pairs[][2] = {{PTT_SACRUM, PTT_HIP_LEFT}, {PTT_SACRUM, PTT_HIP_RIGHT}, {PTT_COCCYX, PTT_SACRUM},
                      {PTT_HIP_LEFT, PTT_HIP_RIGHT}, {PTT_HIP_LEFT, PTT_SACRUM}};
    double want_gap[] = {0.005, 0.005, 0.004, 0.006, 0.005};
    for (int k = 0; k < 5; k++) {
        int inside;
        double gap;
        contact(p->bone[pairs[k][0]], p->bone[pairs[k][1]], &inside, &gap);
        CHECK_MSG(inside == 0, "%d vertices of bone %d inside bone %d", inside, pairs[k][0], pairs[k][1]);
        CHECK_MSG(gap > 0.0005 && gap < want_gap[k], "bones %d-%d: gap %.2f mm", pairs[k][0], pairs[k][1], 1000 * gap);
    }
}

static void presets_build(void)
{
    for (int ty = 0; ty < PTT_PELVIS_NTYPE; ty++) {
        pt_pelvimetry q;
        CHECK_EQ_INT(pt_pelvimetry_preset(ty, &q), 0);
        pt_pelvis p;
        char err[256] = "";
        CHECK_EQ_INT(pt_anatomy_pelvis_procedural(&q, &p, err, sizeof err), 0);
        CHECK_MSG(!err[0], "%s: %s", pt_pelvis_type_name(ty), err);
        if (!p.bone[0]) continue;
        printf("%s: conjugate %.2f cm, inlet transverse %.2f, interspinous %.2f, intertuberous %.2f, outlet AP %.2f, "
               "sacral depth %.2f, subpubic %.1f deg, bi-iliac %.1f cm, %d triangles\n",
               pt_pelvis_type_name(ty), 100 * p.measured.conjugate_m, 100 * p.measured.inlet_transverse_m,
               100 * p.measured.interspinous_m, 100 * p.measured.intertuberous_m, 100 * p.measured.outlet_ap_m,
               100 * p.measured.sacral_depth_m, p.measured.subpubic_angle_rad / PT_DEG, 100 * p.extra.bi_iliac_m,
               p.bone[0]->ntri + p.bone[1]->ntri + p.bone[2]->ntri + p.bone[3]->ntri);
        check_requested(&p, &q);
        check_by_rays(&p);
        check_frame(&p);
        check_bones(&p);
        pt_anatomy_pelvis_free(&p);
    }
}

/* The Visible Human Female's measures (its pelvimetry file) as a request. */
static void custom_request(void)
{
    pt_pelvimetry q = {0.119, 0.151, 0.116, 0.109, 0.110, 0.016, 89 * PT_DEG};
    pt_pelvis p;
    char err[256] = "";
    CHECK_EQ_INT(pt_anatomy_pelvis_procedural(&q, &p, err, sizeof err), 0);
    CHECK_MSG(!err[0], "%s", err);
    if (!p.bone[0]) return;
    check_requested(&p, &q);
    check_by_rays(&p);
    check_bones(&p);
    pt_anatomy_pelvis_free(&p);
}

static void presets_file(void)
{
    char path[1024];
    const char *root = getenv("PARTUS_ROOT");
    snprintf(path, sizeof path, "%s/assets/anatomy/pelvimetry-presets.json", root ? root : ".");
    for (int ty = 0; ty < PTT_PELVIS_NTYPE; ty++) {
        pt_pelvimetry a, b;
        char err[256] = "";
        pt_pelvimetry_preset(ty, &a);
        CHECK_EQ_INT(pt_pelvimetry_preset_load(path, pt_pelvis_type_name(ty), &b, err, sizeof err), 0);
        CHECK_MSG(!err[0], "%s", err);
        CHECK_EQ_INT(pt_pelvis_type_from_name(pt_pelvis_type_name(ty)), ty);
        CHECK(memcmp(&a, &b, sizeof a) == 0);
    }
    pt_pelvimetry b;
    char err[256] = "";
    CHECK_EQ_INT(pt_pelvimetry_preset_load(path, "rachitic", &b, err, sizeof err), PT_ENOENT);
    CHECK_MSG(strstr(err, "presets.rachitic") != NULL, "%s", err);
    CHECK_EQ_INT(pt_pelvimetry_preset_load("/nonexistent.json", "gynecoid", &b, err, sizeof err), PT_EINVAL);
    CHECK_EQ_INT(pt_pelvis_type_from_name("rachitic"), PT_ENOENT);
    CHECK_EQ_INT(pt_pelvimetry_preset(PTT_PELVIS_NTYPE, &b), PT_EINVAL);
}

static void bad_requests(void)
{
    pt_pelvimetry q;
    pt_pelvimetry_preset(PTT_GYNECOID, &q);
    pt_pelvis p;
    char err[256] = "";
    pt_pelvimetry r = q;
    r.conjugate_m = 0.3;
    CHECK_EQ_INT(pt_anatomy_pelvis_procedural(&r, &p, err, sizeof err), PT_ERANGE);
    CHECK_MSG(strstr(err, "conjugate_m") != NULL, "%s", err);
    CHECK(p.bone[0] == NULL);
    r = q;
    r.subpubic_angle_rad = NAN;
    CHECK_EQ_INT(pt_anatomy_pelvis_procedural(&r, &p, err, sizeof err), PT_ERANGE);
    CHECK_MSG(strstr(err, "subpubic_angle_rad") != NULL, "%s", err);
    r = q;
    r.interspinous_m = 0.13;
    CHECK_EQ_INT(pt_anatomy_pelvis_procedural(&r, &p, err, sizeof err), PT_ERANGE);
    CHECK_MSG(strstr(err, "interspinous") != NULL, "%s", err);
    CHECK(p.bone[0] == NULL);
}

CHECK_MAIN("anatomy_pelvis", CASE(presets_build), CASE(custom_request), CASE(presets_file), CASE(bad_requests))
