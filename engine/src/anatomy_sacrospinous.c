/* The sacrospinous ligaments: on each side a triangular band, narrow at the ischial spine and
 * widening to the lateral border of the sacrum just above the sacrococcygeal joint and of the
 * upper coccyx, 5 mm thick and thinning to 3 mm at both attachments. */
#include "anatomy_tissue_kinds.h"

#include <math.h>
#include <stdlib.h>

#include "fail.h"
#include "partus/error.h"

#define THICK_M 0.005
#define THIN_M 0.003
#define ATTACH_GAP_M 0.003
#define SPINE_HALF_WIDTH_M 0.006

typedef struct {
    const anat_bones *bones;
    pt_vec3 spine, across, sacral[2]; /* the spine and the band's width direction; the sacral end */
} band;

static double smooth01(double x)
{
    x = fmin(1, fmax(0, x));
    return x * x * (3 - 2 * x);
}

static pt_vec3 lerp3(pt_vec3 a, pt_vec3 b, double t) { return ptu_v3_add(ptu_v3_scale(a, 1 - t), ptu_v3_scale(b, t)); }

/* The spine end is a short chord across the tip of the spine, pushed off the knob of bone where
 * it would cut into it; the sacral end is the chord along the lateral border. */
static pt_vec3 band_mid(const band *b, double u, double v)
{
    pt_vec3 s = anat_push_off_bone(b->bones, ptu_v3_madd(b->spine, b->across, (2 * v - 1) * SPINE_HALF_WIDTH_M),
                                   ATTACH_GAP_M);
    return lerp3(s, lerp3(b->sacral[0], b->sacral[1], v), u);
}

static pt_vec3 band_map(double u, double v, double w, void *user)
{
    const band *b = user;
    pt_vec3 su = ptu_v3_sub(band_mid(b, 1, v), band_mid(b, 0, v));
    pt_vec3 sv = ptu_v3_sub(band_mid(b, u, 1), band_mid(b, u, 0));
    pt_vec3 n = ptu_v3_normalize(ptu_v3_cross(su, sv));
    double t = THIN_M + (THICK_M - THIN_M) * smooth01(u / 0.2) * smooth01((1 - u) / 0.2);
    return ptu_v3_madd(band_mid(b, u, v), n, (w - 0.5) * t);
}

static void place(const pt_pelvis *pv, const anat_bones *bones, double sg, band *b)
{
    const pt_pelvis_landmarks *l = &pv->lm;
    pt_vec3 a = lerp3(l->sacrococcygeal, l->promontory, 0.15), c = lerp3(l->sacrococcygeal, l->coccyx_tip, 0.3);
    a.x += sg * 0.035;
    c.x += sg * 0.025;
    b->bones = bones;
    b->sacral[0] = anat_snap_to_bone(bones, a, ATTACH_GAP_M, 0.03, 0.04);
    b->sacral[1] = anat_snap_to_bone(bones, c, ATTACH_GAP_M, 0.03, 0.04);
    pt_vec3 spine = sg > 0 ? l->spine_l : l->spine_r, foot, n;
    b->spine = spine;
    b->across = ptu_v3_normalize(ptu_v3_sub(b->sacral[1], b->sacral[0]));
    /* Across the tip of the spine: tangent to the bone there, the gap off it. */
    if (isfinite(anat_bone_distance(bones, spine, 0.02, &foot, &n))) {
        b->spine = ptu_v3_madd(foot, n, ATTACH_GAP_M);
        b->across = ptu_v3_normalize(ptu_v3_madd(b->across, n, -ptu_v3_dot(b->across, n)));
    }
}

int anat_sacrospinous(const pt_pelvis *pv, const anat_bones *bones, int full, pt_tetmesh *mesh, int **cand, int *ncand,
                      char *err, size_t errsz)
{
    /* Full: 36 x 12 x 2 cells of five per side, 8,640 elements on 2,886 nodes in all (the
     * thesis's pair: 8,767 on 2,816). */
    int nu = full ? 36 : 8, nv = full ? 12 : 3, nw = 2;
    pt_tetmesh side[2];
    for (int s = 0; s < 2; s++) {
        band b;
        place(pv, bones, s ? 1 : -1, &b);
        int rc = anat_mapped_grid(&side[s], nu, nv, nw, PTT_SPLIT5, 0, band_map, &b, err, errsz);
        if (rc) {
            if (s) pt_tetmesh_free(&side[0]);
            return rc;
        }
    }
    int per = side[0].nnode;
    *mesh = side[0];
    if (anat_tetmesh_append(mesh, &side[1]) != 0) {
        pt_tetmesh_free(mesh);
        return ptu_fail(err, errsz, PT_ENOMEM, "sacrospinous: out of memory");
    }
    *cand = malloc(sizeof(int) * (size_t)(4 * (nv + 1) * (nw + 1)));
    if (!*cand) {
        pt_tetmesh_free(mesh);
        return ptu_fail(err, errsz, PT_ENOMEM, "sacrospinous: out of memory");
    }
    int n = 0;
    for (int s = 0; s < 2; s++)
        for (int k = 0; k <= nw; k++)
            for (int j = 0; j <= nv; j++) {
                (*cand)[n++] = s * per + anat_grid_node(nu, nv, 0, 0, j, k);
                (*cand)[n++] = s * per + anat_grid_node(nu, nv, 0, nu, j, k);
            }
    *ncand = n;
    return 0;
}
