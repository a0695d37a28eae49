/* Parametric fetal trunk: an egg whose widest section is at the shoulders (the bisacromial
 * width), short above them towards the neck and long below; the half-trunk variant is cut flat
 * at half the length, as in the thesis's shoulder experiments (4.3.4). The solid is
 * {x^2/a^2 + g(y) + z^2/c^2 <= 1} with g piecewise quadratic and C1, hence convex. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "anatomy_mesh.h"
#include "fail.h"
#include "partus/anatomy.h"
#include "partus/error.h"

void pt_trunk_params_default(pt_trunk_params *p)
{
    *p = (pt_trunk_params){.bisacromial_m = 0.124, .chest_depth_m = 0.095, .length_m = 0.22, .shoulder_drop_m = 0.03,
                           .mass_kg = 2.5, .variant = PTT_TRUNK_WHOLE, .nseg = 48, .nring = 32};
}

static int check_range(const char *name, double v, double lo, double hi, const char *unit, char *err, size_t errsz)
{
    if (isfinite(v) && v >= lo && v <= hi) return 0;
    return ptu_fail(err, errsz, PT_ERANGE, "trunk: %s = %g %s is outside [%g, %g]", name, v, unit, lo, hi);
}

int pt_anatomy_trunk(const pt_trunk_params *p, pt_trimesh *mesh, pt_trunk_info *info, char *err, size_t errsz)
{
    int rc;
    if ((rc = check_range("bisacromial_m", p->bisacromial_m, 0.05, 0.20, "m", err, errsz)) ||
        (rc = check_range("chest_depth_m", p->chest_depth_m, 0.04, 0.16, "m", err, errsz)) ||
        (rc = check_range("length_m", p->length_m, 0.08, 0.40, "m", err, errsz)) ||
        (rc = check_range("shoulder_drop_m", p->shoulder_drop_m, 0.005, 0.5 * p->length_m, "m", err, errsz)) ||
        (rc = check_range("mass_kg", p->mass_kg, 0.5, 6.0, "kg", err, errsz)))
        return rc;
    if (p->variant != PTT_TRUNK_WHOLE && p->variant != PTT_TRUNK_HALF)
        return ptu_fail(err, errsz, PT_EINVAL, "trunk: variant %d is neither whole (0) nor half (1)", p->variant);
    if (p->nseg < 8 || p->nseg > 512 || p->nring < 4 || p->nring > 256)
        return ptu_fail(err, errsz, PT_ERANGE, "trunk: tessellation nseg = %d, nring = %d outside [8, 512] x [4, 256]", p->nseg, p->nring);
    double a = 0.5 * p->bisacromial_m, c = 0.5 * p->chest_depth_m, up = p->shoulder_drop_m, down = p->length_m - up;
    double cut = p->variant == PTT_TRUNK_HALF ? -0.5 * p->length_m : -p->length_m;
    pt_trimesh m;
    if (ptu_trimesh_ellipsoid(&m, 1, 1, 1, p->nseg, p->nring) < 0) return ptu_fail(err, errsz, PT_ENOMEM, "trunk: out of memory");
    anat_builder b = {0};
    for (int i = 0; i < m.nvert; i++) {
        const double *v = m.vert + 3 * i;
        double y = v[1] > 0 ? -up + up * v[1] : -up + down * v[1];
        /* The half trunk: rings below the cut fall onto the cut plane as a flat, convex base. */
        anat_add_vert(&b, ptu_v3(a * v[0], y < cut ? cut : y, c * v[2]));
    }
    for (int t = 0; t < m.ntri; t++) anat_add_tri(&b, m.tri[3 * t], m.tri[3 * t + 1], m.tri[3 * t + 2]);
    ptu_trimesh_free(&m);
    if ((rc = anat_finish(&b, &m, err, errsz))) return rc;

    pt_trunk_info in;
    memset(&in, 0, sizeof in);
    in.neck_base = ptu_v3(0, 0, 0);
    in.shoulder_l = ptu_v3(a, -up, 0);
    in.shoulder_r = ptu_v3(-a, -up, 0);
    double vol, I[9];
    anat_mass_properties(&m, &vol, &in.centre_of_mass, I);
    in.volume_m3 = vol;
    in.mass_kg = p->mass_kg;
    for (int i = 0; i < 9; i++) in.inertia[i] = I[i] * p->mass_kg / vol;
    in.length_m = -cut;
    *mesh = m;
    if (info) *info = in;
    return 0;
}
