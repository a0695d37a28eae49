/* Energies, the Neo-Hookean stress as a plain function and per-element deformation gradients
 * (used by the implicit solver, the tests and diagnostics; the step uses tled_forces.c). */
#include "partus/tled.h"
#include "tled_internal.h"

#include <math.h>

void ptu_tled_element_F(const pt_tled_model *m, int e, const double *u, double X[9], double g[4][3])
{
    const int ne = m->nelem;
    for (int i = 0; i < 3; i++) {
        g[3][i] = 0;
        for (int a = 0; a < 3; a++) {
            g[a][i] = m->dhdx[(3 * a + i) * ne + e];
            g[3][i] -= g[a][i];
        }
    }
    for (int k = 0; k < 9; k++) X[k] = (k % 4 == 0) ? 1.0 : 0.0;
    int n3 = m->elem[3 * ne + e];
    for (int a = 0; a < 3; a++) {
        int na = m->elem[a * ne + e];
        for (int i = 0; i < 3; i++) {
            double d = u[3 * na + i] - u[3 * n3 + i];
            for (int j = 0; j < 3; j++) X[3 * i + j] += d * g[a][j];
        }
    }
}

/* Static, called through the plain function below: a clone set that is not called in its own
 * file gets no resolver from clang. */
__attribute__((target_clones("avx512f", "avx2", "default"))) static void
stretch_bound_block(const pt_tled_model *m, const double *restrict u, int e0, int n, double *restrict bound,
                    double *restrict Jout)
{
    const int ne = m->nelem;
    const int *restrict en = m->elem;
    const double *restrict g = m->dhdx;
#pragma omp simd
    for (int k = 0; k < n; k++) {
        int e = e0 + k;
        PT_TLED_GRADIENT();
        double c00 = X00 * X00 + X10 * X10 + X20 * X20, c11 = X01 * X01 + X11 * X11 + X21 * X21;
        double c22 = X02 * X02 + X12 * X12 + X22 * X22, c01 = X00 * X01 + X10 * X11 + X20 * X21;
        double c02 = X00 * X02 + X10 * X12 + X20 * X22, c12 = X01 * X02 + X11 * X12 + X21 * X22;
        /* The eigenvalues of a symmetric 3x3 matrix lie within sqrt(2/3) |dev C| of their mean
         * (Laguerre-Samuelson); the margin covers the rounding of both sides. */
        double q = (c00 + c11 + c22) / 3.0, a = c00 - q, b = c11 - q, c = c22 - q;
        double dev2 = a * a + b * b + c * c + 2.0 * (c01 * c01 + c02 * c02 + c12 * c12);
        bound[k] = (q + sqrt(dev2 * (2.0 / 3.0))) * (1.0 + 1e-12) + 1e-12;
        Jout[k] = J;
    }
}

void ptu_tled_stretch_bound_block(const pt_tled_model *m, const double *u, int e0, int n, double *bound, double *J)
{
    stretch_bound_block(m, u, e0, n, bound, J);
}

double ptu_tled_element_J(const pt_tled_model *m, int e, const double *u)
{
    double X[9], g[4][3];
    ptu_tled_element_F(m, e, u, X, g);
    return ptu_det3(X);
}

void pt_tled_pk2(const pt_tled_material *mat, const double X[9], double S[9])
{
    double C[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) C[3 * i + j] = X[i] * X[j] + X[3 + i] * X[3 + j] + X[6 + i] * X[6 + j];
    double J = ptu_det3(X);
    double Ci[9];
    double iJ2 = 1.0 / (J * J);
    Ci[0] = (C[4] * C[8] - C[5] * C[7]) * iJ2;
    Ci[1] = (C[2] * C[7] - C[1] * C[8]) * iJ2;
    Ci[2] = (C[1] * C[5] - C[2] * C[4]) * iJ2;
    Ci[4] = (C[0] * C[8] - C[2] * C[6]) * iJ2;
    Ci[5] = (C[2] * C[3] - C[0] * C[5]) * iJ2;
    Ci[8] = (C[0] * C[4] - C[1] * C[3]) * iJ2;
    Ci[3] = Ci[1], Ci[6] = Ci[2], Ci[7] = Ci[5];
    double a = mat->shear * pow(J, -2.0 / 3.0);
    double b = mat->bulk * J * (J - 1.0) - a * (C[0] + C[4] + C[8]) / 3.0;
    for (int k = 0; k < 9; k++) S[k] = b * Ci[k] + (k % 4 == 0 ? a : 0.0);
}

double ptu_tled_nodal_dilatation(const pt_tled_model *m, const double *u, int n)
{
    double dv = 0;
    for (int s = m->slot_ptr[n]; s < m->slot_ptr[n + 1]; s++) {
        int e = (m->slot[s] / 3) % m->nelem;
        double X[9], g[4][3];
        ptu_tled_element_F(m, e, u, X, g);
        dv += 0.25 * m->vol[e] * (ptu_det3(X) - 1.0);
    }
    return dv / m->nodal_vol[n];
}

double pt_tled_strain_energy(const pt_tled_model *m, const double *u)
{
    double w = 0;
    const double mu = m->material.shear, K = m->material.bulk;
    const int anp = m->element == PTT_TLED_ANP;
    /* Serial sums in element and node order: the same value for any thread count. */
    for (int e = 0; e < m->nelem; e++) {
        double X[9], g[4][3];
        ptu_tled_element_F(m, e, u, X, g);
        double J = ptu_det3(X);
        double I1 = 0;
        for (int k = 0; k < 9; k++) I1 += X[k] * X[k];
        double iso = J < PTU_TLED_J_ISO ? ptu_tled_iso_factor_low(J) : pow(J, -2.0 / 3.0);
        w += m->vol[e] * (0.5 * mu * (iso * I1 - 3.0) + (anp ? 0.0 : 0.5 * K * (J - 1.0) * (J - 1.0)));
    }
    for (int n = 0; n < m->nnode && anp; n++) {
        double d = ptu_tled_nodal_dilatation(m, u, n);
        w += m->nodal_vol[n] * 0.5 * K * d * d;
    }
    return w;
}

void pt_tled_energy(const pt_tled_model *m, const pt_tled_state *s, double *kinetic, double *strain)
{
    double k = 0;
    if (s->h > 0) {
        for (int n = 0; n < m->nnode; n++) {
            double v2 = 0;
            for (int i = 0; i < 3; i++) {
                double v = (s->u[3 * n + i] - s->u_prev[3 * n + i]) / s->h;
                v2 += v * v;
            }
            k += 0.5 * m->mass[n] * v2;
        }
    }
    *kinetic = k;
    *strain = pt_tled_strain_energy(m, s->u);
}
