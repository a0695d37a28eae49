/* Pelvimetry of a pelvis in the pelvis frame: distances between its landmarks, the depth of the
 * sacral hollow measured on the sacrum's midline surface, and the subpubic angle. */
#include <math.h>

#include "anatomy_mesh.h"
#include "partus/anatomy.h"

static double dist(pt_vec3 a, pt_vec3 b) { return ptu_v3_norm(ptu_v3_sub(a, b)); }

/* Deepest point of the sacrum's anterior midline surface behind the promontory-sacrococcygeal
 * chord: rays cast back onto the sacrum from 5 cm in front of the chord, across its middle 70%. */
static double sacral_depth(const pt_trimesh *sa, pt_vec3 prom, pt_vec3 sc)
{
    enum { NSLICE = 24 };
    pt_vec3 u = ptu_v3_sub(sc, prom);
    pt_vec3 ant = ptu_v3_normalize(ptu_v3_madd(ptu_v3(0, 0, 1), u, -u.z / ptu_v3_dot(u, u)));
    double depth = -INFINITY;
    for (int k = 0; k <= NSLICE; k++) {
        pt_vec3 c = ptu_v3_madd(prom, u, 0.15 + 0.7 * k / NSLICE);
        c.x = 0;
        double t;
        if (anat_ray_first(sa, ptu_v3_madd(c, ant, 0.05), ptu_v3_neg(ant), &t) == 0 && t - 0.05 > depth) depth = t - 0.05;
    }
    return isfinite(depth) ? depth : 0;
}

void pt_anatomy_pelvimetry(const pt_pelvis *pv, pt_pelvimetry *out, pt_pelvimetry_extra *extra)
{
    const pt_pelvis_landmarks *l = &pv->lm;
    out->conjugate_m = dist(l->promontory, l->symph_obstetric);
    out->inlet_transverse_m = dist(l->inlet_transverse_l, l->inlet_transverse_r);
    out->interspinous_m = dist(l->spine_l, l->spine_r);
    out->intertuberous_m = dist(l->tuber_l, l->tuber_r);
    out->outlet_ap_m = dist(l->symph_bottom, l->coccyx_tip);
    out->sacral_depth_m = sacral_depth(pv->bone[PTT_SACRUM], l->promontory, l->sacrococcygeal);
    pt_vec3 a = ptu_v3_normalize(ptu_v3_sub(l->tuber_l, l->symph_bottom));
    pt_vec3 b = ptu_v3_normalize(ptu_v3_sub(l->tuber_r, l->symph_bottom));
    out->subpubic_angle_rad = acos(fmax(-1.0, fmin(1.0, ptu_v3_dot(a, b))));
    if (!extra) return;
    extra->true_conjugate_m = dist(l->promontory, l->symph_top);
    extra->diagonal_conjugate_m = dist(l->promontory, l->symph_bottom);
    extra->outlet_ap_sacrococcygeal_m = dist(l->symph_bottom, l->sacrococcygeal);
    double lo = INFINITY, hi = -INFINITY;
    for (int s = PTT_HIP_LEFT; s <= PTT_HIP_RIGHT; s++) {
        double blo[3], bhi[3];
        ptu_trimesh_bounds(pv->bone[s], blo, bhi);
        lo = fmin(lo, blo[0]);
        hi = fmax(hi, bhi[0]);
    }
    extra->bi_iliac_m = hi - lo;
}
