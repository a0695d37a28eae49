/* The TLED element kernel: deformation gradient, Neo-Hookean stress and element nodal forces
 * for blocks of elements in structure-of-arrays form, then the fixed-order nodal gather. */
#include "partus/tled.h"
#include "tled_internal.h"

#include <math.h>

/* Elements per block: the block's intermediate values stay in L1. */
#define BLK 128

/* Both loops vectorise (omp simd); the clones pick the widest vector unit at load time. The
 * same operations run in every lane and in the scalar remainder (no contraction: ISO C mode
 * compiles with -ffp-contract=off), so results do not depend on where a block starts.
 * pn (nnode nodal pressures) selects the average nodal pressure element: the volumetric
 * stress is then the mean of the corners' pressures instead of K (J - 1). anp is a constant
 * in each caller, so each element formulation gets its own loop. */
static inline __attribute__((always_inline)) int element_block_impl(const pt_tled_model *m, const double *restrict u,
                                                                    const double *restrict pn, double *restrict fe,
                                                                    int e0, int n, int *restrict inverted,
                                                                    const int anp)
{
    const int ne = m->nelem;
    const int *restrict en = m->elem;
    const double *restrict g = m->dhdx;
    const double *restrict vol = m->vol;
    const double mu = m->material.shear, K = m->material.bulk, jmin = m->min_jacobian;
    /* Per element: F, J, the isochoric factor g = J^-2/3 and -3/2 dg/dJ = J^-5/3 (both as
     * continued below PTU_TLED_J_ISO). */
    double Xb[9][BLK], Jb[BLK], pb[BLK], qb[BLK];

#pragma omp simd
    for (int k = 0; k < n; k++) {
        int e = e0 + k;
        PT_TLED_GRADIENT();
        /* J^(1/3) by three Halley steps from the tangent at 1: full precision for J in [0.5, 2];
         * other J are redone below with cbrt. */
        double y = 1.0 + (J - 1.0) / 3.0, y3;
        y3 = y * y * y, y = y * (y3 + 2.0 * J) / (2.0 * y3 + J);
        y3 = y * y * y, y = y * (y3 + 2.0 * J) / (2.0 * y3 + J);
        y3 = y * y * y, y = y * (y3 + 2.0 * J) / (2.0 * y3 + J);
        pb[k] = 1.0 / (y * y);
        qb[k] = pb[k] / J;
        Jb[k] = J;
        Xb[0][k] = X00, Xb[1][k] = X01, Xb[2][k] = X02;
        Xb[3][k] = X10, Xb[4][k] = X11, Xb[5][k] = X12;
        Xb[6][k] = X20, Xb[7][k] = X21, Xb[8][k] = X22;
    }
    int bad = 0;
    for (int k = 0; k < n; k++) {
        double J = Jb[k];
        if (!isfinite(J)) {
            bad++;
            /* Keep the arithmetic finite; the caller discards this evaluation. */
            Jb[k] = 1.0;
            pb[k] = qb[k] = 1.0;
            continue;
        }
        *inverted += !(J > jmin);
        if (J < PTU_TLED_J_ISO) {
            pb[k] = ptu_tled_iso_factor_low(J);
            qb[k] = ptu_tled_iso_factor_low(PTU_TLED_J_ISO) / PTU_TLED_J_ISO;
        } else if (J < 0.5 || J > 2.0) {
            double c = cbrt(J);
            pb[k] = 1.0 / (c * c);
            qb[k] = pb[k] / J;
        }
    }
#pragma omp simd
    for (int k = 0; k < n; k++) {
        int e = e0 + k;
        double X00 = Xb[0][k], X01 = Xb[1][k], X02 = Xb[2][k];
        double X10 = Xb[3][k], X11 = Xb[4][k], X12 = Xb[5][k];
        double X20 = Xb[6][k], X21 = Xb[7][k], X22 = Xb[8][k];
        double J = Jb[k];
        /* P = a F + c cof(F), the Neo-Hookean stress in first Piola-Kirchhoff form (F S = a F +
         * (b / J) cof F with cof F = J F^-T): finite through J = 0, where the volumetric part
         * K (J - 1) cof F pushes an inverted element back out. The isochoric part's J^-5/3 is
         * -3/2 d(J^-2/3)/dJ; below PTU_TLED_J_ISO, -3/2 the slope of the tangent line there. */
        double trC = X00 * X00 + X01 * X01 + X02 * X02 + X10 * X10 + X11 * X11 + X12 * X12 + X20 * X20 +
                     X21 * X21 + X22 * X22;
        double V = vol[e];
        double a = V * mu * pb[k];
        double c;
        if (anp) {
            double p = 0.25 * (pn[en[e]] + pn[en[ne + e]] + pn[en[2 * ne + e]] + pn[en[3 * ne + e]]);
            c = V * p - V * mu * qb[k] * trC / 3.0;
        } else {
            c = V * K * (J - 1.0) - V * mu * qb[k] * trC / 3.0;
        }
        double P00 = a * X00 + c * (X11 * X22 - X12 * X21);
        double P01 = a * X01 + c * (X12 * X20 - X10 * X22);
        double P02 = a * X02 + c * (X10 * X21 - X11 * X20);
        double P10 = a * X10 + c * (X02 * X21 - X01 * X22);
        double P11 = a * X11 + c * (X00 * X22 - X02 * X20);
        double P12 = a * X12 + c * (X01 * X20 - X00 * X21);
        double P20 = a * X20 + c * (X01 * X12 - X02 * X11);
        double P21 = a * X21 + c * (X02 * X10 - X00 * X12);
        double P22 = a * X22 + c * (X00 * X11 - X01 * X10);
        /* f_a = P grad h_a; corner 3 takes minus the sum */
        double sx = 0, sy = 0, sz = 0;
#define PT_TLED_FORCE(c)                                                                           \
    do {                                                                                         \
        double gx = g[(3 * (c)) * ne + e], gy = g[(3 * (c) + 1) * ne + e], gz = g[(3 * (c) + 2) * ne + e]; \
        double fx = P00 * gx + P01 * gy + P02 * gz;                                              \
        double fy = P10 * gx + P11 * gy + P12 * gz;                                              \
        double fz = P20 * gx + P21 * gy + P22 * gz;                                              \
        fe[3 * ((c) * ne + e)] = fx;                                                             \
        fe[3 * ((c) * ne + e) + 1] = fy;                                                         \
        fe[3 * ((c) * ne + e) + 2] = fz;                                                         \
        sx += fx, sy += fy, sz += fz;                                                            \
    } while (0)
        PT_TLED_FORCE(0);
        PT_TLED_FORCE(1);
        PT_TLED_FORCE(2);
#undef PT_TLED_FORCE
        fe[3 * (3 * ne + e)] = -sx;
        fe[3 * (3 * ne + e) + 1] = -sy;
        fe[3 * (3 * ne + e) + 2] = -sz;
    }
    return bad;
}

__attribute__((target_clones("avx512f", "avx2", "default"))) static int
element_block(const pt_tled_model *m, const double *restrict u, double *restrict fe, int e0, int n,
              int *restrict inverted)
{
    return element_block_impl(m, u, NULL, fe, e0, n, inverted, 0);
}

__attribute__((target_clones("avx512f", "avx2", "default"))) static int
element_block_anp(const pt_tled_model *m, const double *restrict u, const double *restrict pn, double *restrict fe,
                  int e0, int n, int *restrict inverted)
{
    return element_block_impl(m, u, pn, fe, e0, n, inverted, 1);
}

/* V_e (J_e - 1) / 4 of every element into the x component of each of its four slots in fe, for
 * the nodal gather (J - 1 rather than J keeps the small changes exact near J = 1). */
__attribute__((target_clones("avx512f", "avx2", "default"))) static void
volume_block(const pt_tled_model *m, const double *restrict u, double *restrict fe, int e0, int n)
{
    const int ne = m->nelem;
    const int *restrict en = m->elem;
    const double *restrict g = m->dhdx;
    const double *restrict vol = m->vol;
#pragma omp simd
    for (int k = 0; k < n; k++) {
        int e = e0 + k;
        PT_TLED_GRADIENT();
        double q = 0.25 * vol[e] * (J - 1.0);
        fe[3 * e] = q;
        fe[3 * (ne + e)] = q;
        fe[3 * (2 * ne + e)] = q;
        fe[3 * (3 * ne + e)] = q;
    }
}

void ptu_tled_elements(const pt_tled_model *m, const double *u, double *fe, double *pn, int *nonfinite,
                       int *inverted)
{
    int mine = 0, flat = 0;
    int nblk = (m->nelem + BLK - 1) / BLK;
    if (m->element == PTT_TLED_ANP) {
#pragma omp for schedule(static)
        for (int b = 0; b < nblk; b++) {
            int e0 = b * BLK;
            volume_block(m, u, fe, e0, m->nelem - e0 < BLK ? m->nelem - e0 : BLK);
        }
        const double K = m->material.bulk;
#pragma omp for schedule(static)
        for (int n = 0; n < m->nnode; n++) {
            double dv = 0;
            for (int s = m->slot_ptr[n]; s < m->slot_ptr[n + 1]; s++) dv += fe[m->slot[s]];
            pn[n] = K * dv / m->nodal_vol[n];
        }
    }
#pragma omp for schedule(static) nowait
    for (int b = 0; b < nblk; b++) {
        int e0 = b * BLK;
        int n = m->nelem - e0 < BLK ? m->nelem - e0 : BLK;
        mine += m->element == PTT_TLED_ANP ? element_block_anp(m, u, pn, fe, e0, n, &flat)
                                           : element_block(m, u, fe, e0, n, &flat);
    }
    /* Integer sums: the same in any order. */
    if (mine) {
#pragma omp atomic
        *nonfinite += mine;
    }
    if (flat && inverted) {
#pragma omp atomic
        *inverted += flat;
    }
#pragma omp barrier
}

void ptu_tled_gather(const pt_tled_model *m, const double *fe, int n, double f[3])
{
    double fx = 0, fy = 0, fz = 0;
    for (int s = m->slot_ptr[n]; s < m->slot_ptr[n + 1]; s++) {
        int o = m->slot[s];
        fx += fe[o];
        fy += fe[o + 1];
        fz += fe[o + 2];
    }
    f[0] = fx, f[1] = fy, f[2] = fz;
}

int pt_tled_internal_forces(const pt_tled_model *m, const double *u, double *fe, double *f_int)
{
    int nonfinite = 0, inverted = 0;
#pragma omp parallel if (m->nelem >= m->parallel_min_elems)
    {
        /* The pressures are consumed before the gather overwrites f_int. */
        ptu_tled_elements(m, u, fe, f_int, &nonfinite, &inverted);
#pragma omp for schedule(static)
        for (int n = 0; n < m->nnode; n++) ptu_tled_gather(m, fe, n, f_int + 3 * n);
    }
    return nonfinite + inverted;
}
