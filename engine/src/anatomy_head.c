/* Parametric fetal head: a solid ellipsoid whose chords through its centre have the four given
 * diameters in their directions (BPD along x, OF along z, SOB and MV in the sagittal plane), and
 * whose surface passes through the foramen magnum, placed behind and below the centre so that an
 * axial push from the neck flexes the head. Convex by construction. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "anatomy_mesh.h"
#include "fail.h"
#include "partus/anatomy.h"
#include "partus/error.h"

void pt_head_params_default(pt_head_params *p)
{
    *p = (pt_head_params){.bpd_m = 0.094, .of_m = 0.115, .sob_m = 0.095, .mv_m = 0.135, .mass_kg = 1.5,
                          .fm_posterior_m = 0.015, .nseg = 48, .nring = 24};
}

static int check_range(const char *name, double v, double lo, double hi, const char *unit, char *err, size_t errsz)
{
    if (isfinite(v) && v >= lo && v <= hi) return 0;
    return ptu_fail(err, errsz, PT_ERANGE, "head: %s = %g %s is outside [%g, %g]", name, v, unit, lo, hi);
}

static pt_vec3 sagittal(double elev_deg) { return ptu_v3(0, sin(elev_deg * PT_DEG), cos(elev_deg * PT_DEG)); }

/* The head's quadric p^T A p <= 1 about the cranium centre: A = diag(mxx) (+) the sagittal block
 * (myy, myz; myz, mzz), and the centre c relative to the foramen magnum. */
typedef struct {
    double mxx, myy, myz, mzz;
    pt_vec3 centre;
} head_quadric;

static int head_quadric_of(const pt_head_params *p, head_quadric *q, char *err, size_t errsz)
{
    int rc;
    if ((rc = check_range("bpd_m", p->bpd_m, 0.06, 0.12, "m", err, errsz)) ||
        (rc = check_range("of_m", p->of_m, 0.08, 0.15, "m", err, errsz)) ||
        (rc = check_range("sob_m", p->sob_m, 0.07, 0.13, "m", err, errsz)) ||
        (rc = check_range("mv_m", p->mv_m, 0.09, 0.17, "m", err, errsz)) ||
        (rc = check_range("mass_kg", p->mass_kg, 0.2, 3.0, "kg", err, errsz)) ||
        (rc = check_range("fm_posterior_m", p->fm_posterior_m, 0.0, 0.04, "m", err, errsz)))
        return rc;
    /* Chord of length D along unit n through the centre: n^T M n = 4 / D^2, linear in the three
     * entries (Myy, Myz, Mzz) of the sagittal block. */
    pt_vec3 ns = sagittal(PT_HEAD_SOB_ELEV_DEG), nm = sagittal(PT_HEAD_MV_ELEV_DEG);
    double mzz = 4 / (p->of_m * p->of_m);
    double qs = 4 / (p->sob_m * p->sob_m) - mzz * ns.z * ns.z, qm = 4 / (p->mv_m * p->mv_m) - mzz * nm.z * nm.z;
    double a11 = ns.y * ns.y, a12 = 2 * ns.y * ns.z, a21 = nm.y * nm.y, a22 = 2 * nm.y * nm.z;
    double det = a11 * a22 - a12 * a21;
    double myy = (qs * a22 - a12 * qm) / det, myz = (a11 * qm - a21 * qs) / det;
    if (!(myy > 0 && myy * mzz - myz * myz > 0))
        return ptu_fail(err, errsz, PT_EINVAL,
                    "head: no ellipsoid has OF %.1f cm, SOB %.1f cm and MV %.1f cm together (the SOB and MV chords do not fit the OF one)",
                    100 * p->of_m, 100 * p->sob_m, 100 * p->mv_m);
    /* Foramen magnum: the surface point f behind the centre on the lower side. */
    double f = p->fm_posterior_m, disc = myz * myz * f * f - myy * (mzz * f * f - 1);
    if (!(disc > 0)) return ptu_fail(err, errsz, PT_ERANGE, "head: fm_posterior_m = %g m lies behind the head", f);
    double h = (-myz * f + sqrt(disc)) / myy;
    *q = (head_quadric){4 / (p->bpd_m * p->bpd_m), myy, myz, mzz, ptu_v3(0, h, f)};
    return 0;
}

/* Eigen-decomposition of the sagittal block: eigenvalues l1 >= l2, the eigenvector of l1 at
 * angle phi from +y towards +z. */
static void sagittal_axes(const head_quadric *q, double *l1, double *l2, double *phi)
{
    double tr = q->myy + q->mzz, dd = sqrt(0.25 * (q->myy - q->mzz) * (q->myy - q->mzz) + q->myz * q->myz);
    *l1 = 0.5 * tr + dd;
    *l2 = 0.5 * tr - dd;
    *phi = 0.5 * atan2(2 * q->myz, q->myy - q->mzz);
}

int pt_head_ellipsoid(const pt_head_params *p, double semi[3], double quat[4], double centre[3], char *err,
                      size_t errsz)
{
    head_quadric q;
    int rc = head_quadric_of(p, &q, err, errsz);
    if (rc) return rc;
    double l1, l2, phi;
    sagittal_axes(&q, &l1, &l2, &phi);
    semi[0] = 1 / sqrt(q.mxx);
    semi[1] = 1 / sqrt(l1);
    semi[2] = 1 / sqrt(l2);
    /* A turn by phi about x takes the principal y axis onto (0, cos phi, sin phi). */
    ptu_q_store(quat, ptu_q_axis_angle(ptu_v3(1, 0, 0), phi));
    ptu_v3_store(centre, q.centre);
    return 0;
}

int pt_anatomy_head(const pt_head_params *p, pt_trimesh *mesh, pt_head_info *info, char *err, size_t errsz)
{
    int rc;
    if (p->nseg < 8 || p->nseg > 512 || p->nring < 4 || p->nring > 256)
        return ptu_fail(err, errsz, PT_ERANGE, "head: tessellation nseg = %d, nring = %d outside [8, 512] x [4, 256]", p->nseg, p->nring);
    head_quadric hq;
    if ((rc = head_quadric_of(p, &hq, err, errsz))) return rc;
    double mxx = hq.mxx, myy = hq.myy, myz = hq.myz, mzz = hq.mzz;
    pt_vec3 c = hq.centre, ns = sagittal(PT_HEAD_SOB_ELEV_DEG), nm = sagittal(PT_HEAD_MV_ELEV_DEG);

    /* A^(-1/2) maps the unit sphere onto the ellipsoid. */
    double l1, l2, phi;
    sagittal_axes(&hq, &l1, &l2, &phi);
    double cp = cos(phi), sp = sin(phi), s1 = 1 / sqrt(l1), s2 = 1 / sqrt(l2);
    double lyy = cp * cp * s1 + sp * sp * s2, lyz = cp * sp * (s1 - s2), lzz = sp * sp * s1 + cp * cp * s2;
    double L[9] = {1 / sqrt(mxx), 0, 0, 0, lyy, lyz, 0, lyz, lzz};
    pt_trimesh m;
    if (ptu_trimesh_ellipsoid(&m, 1, 1, 1, p->nseg, p->nring) < 0) return ptu_fail(err, errsz, PT_ENOMEM, "head: out of memory");
    if ((rc = anat_transform(&m, L, c, err, errsz))) return rc;

    pt_head_info in;
    memset(&in, 0, sizeof in);
    double ainv_yy = mzz / (myy * mzz - myz * myz), ainv_yz = -myz / (myy * mzz - myz * myz);
    double ainv_zz = myy / (myy * mzz - myz * myz);
    in.centre = c;
    in.foramen_magnum = ptu_v3(0, 0, 0);
    double sv = sqrt(ainv_yy);
    in.vertex = ptu_v3_add(c, ptu_v3(0, ainv_yy / sv, ainv_yz / sv));
    in.face = ptu_v3_add(c, ptu_v3(0, 0, 0.5 * p->of_m));
    in.occiput = ptu_v3_add(c, ptu_v3(0, 0, -0.5 * p->of_m));
    in.bregma = ptu_v3_madd(c, ns, 0.5 * p->sob_m);
    in.suboccipital = ptu_v3_madd(c, ns, -0.5 * p->sob_m);
    in.vertex_mv = ptu_v3_madd(c, nm, 0.5 * p->mv_m);
    in.chin = ptu_v3_madd(c, nm, -0.5 * p->mv_m);
    in.mass_kg = p->mass_kg;
    in.volume_m3 = 4.0 / 3.0 * PT_PI / sqrt(mxx * (myy * mzz - myz * myz));
    /* Solid ellipsoid {p^T A p <= 1}: second moment per mass A^-1 / 5. */
    double S[9] = {1 / (5 * mxx), 0, 0, 0, ainv_yy / 5, ainv_yz / 5, 0, ainv_yz / 5, ainv_zz / 5};
    double trs = S[0] + S[4] + S[8];
    for (int i = 0; i < 9; i++) in.inertia[i] = p->mass_kg * ((i % 4 == 0 ? trs : 0) - S[i]);
    *mesh = m;
    if (info) *info = in;
    return 0;
}
