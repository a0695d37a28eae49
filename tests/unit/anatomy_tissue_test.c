/* Soft tissue generated around the bony pelvis (procedural gynecoid and android, and the Visible
 * Human Female pelvis when its mirror is configured): valid positively oriented meshes, no node
 * inside or against a bone and attachment nodes close to one (both measured here by closest
 * points on the bone meshes with their own trees), attachments where the anatomy puts them, an
 * open urogenital hiatus of the published resting size measured on the mesh, the thesis's
 * element counts at full resolution, and bad input rejected. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "anatomy_mesh.h"
#include "bvh.h"
#include "check.h"
#include "partus/anatomy_tissue.h"
#include "partus/error.h"

typedef struct {
    pt_bvh bvh[PTT_PELVIS_NBONE];
} trees;

static void trees_init(trees *t, const pt_pelvis *pv)
{
    for (int b = 0; b < PTT_PELVIS_NBONE; b++) CHECK_EQ_INT(ptu_bvh_build(&t->bvh[b], pv->bone[b], NULL, 0), 0);
}

static void trees_free(trees *t)
{
    for (int b = 0; b < PTT_PELVIS_NBONE; b++) ptu_bvh_free(&t->bvh[b]);
}

/* Signed distance to the nearest bone (negative inside), by the pseudonormal of the closest point. */
static double bone_distance(const trees *t, const pt_pelvis *pv, const double *p)
{
    double best = INFINITY;
    for (int b = 0; b < PTT_PELVIS_NBONE; b++) {
        pt_closest c;
        if (ptu_bvh_closest(&t->bvh[b], pv->bone[b], p, 0.2, &c) < 0) continue;
        double side = 0;
        for (int k = 0; k < 3; k++) side += (p[k] - c.point[k]) * c.normal[k];
        if (c.dist < fabs(best)) best = side < 0 ? -c.dist : c.dist;
    }
    return best;
}

static int near_point(const pt_tetmesh *m, const int *fixed, int nfixed, pt_vec3 q, double r)
{
    int n = 0;
    for (int i = 0; i < nfixed; i++) n += ptu_v3_norm(ptu_v3_sub(ptu_v3_load(m->node + 3 * fixed[i]), q)) < r;
    return n;
}

/* The boundary of the tissue as a collision mesh, for rays and closest points. */
static void boundary(const pt_tetmesh *m, pt_trimesh *out, pt_bvh *bvh)
{
    pt_surfmesh s;
    char err[256];
    CHECK_MSG(pt_tetmesh_boundary(m, &s, err, sizeof err) == 0, "%s", err);
    CHECK_EQ_INT(ptu_trimesh_init(out, s.vert, s.nvert, s.tri, s.ntri, PT_TRIMESH_ACTIVE_EDGE_ANGLE, err, sizeof err), 0);
    CHECK_EQ_INT(ptu_bvh_build(bvh, out, NULL, 0), 0);
    pt_surfmesh_free(&s);
}

static double ray(const pt_trimesh *m, pt_vec3 o, pt_vec3 d)
{
    double t = INFINITY;
    anat_ray_first(m, o, d, &t);
    return t;
}

/* The hiatus: a sphere of 1.5 cm radius swept 3 cm either way through its centre along its
 * normal touches no element; the opening measured by rays in its plane from the centre. */
static void check_hiatus(const pt_pelvis *pv, const pt_tetmesh *m, const char *what)
{
    pt_vec3 c, axis, n;
    char err[256];
    CHECK_MSG(pt_anatomy_hiatus(pv, &c, &axis, &n, err, sizeof err) == 0, "%s", err);
    pt_trimesh s;
    pt_bvh bvh;
    boundary(m, &s, &bvh);
    double clear = INFINITY;
    for (int k = -30; k <= 30; k++) {
        double p[3];
        ptu_v3_store(p, ptu_v3_madd(c, n, 0.001 * k));
        pt_closest cl;
        if (ptu_bvh_closest(&bvh, &s, p, 0.1, &cl) >= 0) clear = fmin(clear, cl.dist);
    }
    /* The centre is in the opening, not inside the sheet: a ray from it escapes sideways both
     * ways only through tissue it enters from outside. */
    pt_vec3 ex = ptu_v3(1, 0, 0);
    double back = ray(&s, c, axis), left = ray(&s, c, ex), right = ray(&s, c, ptu_v3_neg(ex));
    pt_vec3 post = ptu_v3_madd(c, axis, back);
    double ap = ptu_v3_norm(ptu_v3_sub(post, pv->lm.symph_bottom)), tr = left + right;
    printf("  %s: hiatus %.1f cm from the lower symphysis to its posterior edge, %.1f cm across; a sphere of %.1f cm"
           " radius passes\n",
           what, 100 * ap, 100 * tr, 100 * clear);
    CHECK_MSG(clear >= 0.015, "%s: only %.1f mm of room in the hiatus", what, 1e3 * clear);
    CHECK_MSG(ap >= 0.05 && ap <= 0.06, "%s: hiatus AP %.2f cm", what, 100 * ap);
    CHECK_MSG(tr >= 0.035 && tr <= 0.04, "%s: hiatus transverse %.2f cm", what, 100 * tr);
    /* A sheet, not a hole: behind the hiatus the midline ray towards the sacrum meets tissue. */
    CHECK(isfinite(back) && isfinite(left) && isfinite(right));
    ptu_bvh_free(&bvh);
    ptu_trimesh_free(&s);
}

static void check_kind(const pt_pelvis *pv, const trees *t, int kind, int full, const char *pelvis)
{
    pt_tetmesh m;
    int *fixed, nfixed;
    char err[512], what[96];
    snprintf(what, sizeof what, "%s %s %s", pelvis, pt_tissue_kind_name(kind), full ? "full" : "coarse");
    int rc = pt_anatomy_tissue(pv, kind, full, &m, &fixed, &nfixed, err, sizeof err);
    CHECK_MSG(rc == 0, "%s: %s", what, err);
    if (rc) return;
    CHECK_MSG(pt_tetmesh_check(&m, 1e-6, err, sizeof err) == 0, "%s: %s", what, err);
    double dmin = INFINITY, fmax_d = 0;
    for (int i = 0; i < m.nnode; i++) dmin = fmin(dmin, bone_distance(t, pv, m.node + 3 * i));
    for (int i = 0; i < nfixed; i++) {
        CHECK(fixed[i] >= 0 && fixed[i] < m.nnode && (i == 0 || fixed[i] > fixed[i - 1]));
        fmax_d = fmax(fmax_d, bone_distance(t, pv, m.node + 3 * fixed[i]));
    }
    printf("  %s: %d tetrahedra, %d nodes, %d fixed; nodes at least %.2f mm from bone, fixed ones at most %.2f mm\n",
           what, m.nelem, m.nnode, nfixed, 1e3 * dmin, 1e3 * fmax_d);
    CHECK_MSG(dmin >= PT_TISSUE_CLEARANCE_M * 0.999, "%s: a node %.2f mm from bone", what, 1e3 * dmin);
    const pt_pelvis_landmarks *l = &pv->lm;
    if (kind == PTT_TISSUE_CERVIX) {
        /* The top rim, all of it and only it, is held: the nodes at the greatest height. */
        double top = -INFINITY;
        for (int i = 0; i < m.nnode; i++) top = fmax(top, m.node[3 * i + 1]);
        int at_top = 0;
        for (int i = 0; i < m.nnode; i++) at_top += m.node[3 * i + 1] > top - 1e-9;
        CHECK_EQ_INT(nfixed, at_top);
        for (int i = 0; i < nfixed; i++) CHECK(m.node[3 * fixed[i] + 1] > top - 1e-9);
        /* Around the inlet axis with a 10 cm opening, just above the inlet. */
        double rmin = INFINITY, ymin = INFINITY;
        for (int i = 0; i < m.nnode; i++) {
            rmin = fmin(rmin, hypot(m.node[3 * i], m.node[3 * i + 2]));
            ymin = fmin(ymin, m.node[3 * i + 1]);
        }
        CHECK_NEAR(rmin, 0.05, 2e-3);
        CHECK(ymin > 0 && ymin < 0.04);
    } else {
        CHECK_MSG(fmax_d <= PT_TISSUE_FIX_DISTANCE_M, "%s: a fixed node %.2f mm from bone", what, 1e3 * fmax_d);
    }
    if (kind == PTT_TISSUE_PELVIC_FLOOR) {
        /* Held at the pubis (either side of the symphysis), at both spines and at the coccyx. */
        pt_vec3 pub = ptu_v3_scale(ptu_v3_add(l->symph_top, l->symph_bottom), 0.5);
        CHECK_MSG(near_point(&m, fixed, nfixed, pub, 0.045) >= 4, "%s: not held at the pubis", what);
        CHECK_MSG(near_point(&m, fixed, nfixed, l->spine_l, 0.012) >= 2, "%s: not held at the left spine", what);
        CHECK_MSG(near_point(&m, fixed, nfixed, l->spine_r, 0.012) >= 2, "%s: not held at the right spine", what);
        CHECK_MSG(near_point(&m, fixed, nfixed, l->coccyx_tip, 0.012) >= 2, "%s: not held at the coccyx", what);
        check_hiatus(pv, &m, what);
    }
    if (kind == PTT_TISSUE_SACROSPINOUS) {
        CHECK_MSG(near_point(&m, fixed, nfixed, l->spine_l, 0.012) >= 2, "%s: not held at the left spine", what);
        CHECK_MSG(near_point(&m, fixed, nfixed, l->spine_r, 0.012) >= 2, "%s: not held at the right spine", what);
        int left = 0, right = 0;
        for (int i = 0; i < nfixed; i++) {
            const double *p = m.node + 3 * fixed[i];
            if (ptu_v3_norm(ptu_v3_sub(ptu_v3_load(p), l->sacrococcygeal)) < 0.04) {
                if (p[0] > 0) left++;
                else right++;
            }
        }
        CHECK_MSG(left >= 2 && right >= 2, "%s: held at the sacrum by %d left and %d right nodes", what, left, right);
    }
    if (full && kind == PTT_TISSUE_PELVIC_FLOOR) {
        CHECK_REL(m.nelem, 18788, 0.1);
        CHECK_REL(m.nnode, 6577, 0.1);
    }
    if (full && kind == PTT_TISSUE_SACROSPINOUS) {
        CHECK_REL(m.nelem, 8767, 0.1);
        CHECK_REL(m.nnode, 2816, 0.1);
    }
    if (!full && kind == PTT_TISSUE_PELVIC_FLOOR) CHECK(m.nelem >= 2000 && m.nelem <= 3000);
    if (!full && kind == PTT_TISSUE_SACROSPINOUS) CHECK(m.nelem >= 200 && m.nelem <= 1000);
    free(fixed);
    pt_tetmesh_free(&m);
}

static void check_pelvis(const pt_pelvis *pv, const char *name)
{
    trees t;
    trees_init(&t, pv);
    for (int kind = 0; kind < PTT_TISSUE_NKIND; kind++)
        for (int full = 0; full <= 1; full++) check_kind(pv, &t, kind, full, name);
    trees_free(&t);
}

static void procedural(int type)
{
    pt_pelvimetry p;
    pt_pelvis pv;
    char err[512];
    CHECK_EQ_INT(pt_pelvimetry_preset(type, &p), 0);
    CHECK_MSG(pt_anatomy_pelvis_procedural(&p, &pv, err, sizeof err) == 0, "%s", err);
    check_pelvis(&pv, pt_pelvis_type_name(type));
    pt_anatomy_pelvis_free(&pv);
}

static void gynecoid_tissues(void) { procedural(PTT_GYNECOID); }
static void android_tissues(void) { procedural(PTT_ANDROID); }

static void vhf_tissues(void)
{
    char buf[1024], p[1200], err[512];
    const char *dir = pt_anatomy_dir(getenv("PARTUS_ROOT"), buf, sizeof buf);
    snprintf(p, sizeof p, "%s/VH_F_sacrum_12k.obj", dir ? dir : "");
    if (!dir || access(p, R_OK) != 0) {
        printf("note: no Visible Human Female mirror (PARTUS_ANATOMY_DIR), skipped\n");
        return;
    }
    pt_pelvis pv;
    CHECK_MSG(pt_anatomy_pelvis_vhf(dir, 1, &pv, err, sizeof err) == 0, "%s", err);
    check_pelvis(&pv, "vhf");
    pt_anatomy_pelvis_free(&pv);
}

static void names_and_bad_input(void)
{
    for (int k = 0; k < PTT_TISSUE_NKIND; k++) CHECK_EQ_INT(pt_tissue_kind_from_name(pt_tissue_kind_name(k)), k);
    CHECK_EQ_INT(pt_tissue_kind_from_name("pelvic_floor"), PTT_TISSUE_PELVIC_FLOOR);
    CHECK_EQ_INT(pt_tissue_kind_from_name("perineum"), PT_ENOENT);
    CHECK_EQ_INT(pt_tissue_kind_from_name(NULL), PT_ENOENT);
    CHECK(pt_tissue_kind_name(PTT_TISSUE_NKIND) == NULL && pt_tissue_kind_name(-1) == NULL);
    pt_pelvimetry p;
    pt_pelvis pv;
    char err[512] = "";
    pt_pelvimetry_preset(PTT_GYNECOID, &p);
    CHECK_EQ_INT(pt_anatomy_pelvis_procedural(&p, &pv, err, sizeof err), 0);
    pt_tetmesh m;
    int *fixed = (int *)&m, nfixed = 7;
    CHECK(pt_anatomy_tissue(&pv, PTT_TISSUE_NKIND, 0, &m, &fixed, &nfixed, err, sizeof err) < 0);
    CHECK_MSG(strstr(err, "unknown kind") != NULL, "%s", err);
    CHECK(m.node == NULL && m.nelem == 0 && fixed == NULL && nfixed == 0);
    /* A pelvis without its bones. */
    pt_pelvis empty = pv;
    empty.bone[PTT_SACRUM] = NULL;
    CHECK(pt_anatomy_tissue(&empty, PTT_TISSUE_CERVIX, 0, &m, &fixed, &nfixed, err, sizeof err) < 0);
    CHECK_MSG(strstr(err, "no mesh for bone") != NULL, "%s", err);
    CHECK(m.node == NULL && fixed == NULL);
    pt_anatomy_pelvis_free(&pv);
}

CHECK_MAIN("anatomy_tissue", CASE(names_and_bad_input), CASE(gynecoid_tissues), CASE(android_tissues), CASE(vhf_tissues))
