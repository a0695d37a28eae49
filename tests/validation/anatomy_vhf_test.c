/* The Visible Human Female pelvis, loaded from the anatomy directory (skipped, with a note, when
 * no mirror is configured): the pelvimetry measured on its meshes against the independent values
 * of the mirror's pelvimetry_VH_F.json (within 0.5 cm), its landmarks in the pelvis frame (inlet
 * normal +y, symphysis at +z, left spine at +x), closed outward bones, the same measures from
 * the release GLB alone and from the 12k-triangle parts, the decimated pelvis from the GLB alone
 * (decimated by the engine), and errors for a missing directory. */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "anatomy_mesh.h"
#include "check.h"
#include "release_dir.h"
#include "partus/anatomy.h"
#include "partus/error.h"

static const char *mirror(char *buf, size_t n)
{
    const char *dir = pt_anatomy_dir(getenv("PARTUS_ROOT"), buf, n);
    char p[1200];
    snprintf(p, sizeof p, "%s/pelvimetry_VH_F.json", dir ? dir : "");
    if (!dir || access(p, R_OK) != 0) {
        printf("note: no Visible Human Female mirror (PARTUS_ANATOMY_DIR), skipped\n");
        return NULL;
    }
    return dir;
}

static double ref_cm(json_t *j, const char *key)
{
    json_t *v = json_object_get(j, key);
    CHECK_MSG(json_is_number(v), "reference lacks %s", key);
    return json_number_value(v);
}

static void check_against_reference(const pt_pelvis *p, json_t *ref)
{
    const double tol = 0.5;
    CHECK_NEAR(100 * p->measured.conjugate_m, ref_cm(ref, "obstetric_conjugate_cm"), tol);
    CHECK_NEAR(100 * p->extra.true_conjugate_m, ref_cm(ref, "true_conjugate_cm"), tol);
    CHECK_NEAR(100 * p->extra.diagonal_conjugate_m, ref_cm(ref, "diagonal_conjugate_bony_cm"), tol);
    CHECK_NEAR(100 * p->measured.inlet_transverse_m, ref_cm(ref, "inlet_transverse_cm"), tol);
    CHECK_NEAR(100 * p->measured.interspinous_m, ref_cm(ref, "interspinous_cm"), tol);
    CHECK_NEAR(100 * p->measured.intertuberous_m, ref_cm(ref, "intertuberous_cm"), tol);
    CHECK_NEAR(100 * p->measured.outlet_ap_m, ref_cm(ref, "outlet_AP_to_coccyx_tip_cm"), tol);
    CHECK_NEAR(100 * p->extra.outlet_ap_sacrococcygeal_m, ref_cm(ref, "outlet_AP_to_sacrococcygeal_cm"), tol);
    CHECK_NEAR(100 * p->extra.bi_iliac_m, ref_cm(ref, "bi_iliac_breadth_cm"), tol);
    CHECK_NEAR(p->extra.inlet_angle_rad / PT_DEG, ref_cm(ref, "inlet_plane_angle_to_horizontal_deg"), 2.0);
}

/* Landmarks in the pelvis frame: the conjugate on the z axis through the origin, the spines
 * below the inlet with the left one at +x, the coccyx below and behind. */
static void check_frame(const pt_pelvis *p)
{
    const pt_pelvis_landmarks *l = &p->lm;
    CHECK_NEAR(l->promontory.x, 0, 1e-9);
    CHECK_NEAR(l->promontory.y, 0, 1e-9);
    CHECK(l->promontory.z < -0.04);
    CHECK_NEAR(l->symph_top.y, 0, 1e-9);
    CHECK_NEAR(l->symph_top.z, -l->promontory.z, 1e-9);
    CHECK(l->spine_l.x > 0.03 && l->spine_r.x < -0.03);
    CHECK_NEAR(l->spine_l.z, l->spine_r.z, 0.01);
    CHECK_NEAR(l->spine_l.y - l->spine_r.y, 0, 1e-9); /* x is along the spines */
    CHECK(l->spine_l.y < -0.03);
    CHECK(l->coccyx_tip.y < l->spine_l.y && l->sacrococcygeal.z < 0);
    CHECK(p->sacroiliac.origin.z < l->promontory.z + 0.02 && fabs(p->sacroiliac.x_axis.x) > 0.9);
    CHECK(p->sacrococcygeal.x_axis.x > 0.99);
    /* The joint frames' quaternions turn +x into their hinge axes. */
    const pt_joint_frame *jf[2] = {&p->sacroiliac, &p->sacrococcygeal};
    for (int k = 0; k < 2; k++) {
        pt_vec3 ax = ptu_q_rotate(jf[k]->orientation, ptu_v3(1, 0, 0));
        CHECK_NEAR(ptu_v3_norm(ptu_v3_sub(ax, jf[k]->x_axis)), 0, 1e-9);
    }
    /* y runs along the bone towards the joint: up the sacrum; from the coccyx tip to its joint. */
    CHECK(ptu_q_rotate(p->sacroiliac.orientation, ptu_v3(0, 1, 0)).y > 0.5);
    pt_vec3 cy = ptu_q_rotate(p->sacrococcygeal.orientation, ptu_v3(0, 1, 0));
    pt_vec3 along = ptu_v3_normalize(ptu_v3_sub(l->sacrococcygeal, l->coccyx_tip));
    CHECK(ptu_v3_dot(cy, along) > 0.99);
    for (int b = 0; b < PTT_PELVIS_NBONE; b++) {
        int nb, nn;
        anat_edge_defects(p->bone[b], &nb, &nn);
        CHECK_EQ_INT(nb, 0);
        CHECK_EQ_INT(nn, 0);
        CHECK(anat_volume(p->bone[b]) > 0);
    }
}

static void vhf_pelvimetry(void)
{
    char buf[1024], path[1200];
    const char *dir = mirror(buf, sizeof buf);
    if (!dir) return;
    snprintf(path, sizeof path, "%s/pelvimetry_VH_F.json", dir);
    json_t *ref = json_load_file(path, 0, NULL);
    CHECK(ref != NULL);
    for (int dec = 0; dec < 2; dec++) {
        pt_pelvis p;
        char err[256] = "";
        CHECK_EQ_INT(pt_anatomy_pelvis_vhf(dir, dec, &p, err, sizeof err), 0);
        CHECK_MSG(!err[0], "%s", err);
        if (p.bone[0] == NULL) continue;
        printf("VHF%s: conjugate %.2f cm, inlet transverse %.2f, interspinous %.2f, intertuberous %.2f, outlet AP %.2f, "
               "sacral depth %.2f, subpubic angle %.1f deg, triangles %d\n",
               dec ? " 12k" : "", 100 * p.measured.conjugate_m, 100 * p.measured.inlet_transverse_m,
               100 * p.measured.interspinous_m, 100 * p.measured.intertuberous_m, 100 * p.measured.outlet_ap_m,
               100 * p.measured.sacral_depth_m, p.measured.subpubic_angle_rad / PT_DEG,
               p.bone[0]->ntri + p.bone[1]->ntri + p.bone[2]->ntri + p.bone[3]->ntri);
        check_against_reference(&p, ref);
        check_frame(&p);
        if (dec) CHECK_EQ_INT(p.bone[0]->ntri + p.bone[1]->ntri + p.bone[2]->ntri + p.bone[3]->ntri, 12054);
        pt_anatomy_pelvis_free(&p);
    }
    json_decref(ref);
}

/* The release GLB alone (in a directory of its own) gives the same pelvis as the OBJ parts. */
static void vhf_from_glb_alone(void)
{
    char buf[1024], tmpl[] = "/tmp/partus-vhf-XXXXXX";
    const char *dir = mirror(buf, sizeof buf);
    if (!dir || release_dir_make(tmpl, dir) != 0) return;
    pt_pelvis a, b;
    char err[256] = "";
    CHECK_EQ_INT(pt_anatomy_pelvis_vhf(tmpl, 0, &a, err, sizeof err), 0);
    CHECK_MSG(!err[0], "%s", err);
    CHECK_EQ_INT(pt_anatomy_pelvis_vhf(dir, 0, &b, err, sizeof err), 0);
    if (a.bone[0] && b.bone[0]) {
        for (int k = 0; k < PTT_PELVIS_NBONE; k++) CHECK_EQ_INT(a.bone[k]->ntri, b.bone[k]->ntri);
        CHECK_NEAR(a.measured.conjugate_m, b.measured.conjugate_m, 1e-4);
        CHECK_NEAR(a.measured.interspinous_m, b.measured.interspinous_m, 1e-4);
        CHECK_NEAR(a.measured.outlet_ap_m, b.measured.outlet_ap_m, 1e-4);
    }
    pt_anatomy_pelvis_free(&a);
    pt_anatomy_pelvis_free(&b);
    /* Only the GLB: the decimated pelvis is the full one decimated (hip bones and sacrum to the
     * budgets of the 12k parts, the coccyx whole), still closed, its diameters within 3 mm and its
     * landmarks within 6 mm of the full meshes' (the mirror's own 12k parts: 1 and 3 mm). */
    CHECK_EQ_INT(pt_anatomy_pelvis_vhf(tmpl, 1, &a, err, sizeof err), 0);
    CHECK_MSG(!err[0], "%s", err);
    CHECK_EQ_INT(pt_anatomy_pelvis_vhf(dir, 0, &b, err, sizeof err), 0);
    if (a.bone[0] && b.bone[0]) {
        check_frame(&a);
        CHECK_NEAR(a.measured.conjugate_m, b.measured.conjugate_m, 0.003);
        CHECK_NEAR(a.measured.inlet_transverse_m, b.measured.inlet_transverse_m, 0.003);
        CHECK_NEAR(a.measured.interspinous_m, b.measured.interspinous_m, 0.003);
        CHECK_NEAR(a.measured.intertuberous_m, b.measured.intertuberous_m, 0.003);
        CHECK_NEAR(a.measured.outlet_ap_m, b.measured.outlet_ap_m, 0.003);
        const int budget[PTT_PELVIS_NBONE] = {4218, 4008, 3534, 1390};
        for (int k = 0; k < PTT_PELVIS_NBONE; k++)
            CHECK_MSG(a.bone[k]->ntri <= budget[k] && a.bone[k]->ntri >= 0.9 * budget[k], "bone %d: %d triangles", k,
                      a.bone[k]->ntri);
        const pt_pelvis_landmarks *la = &a.lm, *lb = &b.lm;
        const pt_vec3 pairs[][2] = {{la->promontory, lb->promontory},     {la->symph_top, lb->symph_top},
                                    {la->symph_bottom, lb->symph_bottom}, {la->spine_l, lb->spine_l},
                                    {la->spine_r, lb->spine_r},           {la->tuber_l, lb->tuber_l},
                                    {la->tuber_r, lb->tuber_r},           {la->coccyx_tip, lb->coccyx_tip},
                                    {la->sacrococcygeal, lb->sacrococcygeal}};
        double worst = 0;
        for (size_t k = 0; k < sizeof pairs / sizeof pairs[0]; k++)
            worst = fmax(worst, ptu_v3_norm(ptu_v3_sub(pairs[k][0], pairs[k][1])));
        printf("VHF decimated from the GLB: %d, %d, %d, %d triangles; landmarks within %.2f mm of the full meshes'\n",
               a.bone[0]->ntri, a.bone[1]->ntri, a.bone[2]->ntri, a.bone[3]->ntri, 1000 * worst);
        CHECK(worst < 0.006);
    }
    pt_anatomy_pelvis_free(&a);
    pt_anatomy_pelvis_free(&b);
    release_dir_remove(tmpl);
}

static void vhf_missing_directory(void)
{
    pt_pelvis p;
    char err[256] = "";
    CHECK_EQ_INT(pt_anatomy_pelvis_vhf("/nonexistent/anatomy", 0, &p, err, sizeof err), PT_ENOENT);
    CHECK_MSG(strstr(err, "/nonexistent/anatomy") != NULL, "%s", err);
    CHECK(p.bone[0] == NULL);
}

CHECK_MAIN("anatomy_vhf", CASE(vhf_pelvimetry), CASE(vhf_from_glb_alone), CASE(vhf_missing_directory))
