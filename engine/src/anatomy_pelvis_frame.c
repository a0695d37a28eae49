/* Landmarks of a bony pelvis found on its meshes, given in a standing frame (+y superior, +z
 * anterior, +x left), and the move into the pelvis frame they define: origin halfway along the
 * true conjugate, +z from the promontory to the top of the symphysis, +x along the line of the
 * ischial spines made perpendicular to it, +y = z x x (the inlet normal, cranial). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anatomy_mesh.h"
#include "bvh.h"
#include "partus/anatomy.h"
#include "partus/error.h"

static int fail(char *err, size_t errsz, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(char *err, size_t errsz, const char *fmt, ...)
{
    if (err && errsz) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, errsz, fmt, ap);
        va_end(ap);
    }
    return PT_EINVAL;
}

static pt_vec3 V(const pt_trimesh *m, int i) { return ptu_v3_load(m->vert + 3 * i); }

static double mean_x(const pt_trimesh *m)
{
    double s = 0;
    for (int i = 0; i < m->nvert; i++) s += m->vert[3 * i];
    return s / m->nvert;
}

/* Provisional or final frame: axes as rows, origin. */
typedef struct { pt_vec3 x, y, z, o; } frame;

static pt_vec3 to_frame(const frame *f, pt_vec3 p)
{
    pt_vec3 d = ptu_v3_sub(p, f->o);
    return ptu_v3(ptu_v3_dot(d, f->x), ptu_v3_dot(d, f->y), ptu_v3_dot(d, f->z));
}

static frame make_frame(pt_vec3 prom, pt_vec3 symph, pt_vec3 left)
{
    frame f;
    f.o = ptu_v3_scale(ptu_v3_add(prom, symph), 0.5);
    f.z = ptu_v3_normalize(ptu_v3_sub(symph, prom));
    f.x = ptu_v3_normalize(ptu_v3_madd(left, f.z, -ptu_v3_dot(left, f.z)));
    f.y = ptu_v3_cross(f.z, f.x);
    return f;
}

/* Hinge frame: x the axis, y along the bone towards the joint, z = x cross y. */
static pt_joint_frame joint(pt_vec3 origin, pt_vec3 axis, pt_vec3 along)
{
    pt_joint_frame j;
    j.origin = origin;
    pt_vec3 x = ptu_v3_normalize(axis);
    pt_vec3 y = ptu_v3_normalize(ptu_v3_madd(along, x, -ptu_v3_dot(along, x))), z = ptu_v3_cross(x, y);
    j.x_axis = x;
    /* Rotation matrix M with columns x, y, z to a quaternion (Shepperd); M21 = y.z, M12 = z.y, ... */
    double m00 = x.x, m11 = y.y, m22 = z.z, tr = m00 + m11 + m22;
    pt_quat q;
    if (tr > 0) {
        double s = 2 * sqrt(1 + tr);
        q = (pt_quat){(y.z - z.y) / s, (z.x - x.z) / s, (x.y - y.x) / s, 0.25 * s};
    } else if (m00 > m11 && m00 > m22) {
        double s = 2 * sqrt(1 + m00 - m11 - m22);
        q = (pt_quat){0.25 * s, (y.x + x.y) / s, (z.x + x.z) / s, (y.z - z.y) / s};
    } else if (m11 > m22) {
        double s = 2 * sqrt(1 + m11 - m00 - m22);
        q = (pt_quat){(y.x + x.y) / s, 0.25 * s, (z.y + y.z) / s, (z.x - x.z) / s};
    } else {
        double s = 2 * sqrt(1 + m22 - m00 - m11);
        q = (pt_quat){(z.x + x.z) / s, (z.y + y.z) / s, 0.25 * s, (x.y - y.x) / s};
    }
    j.orientation = ptu_q_normalize(q);
    return j;
}

/* Centroid of the vertices of a that lie within band of mesh b's surface, and the lowest of
 * them (when low is not NULL); -1 when none do. */
static int contact_region(const pt_trimesh *a, const pt_trimesh *b, double band, pt_vec3 *out, pt_vec3 *low)
{
    pt_bvh t;
    if (ptu_bvh_build(&t, b, NULL, 0) < 0) return -1;
    pt_vec3 s = ptu_v3(0, 0, 0);
    int n = 0;
    for (int i = 0; i < a->nvert; i++) {
        pt_closest c;
        if (ptu_bvh_closest(&t, b, a->vert + 3 * i, band, &c) >= 0) {
            if (low && (!n || a->vert[3 * i + 1] < low->y)) *low = V(a, i);
            s = ptu_v3_add(s, V(a, i));
            n++;
        }
    }
    ptu_bvh_free(&t);
    if (!n) return -1;
    *out = ptu_v3_scale(s, 1.0 / n);
    return 0;
}

int pt_anatomy_pelvis_frame(pt_pelvis *pv, char *err, size_t errsz)
{
    for (int b = 0; b < PTT_PELVIS_NBONE; b++)
        if (!pv->bone[b] || pv->bone[b]->nvert == 0) return fail(err, errsz, "pelvis: bone %d has no mesh", b);
    const pt_trimesh *hl = pv->bone[PTT_HIP_LEFT], *hr = pv->bone[PTT_HIP_RIGHT], *sa = pv->bone[PTT_SACRUM],
                     *co = pv->bone[PTT_COCCYX];
    pt_pelvis_landmarks lm;
    if (!(mean_x(hl) > mean_x(hr))) return fail(err, errsz, "pelvis: the left hip bone does not lie at +x of the right one");
    /* Symphysis: where the two hip bones come within 1 cm of each other; its centre is the
     * midline, its lowest point the lower border; the top is the highest bone near the midline. */
    pt_vec3 syml, symr, lowl, lowr;
    if (contact_region(hl, hr, 0.01, &syml, &lowl) < 0 || contact_region(hr, hl, 0.01, &symr, &lowr) < 0)
        return fail(err, errsz, "pelvis: the hip bones do not meet at a symphysis");
    pt_vec3 sym = ptu_v3_scale(ptu_v3_add(syml, symr), 0.5);
    double x0 = sym.x;
    int top = -1;
    lm.symph_bottom = lowl.y < lowr.y ? lowl : lowr;
    for (int s = 0; s < 2; s++) {
        const pt_trimesh *h = s ? hr : hl;
        for (int i = 0; i < h->nvert; i++) {
            pt_vec3 p = V(h, i);
            if (fabs(p.x - x0) > 0.006 || fabs(p.z - sym.z) > 0.03) continue;
            if (top < 0 || p.y > lm.symph_top.y) top = 1, lm.symph_top = p;
        }
    }
    if (top < 0) return fail(err, errsz, "pelvis: no hip-bone surface near the midline (no pubic symphysis)");
    /* Promontory: the anterior-superior corner (largest y + z) of the upper half of the sacrum
     * within 5 mm of its own midline. */
    double slo[3], shi[3];
    ptu_trimesh_bounds(sa, slo, shi);
    double xs = 0.5 * (slo[0] + shi[0]);
    int pr = -1;
    double best = 0;
    for (int i = 0; i < sa->nvert; i++) {
        pt_vec3 p = V(sa, i);
        if (fabs(p.x - xs) > 0.005 || p.y < shi[1] - (shi[1] - slo[1]) / 2) continue;
        if (pr < 0 || p.y + p.z > best) pr = 1, best = p.y + p.z, lm.promontory = p;
    }
    if (pr < 0) return fail(err, errsz, "pelvis: no sacral surface near the midline (no promontory)");
    if (!(lm.symph_top.z > lm.promontory.z + 0.02))
        return fail(err, errsz, "pelvis: the symphysis is not in front of the promontory (is the frame +z anterior?)");

    /* Ischial spines: the most medial points 4.5-10 cm below the provisional inlet plane, from 3 cm
     * behind to 3.5 cm in front of its transverse line (clear of the sacroiliac region above and
     * the pubic rami in front). */
    frame f = make_frame(lm.promontory, lm.symph_top, ptu_v3(1, 0, 0));
    for (int s = 0; s < 2; s++) {
        const pt_trimesh *h = s ? hr : hl;
        int found = -1;
        double best = 0;
        for (int i = 0; i < h->nvert; i++) {
            pt_vec3 q = to_frame(&f, V(h, i));
            if (q.y > -0.045 || q.y < -0.10 || q.z < -0.03 || q.z > 0.035) continue;
            double med = s ? -q.x : q.x;
            if (found < 0 || med < best) found = i, best = med;
        }
        if (found < 0) return fail(err, errsz, "pelvis: no ischial spine found on the %s hip bone", s ? "right" : "left");
        *(s ? &lm.spine_r : &lm.spine_l) = V(h, found);
    }
    f = make_frame(lm.promontory, lm.symph_top, ptu_v3_sub(lm.spine_l, lm.spine_r));

    /* Ischial tuberosities: the most medial point less than 1.5 cm above the lowest point of each
     * hip bone and not in front of it (the ischiopubic ramus in front is more medial). */
    for (int s = 0; s < 2; s++) {
        const pt_trimesh *h = s ? hr : hl;
        double lo[3], hi[3];
        ptu_trimesh_bounds(h, lo, hi);
        int found = -1, low = 0;
        double best = 0;
        for (int i = 0; i < h->nvert; i++)
            if (h->vert[3 * i + 1] == lo[1]) low = i;
        for (int i = 0; i < h->nvert; i++) {
            pt_vec3 p = V(h, i);
            if (p.y > lo[1] + 0.015 || p.z > h->vert[3 * low + 2]) continue;
            double med = s ? -(p.x - x0) : p.x - x0;
            if (found < 0 || med < best) found = i, best = med;
        }
        *(s ? &lm.tuber_r : &lm.tuber_l) = V(h, found);
    }
    /* Sacrococcygeal joint: where the coccyx meets the sacrum; the tip is the coccyx's farthest point. */
    if (contact_region(co, sa, 0.004, &lm.sacrococcygeal, NULL) < 0)
        return fail(err, errsz, "pelvis: the coccyx does not come within 4 mm of the sacrum");
    double far = -1;
    for (int i = 0; i < co->nvert; i++) {
        double d = ptu_v3_norm(ptu_v3_sub(V(co, i), lm.sacrococcygeal));
        if (d > far) far = d, lm.coccyx_tip = V(co, i);
    }
    /* Obstetric symphysis point: the symphysis surface nearest the promontory. */
    double near = INFINITY;
    for (int s = 0; s < 2; s++) {
        const pt_trimesh *h = s ? hr : hl;
        for (int i = 0; i < h->nvert; i++) {
            pt_vec3 p = V(h, i);
            if (fabs(p.x - x0) > 0.006 || fabs(p.z - sym.z) > 0.03) continue;
            double d = ptu_v3_norm(ptu_v3_sub(p, lm.promontory));
            if (d < near) near = d, lm.symph_obstetric = p;
        }
    }
    /* Inlet transverse: ray casts along +-x from the line below the conjugate. */
    pt_vec3 c0 = ptu_v3_madd(ptu_v3_madd(lm.promontory, ptu_v3_sub(lm.symph_top, lm.promontory), PT_INLET_TRANSVERSE_FRACTION),
                             f.y, -PT_INLET_TRANSVERSE_BELOW_M);
    double tl, tr;
    if (anat_ray_first(hl, c0, f.x, &tl) < 0 || anat_ray_first(hr, c0, ptu_v3_neg(f.x), &tr) < 0)
        return fail(err, errsz, "pelvis: the inlet's transverse line does not meet both hip bones");
    lm.inlet_transverse_l = ptu_v3_madd(c0, f.x, tl);
    lm.inlet_transverse_r = ptu_v3_madd(c0, f.x, -tr);
    /* Sacroiliac joints: the sacral surface within 5 mm of each ilium. */
    pt_vec3 sil, sir;
    if (contact_region(sa, hl, 0.005, &sil, NULL) < 0 || contact_region(sa, hr, 0.005, &sir, NULL) < 0)
        return fail(err, errsz, "pelvis: the sacrum does not come within 5 mm of both hip bones");

    /* Into the pelvis frame. */
    double R[9] = {f.x.x, f.x.y, f.x.z, f.y.x, f.y.y, f.y.z, f.z.x, f.z.y, f.z.z};
    pt_mat3 r;
    memcpy(r.m, R, sizeof R);
    pt_vec3 t = ptu_v3_neg(ptu_m3_mulv(r, f.o));
    for (int b = 0; b < PTT_PELVIS_NBONE; b++) {
        int rc = anat_transform(pv->bone[b], R, t, err, errsz);
        if (rc) return rc;
    }
    pt_vec3 *all = &lm.promontory;
    for (size_t k = 0; k < sizeof lm / sizeof(pt_vec3); k++) all[k] = to_frame(&f, all[k]);
    pv->lm = lm;
    sil = to_frame(&f, sil);
    sir = to_frame(&f, sir);
    pt_vec3 simid = ptu_v3_scale(ptu_v3_add(sil, sir), 0.5);
    pv->sacroiliac = joint(simid, ptu_v3_sub(sil, sir), ptu_v3_sub(simid, lm.sacrococcygeal));
    pv->sacrococcygeal = joint(lm.sacrococcygeal, ptu_v3(1, 0, 0), ptu_v3_sub(lm.sacrococcygeal, lm.coccyx_tip));
    memcpy(pv->to_pelvis, R, sizeof R);
    pv->to_pelvis[9] = t.x;
    pv->to_pelvis[10] = t.y;
    pv->to_pelvis[11] = t.z;
    pt_anatomy_pelvimetry(pv, &pv->measured, &pv->extra);
    pv->extra.inlet_angle_rad = acos(fmin(1.0, fabs(f.y.y)));
    return 0;
}
