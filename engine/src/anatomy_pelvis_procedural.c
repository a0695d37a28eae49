/* The procedural pelvis: checks the pelvimetry, builds the bones, finds their landmarks and
 * measures them exactly as for the Visible Human pelvis, and corrects the geometric targets by
 * the measured error until every diameter is within 0.2 mm of the request (a few rounds). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anatomy_pelvis_gen.h"
#include "fail.h"
#include "trimesh.h"
#include "partus/error.h"

#define NFIELD 7
#define TOL 2e-4   /* m, the aim of the correction rounds */
#define ACCEPT 2e-3 /* m, the largest error accepted when the rounds run out */
#define ROUNDS 8

static double *field(pt_pelvimetry *p, int i)
{
    double *f[NFIELD] = {&p->conjugate_m, &p->inlet_transverse_m, &p->interspinous_m, &p->intertuberous_m,
                         &p->outlet_ap_m, &p->sacral_depth_m, &p->subpubic_angle_rad};
    return f[i];
}

static const char *const names[NFIELD] = {"conjugate_m", "inlet_transverse_m", "interspinous_m", "intertuberous_m",
                                          "outlet_ap_m", "sacral_depth_m", "subpubic_angle_rad"};
static const double lo[NFIELD] = {0.08, 0.10, 0.07, 0.07, 0.08, 0.005, 60 * PT_DEG};
static const double hi[NFIELD] = {0.15, 0.17, 0.14, 0.14, 0.15, 0.045, 125 * PT_DEG};

/* Error of a field in metres; the angle's is its arc at the tuberosities' distance (~5 cm). */
static double err_m(int i, double d) { return i == 6 ? 0.05 * fabs(d) : fabs(d); }

int pt_anatomy_pelvis_procedural(const pt_pelvimetry *p, pt_pelvis *out, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    pt_pelvimetry want = *p, g = *p;
    for (int i = 0; i < NFIELD; i++) {
        double v = *field(&want, i);
        if (!isfinite(v) || v < lo[i] || v > hi[i])
            return ptu_fail(err, errsz, PT_ERANGE, "pelvis: %s = %g is outside [%g, %g]", names[i], v, lo[i], hi[i]);
    }
    if (want.interspinous_m >= want.inlet_transverse_m - 0.01)
        return ptu_fail(err, errsz, PT_ERANGE, "pelvis: interspinous %.1f cm must be at least 1 cm below the inlet transverse %.1f cm",
                    100 * want.interspinous_m, 100 * want.inlet_transverse_m);
    pt_pelvis best;
    memset(&best, 0, sizeof best);
    double best_err = INFINITY;
    int rc = 0;
    for (int round = 0; round < ROUNDS && best_err > TOL; round++) {
        pt_pelvis cur;
        memset(&cur, 0, sizeof cur);
        for (int b = 0; b < PTT_PELVIS_NBONE && !rc; b++)
            if (!(cur.bone[b] = calloc(1, sizeof(pt_trimesh)))) rc = ptu_fail(err, errsz, PT_ENOMEM, "pelvis: out of memory");
        if (!rc) rc = anat_pelvis_build(&g, &cur, err, errsz);
        if (!rc) rc = pt_anatomy_pelvis_frame(&cur, err, errsz);
        if (rc) {
            pt_anatomy_pelvis_free(&cur);
            break;
        }
        double e = 0;
        for (int i = 0; i < NFIELD; i++) e = fmax(e, err_m(i, *field(&want, i) - *field(&cur.measured, i)));
        /* The measured diameters follow the targets one to one, so correct by this round's error. */
        for (int i = 0; i < NFIELD; i++) *field(&g, i) += *field(&want, i) - *field(&cur.measured, i);
        if (e < best_err) {
            pt_anatomy_pelvis_free(&best);
            best = cur;
            best_err = e;
        } else {
            pt_anatomy_pelvis_free(&cur);
        }
    }
    if (!rc && best_err > ACCEPT)
        rc = ptu_fail(err, errsz, PT_ERANGE, "pelvis: these diameters do not fit together (off by %.1f mm after %d rounds)",
                  1000 * best_err, ROUNDS);
    if (rc) {
        pt_anatomy_pelvis_free(&best);
        return rc;
    }
    *out = best;
    return 0;
}
