/* Swept tubes for the procedural bones (see anatomy_mesh.h). */
#include <math.h>
#include <stdlib.h>

#include "anatomy_mesh.h"

/* Catmull-Rom weights of the four points around segment (1, 2) at u, and of its derivative. */
static void cr_weights(double u, double w[4], double dw[4])
{
    double u2 = u * u, u3 = u2 * u;
    w[0] = 0.5 * (-u3 + 2 * u2 - u);
    w[1] = 0.5 * (3 * u3 - 5 * u2 + 2);
    w[2] = 0.5 * (-3 * u3 + 4 * u2 + u);
    w[3] = 0.5 * (u3 - u2);
    dw[0] = 0.5 * (-3 * u2 + 4 * u - 1);
    dw[1] = 0.5 * (9 * u2 - 10 * u);
    dw[2] = 0.5 * (-9 * u2 + 8 * u + 1);
    dw[3] = 0.5 * (3 * u2 - 2 * u);
}

static double sgnpow(double v, double e) { return v < 0 ? -pow(-v, e) : pow(v, e); }

static pt_vec3 mix(const anat_section *q[4], const double w[4], int field)
{
    pt_vec3 r = ptu_v3(0, 0, 0);
    for (int k = 0; k < 4; k++) {
        pt_vec3 v = field == 0 ? q[k]->p : field == 1 ? q[k]->din : q[k]->m;
        r = ptu_v3_madd(r, v, w[k]);
    }
    return r;
}

int anat_sweep(anat_builder *out, const anat_section *cs, int ncs, int closed, int nsamp, int nring, double e)
{
    if (ncs < 2 || nring < 3) return -1;
    int nseg = closed ? ncs : ncs - 1;
    double total = 0, *len = malloc((size_t)nseg * sizeof *len);
    int *per = malloc((size_t)nseg * sizeof *per);
    if (!len || !per) {
        free(len);
        free(per);
        return -1;
    }
    for (int i = 0; i < nseg; i++) total += len[i] = ptu_v3_norm(ptu_v3_sub(cs[(i + 1) % ncs].p, cs[i].p));
    int nr = 0;
    for (int i = 0; i < nseg; i++) nr += per[i] = len[i] / total * nsamp < 2 ? 2 : (int)lround(len[i] / total * nsamp);
    if (!closed) nr++;
    anat_builder b = {0};
    double prev = 0;
    for (int i = 0, r = 0; i < nseg; i++)
        for (int j = 0; j < per[i] + (!closed && i == nseg - 1); j++, r++) {
            double u = (double)j / per[i], w[4], dw[4];
            const anat_section *q[4];
            for (int k = 0; k < 4; k++) {
                int idx = i - 1 + k;
                idx = closed ? (idx + ncs) % ncs : idx < 0 ? 0 : idx >= ncs ? ncs - 1 : idx;
                q[k] = cs + idx;
            }
            cr_weights(u, w, dw);
            pt_vec3 p = mix(q, w, 0), t = ptu_v3_normalize(mix(q, dw, 0));
            pt_vec3 din = mix(q, w, 1), m = mix(q, w, 2);
            double a1 = 0, a2 = 0;
            for (int k = 0; k < 4; k++) a1 += w[k] * q[k]->a1, a2 += w[k] * q[k]->a2;
            a1 = fmax(a1, 1e-4);
            a2 = fmax(a2, 1e-4);
            m = ptu_v3_normalize(ptu_v3_madd(m, t, -ptu_v3_dot(m, t)));
            pt_vec3 n = ptu_v3_cross(t, m);
            din = ptu_v3_normalize(ptu_v3_madd(din, t, -ptu_v3_dot(din, t)));
            /* Ring point 0 is the section's extreme along din (exact for an ellipse, and for any e
             * when din = -m), placed on p: p is a vertex and the ring moves smoothly along the tube. */
            double ps = atan2(a2 * ptu_v3_dot(din, n), a1 * ptu_v3_dot(din, m));
            if (r > 0) ps = prev + remainder(ps - prev, 2 * PT_PI);
            prev = ps;
            pt_vec3 c = ptu_v3_sub(p, ptu_v3_add(ptu_v3_scale(m, a1 * sgnpow(cos(ps), e)), ptu_v3_scale(n, a2 * sgnpow(sin(ps), e))));
            for (int k = 0; k < nring; k++) {
                double ph = ps + 2 * PT_PI * k / nring;
                anat_add_vert(&b, ptu_v3_add(c, ptu_v3_add(ptu_v3_scale(m, a1 * sgnpow(cos(ph), e)),
                                                          ptu_v3_scale(n, a2 * sgnpow(sin(ph), e)))));
            }
        }
    free(len);
    free(per);
    int rings = closed ? nr : nr - 1;
    for (int r = 0; r < rings; r++) {
        int r2 = (r + 1) % nr;
        for (int k = 0; k < nring; k++) {
            int k2 = (k + 1) % nring;
            anat_add_tri(&b, r * nring + k, r * nring + k2, r2 * nring + k2);
            anat_add_tri(&b, r * nring + k, r2 * nring + k2, r2 * nring + k);
        }
    }
    if (!closed)
        for (int end = 0; end < 2; end++) {
            int r = end ? nr - 1 : 0;
            pt_vec3 c = ptu_v3(0, 0, 0);
            for (int k = 0; k < nring; k++) c = ptu_v3_add(c, ptu_v3_load(b.v + 3 * (r * nring + k)));
            int ci = anat_add_vert(&b, ptu_v3_scale(c, 1.0 / nring));
            for (int k = 0; k < nring; k++) {
                int k2 = (k + 1) % nring;
                if (end) anat_add_tri(&b, ci, r * nring + k, r * nring + k2);
                else anat_add_tri(&b, ci, r * nring + k2, r * nring + k);
            }
        }
    if (b.failed) {
        anat_builder_free(&b);
        return -1;
    }
    /* Outward: flip every triangle when the enclosed volume comes out negative. */
    double vol = 0;
    for (int f = 0; f < b.nt; f++) {
        pt_vec3 p0 = ptu_v3_load(b.v + 3 * b.t[3 * f]), p1 = ptu_v3_load(b.v + 3 * b.t[3 * f + 1]),
                p2 = ptu_v3_load(b.v + 3 * b.t[3 * f + 2]);
        vol += ptu_v3_dot(p0, ptu_v3_cross(p1, p2));
    }
    if (vol < 0)
        for (int f = 0; f < b.nt; f++) {
            int s = b.t[3 * f + 1];
            b.t[3 * f + 1] = b.t[3 * f + 2];
            b.t[3 * f + 2] = s;
        }
    anat_append(out, &b);
    anat_builder_free(&b);
    return out->failed ? -1 : 0;
}
