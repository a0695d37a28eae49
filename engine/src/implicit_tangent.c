/* The consistent tangent of the TLED element forces f_a = V X S grad h_a for the
 * Neo-Hookean material: material part X (C : dE) X-contracted, geometric part grad h_a S grad h_b. */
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

int pt_tled_element_tangent(const pt_tled_model *m, int e, const double *u, double K[144])
{
    double X[9], g[4][3];
    ptu_tled_element_F(m, e, u, X, g);
    double J = X[0] * (X[4] * X[8] - X[5] * X[7]) - X[1] * (X[3] * X[8] - X[5] * X[6]) + X[2] * (X[3] * X[7] - X[4] * X[6]);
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
    pt_tled_pk2(&m->material, X, S);
    const double mu = m->material.shear, Kb = m->material.bulk, V = m->vol[e];
    const double a = pow(J, -2.0 / 3.0), I1 = C[0] + C[4] + C[8];
    for (int b = 0; b < 4; b++) {
        for (int k = 0; k < 3; k++) {
            /* dC for a unit displacement of corner b along k, and dS = (1/2) CC : dC with
             * CC : E = 2 mu a [ -I (Ci:E)/3 + I1/9 Ci (Ci:E) - Ci tr(E)/3 + I1/3 Ci E Ci ]
             *        + K [ (2J - 1) J Ci (Ci:E) - 2 J (J - 1) Ci E Ci ]. */
            double E[9];
            for (int l = 0; l < 3; l++)
                for (int n = 0; n < 3; n++) E[3 * l + n] = X[3 * k + l] * g[b][n] + X[3 * k + n] * g[b][l];
            double cie = ddot9(Ci, E), tre = E[0] + E[4] + E[8], CEC[9], dS[9];
            sandwich(Ci, E, CEC);
            for (int q = 0; q < 9; q++) {
                double iso = (q % 4 == 0 ? -cie / 3.0 : 0.0) + I1 / 9.0 * Ci[q] * cie - Ci[q] * tre / 3.0 + I1 / 3.0 * CEC[q];
                double volp = (2.0 * J - 1.0) * J * Ci[q] * cie - 2.0 * J * (J - 1.0) * CEC[q];
                dS[q] = 0.5 * (2.0 * mu * a * iso + Kb * volp);
            }
            for (int c = 0; c < 4; c++) {
                double gsg = 0;
                for (int p = 0; p < 3; p++)
                    for (int q = 0; q < 3; q++) gsg += g[c][p] * S[3 * p + q] * g[b][q];
                /* (dS grad h_c) then X times it */
                double t[3];
                for (int p = 0; p < 3; p++) t[p] = dS[3 * p] * g[c][0] + dS[3 * p + 1] * g[c][1] + dS[3 * p + 2] * g[c][2];
                for (int i = 0; i < 3; i++) {
                    double mat = X[3 * i] * t[0] + X[3 * i + 1] * t[1] + X[3 * i + 2] * t[2];
                    K[(3 * c + i) * 12 + 3 * b + k] = V * (mat + (i == k ? gsg : 0.0));
                }
            }
        }
    }
    return 0;
}
