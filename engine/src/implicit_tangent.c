/* The consistent tangent of the TLED element forces f_a = V X S grad h_a for the
 * Neo-Hookean material: material part X (C : dE) X-contracted, geometric part grad h_a S grad h_b;
 * and the nodal volumetric part of the average nodal pressure element. */
#include "partus/tled.h"
#include "tled_internal.h"

#include <math.h>

static double ddot9(const double A[9], const double B[9])
{
    double s = 0;
    for (int k = 0; k < 9; k++) s += A[k] * B[k];
    return s;
}

/* out = A B A for symmetric A and B (3x3 row-major). */
static void sandwich(const double A[9], const double B[9], double out[9])
{
    double T[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) T[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) out[3 * i + j] = T[3 * i] * A[j] + T[3 * i + 1] * A[3 + j] + T[3 * i + 2] * A[6 + j];
}

int ptu_tled_element_tangent_p(const pt_tled_model *m, int e, const double *u, const double *pbar, double K[144])
{
    double X[9], g[4][3];
    ptu_tled_element_F(m, e, u, X, g);
    double J = ptu_det3(X);
    if (!(J > m->min_jacobian) || !isfinite(J)) return -1;
    double C[9], Ci[9], S[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) C[3 * i + j] = X[i] * X[j] + X[3 + i] * X[3 + j] + X[6 + i] * X[6 + j];
    double iJ2 = 1.0 / (J * J);
    Ci[0] = (C[4] * C[8] - C[5] * C[7]) * iJ2;
    Ci[1] = (C[2] * C[7] - C[1] * C[8]) * iJ2;
    Ci[2] = (C[1] * C[5] - C[2] * C[4]) * iJ2;
    Ci[4] = (C[0] * C[8] - C[2] * C[6]) * iJ2;
    Ci[5] = (C[2] * C[3] - C[0] * C[5]) * iJ2;
    Ci[8] = (C[0] * C[4] - C[1] * C[3]) * iJ2;
    Ci[3] = Ci[1], Ci[6] = Ci[2], Ci[7] = Ci[5];
    const double mu = m->material.shear, V = m->vol[e];
    const double a = pow(J, -2.0 / 3.0), I1 = C[0] + C[4] + C[8];
    /* The volumetric stress p J C^-1 with p = K (J - 1) and dp/dJ = K, or with the given p held. */
    const double p = pbar ? *pbar : m->material.bulk * (J - 1.0), Kb = pbar ? 0.0 : m->material.bulk;
    for (int q = 0; q < 9; q++) S[q] = (p * J - mu * a * I1 / 3.0) * Ci[q] + (q % 4 == 0 ? mu * a : 0.0);
    for (int b = 0; b < 4; b++) {
        for (int k = 0; k < 3; k++) {
            /* dC for a unit displacement of corner b along k, and dS = (1/2) CC : dC with
             * CC : E = 2 mu a [ -I (Ci:E)/3 + I1/9 Ci (Ci:E) - Ci tr(E)/3 + I1/3 Ci E Ci ]
             *        + Kb J^2 Ci (Ci:E) + p [ J Ci (Ci:E) - 2 J Ci E Ci ]. */
            double E[9];
            for (int l = 0; l < 3; l++)
                for (int n = 0; n < 3; n++) E[3 * l + n] = X[3 * k + l] * g[b][n] + X[3 * k + n] * g[b][l];
            double cie = ddot9(Ci, E), tre = E[0] + E[4] + E[8], CEC[9], dS[9];
            sandwich(Ci, E, CEC);
            for (int q = 0; q < 9; q++) {
                double iso = (q % 4 == 0 ? -cie / 3.0 : 0.0) + I1 / 9.0 * Ci[q] * cie - Ci[q] * tre / 3.0 + I1 / 3.0 * CEC[q];
                double volp = Kb * J * J * Ci[q] * cie + p * (J * Ci[q] * cie - 2.0 * J * CEC[q]);
                dS[q] = 0.5 * (2.0 * mu * a * iso + volp);
            }
            for (int c = 0; c < 4; c++) {
                double gsg = 0;
                for (int r = 0; r < 3; r++)
                    for (int q = 0; q < 3; q++) gsg += g[c][r] * S[3 * r + q] * g[b][q];
                /* (dS grad h_c) then X times it */
                double t[3];
                for (int r = 0; r < 3; r++) t[r] = dS[3 * r] * g[c][0] + dS[3 * r + 1] * g[c][1] + dS[3 * r + 2] * g[c][2];
                for (int i = 0; i < 3; i++) {
                    double mat = X[3 * i] * t[0] + X[3 * i + 1] * t[1] + X[3 * i + 2] * t[2];
                    K[(3 * c + i) * 12 + 3 * b + k] = V * (mat + (i == k ? gsg : 0.0));
                }
            }
        }
    }
    return 0;
}

int pt_tled_element_tangent(const pt_tled_model *m, int e, const double *u, double K[144])
{
    return ptu_tled_element_tangent_p(m, e, u, NULL, K);
}

int ptu_tled_patch(const pt_tled_model *m, int n, int *nodes, int cap)
{
    int np = 0;
    for (int s = m->slot_ptr[n]; s < m->slot_ptr[n + 1]; s++) {
        int e = (m->slot[s] / 3) % m->nelem;
        for (int a = 0; a < 4; a++) {
            int v = m->elem[a * m->nelem + e], k = 0;
            while (k < np && nodes[k] != v) k++;
            if (k < np) continue;
            if (np == cap) return -1;
            nodes[np++] = v;
        }
    }
    return np;
}

/* dJ_e/du_b = J_e X^-T grad h_b = cof(X) grad h_b, weighted by V_e / (4 V_n). */
int ptu_tled_nodal_gradient(const pt_tled_model *m, int n, const double *u, const int *nodes, int np, double *grad)
{
    for (int k = 0; k < 3 * np; k++) grad[k] = 0;
    for (int s = m->slot_ptr[n]; s < m->slot_ptr[n + 1]; s++) {
        int e = (m->slot[s] / 3) % m->nelem;
        double X[9], g[4][3], cof[9];
        ptu_tled_element_F(m, e, u, X, g);
        cof[0] = X[4] * X[8] - X[5] * X[7], cof[1] = X[5] * X[6] - X[3] * X[8], cof[2] = X[3] * X[7] - X[4] * X[6];
        cof[3] = X[2] * X[7] - X[1] * X[8], cof[4] = X[0] * X[8] - X[2] * X[6], cof[5] = X[1] * X[6] - X[0] * X[7];
        cof[6] = X[1] * X[5] - X[2] * X[4], cof[7] = X[2] * X[3] - X[0] * X[5], cof[8] = X[0] * X[4] - X[1] * X[3];
        double J = X[0] * cof[0] + X[1] * cof[1] + X[2] * cof[2];
        if (!(J > m->min_jacobian) || !isfinite(J)) return -1;
        double w = 0.25 * m->vol[e] / m->nodal_vol[n];
        for (int b = 0; b < 4; b++) {
            int v = m->elem[b * m->nelem + e], k = 0;
            while (nodes[k] != v) k++;
            for (int i = 0; i < 3; i++)
                grad[3 * k + i] += w * (cof[3 * i] * g[b][0] + cof[3 * i + 1] * g[b][1] + cof[3 * i + 2] * g[b][2]);
        }
    }
    return 0;
}
