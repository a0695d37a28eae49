/* Private to the TLED and implicit sources. */
#ifndef PARTUS_TLED_INTERNAL_H
#define PARTUS_TLED_INTERNAL_H

#include "partus/tled.h"

#include <math.h>

void ptu_tled_errf(char *err, size_t errsz, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* Fills dmask, dvalue, load and nconstrained from the definition's boundary conditions. */
int ptu_tled_compile_bc(pt_tled_model *m, const pt_tled_def *def, char *err, size_t errsz);

/* Deformation gradient of element e at displacements u (3x3 row-major) and the four corner
 * gradients g (4 x 3). */
void ptu_tled_element_F(const pt_tled_model *m, int e, const double *u, double X[9], double g[4][3]);

/* Volume ratio J = det F of element e at displacements u. */
double ptu_tled_element_J(const pt_tled_model *m, int e, const double *u);

/* An upper bound of the largest eigenvalue of C = F^T F, and det F, of the n elements from e0 at
 * displacements u, vectorised. J is ptu_det3 of ptu_tled_element_F's gradient, to the last bit;
 * the bound is not below the largest eigenvalue computed from that gradient. */
void ptu_tled_stretch_bound_block(const pt_tled_model *m, const double *u, int e0, int n, double *bound, double *J);

/* Declares X00..X22, the deformation gradient F = I + sum_a (u_a - u_3) (dh_a/dX)^T of element e,
 * and its determinant J (ptu_det3's formula, to the last bit), in the element loops that name
 * u, en (the corners), g (dh/dX), ne and e. Written out: the vectoriser handles a loop nest with
 * one inner loop at most. */
#define PT_TLED_CORNER(a)                                                                          \
    do {                                                                                         \
        int na = en[(a) * ne + e];                                                               \
        double dx = u[3 * na] - u3x, dy = u[3 * na + 1] - u3y, dz = u[3 * na + 2] - u3z;         \
        double gx = g[(3 * (a)) * ne + e], gy = g[(3 * (a) + 1) * ne + e], gz = g[(3 * (a) + 2) * ne + e]; \
        X00 += dx * gx, X01 += dx * gy, X02 += dx * gz;                                          \
        X10 += dy * gx, X11 += dy * gy, X12 += dy * gz;                                          \
        X20 += dz * gx, X21 += dz * gy, X22 += dz * gz;                                          \
    } while (0)
#define PT_TLED_GRADIENT()                                                                         \
    int n3 = en[3 * ne + e];                                                                     \
    double u3x = u[3 * n3], u3y = u[3 * n3 + 1], u3z = u[3 * n3 + 2];                            \
    double X00 = 1, X01 = 0, X02 = 0, X10 = 0, X11 = 1, X12 = 0, X20 = 0, X21 = 0, X22 = 1;     \
    PT_TLED_CORNER(0);                                                                           \
    PT_TLED_CORNER(1);                                                                           \
    PT_TLED_CORNER(2);                                                                           \
    const double J = X00 * (X11 * X22 - X12 * X21) - X01 * (X10 * X22 - X12 * X20) + X02 * (X10 * X21 - X11 * X20)

/* The isochoric Neo-Hookean energy mu/2 (J^-2/3 I1 - 3) is singular at J = 0. Below this volume
 * ratio J^-2/3 is continued by its tangent line, so the energy stays C1 and its force bounded
 * through J = 0: an element crushed flat or through itself (between a fetal head and bone)
 * pushes back out instead of stopping the step. */
#define PTU_TLED_J_ISO 0.2

/* det X of a row-major 3x3 matrix: J of a deformation gradient. */
static inline double ptu_det3(const double X[9])
{
    return X[0] * (X[4] * X[8] - X[5] * X[7]) - X[1] * (X[3] * X[8] - X[5] * X[6]) + X[2] * (X[3] * X[7] - X[4] * X[6]);
}

/* J^-2/3 as continued below PTU_TLED_J_ISO, for J < PTU_TLED_J_ISO. */
static inline double ptu_tled_iso_factor_low(double J)
{
    double c = cbrt(PTU_TLED_J_ISO);
    return (5.0 - 2.0 * J / PTU_TLED_J_ISO) / (3.0 * c * c);
}

/* Element nodal forces fe for displacements u. Call from inside a parallel region (it is an
 * orphaned omp for ending in a barrier); adds the number of elements with a non-finite J to
 * *nonfinite and, unless inverted is NULL, of those with J <= min_jacobian (inverted, given
 * finite restoring forces) to *inverted (both shared, set to 0 before the region). pn (nnode)
 * receives the nodal pressures of the average nodal pressure element (unused by the linear one). */
void ptu_tled_elements(const pt_tled_model *m, const double *u, double *fe, double *pn, int *nonfinite,
                       int *inverted);
/* J_n - 1 of node n at displacements u: the volume change of the quarter-elements around it
 * over their reference volume (the average nodal pressure element's volumetric strain). */
double ptu_tled_nodal_dilatation(const pt_tled_model *m, const double *u, int n);

/* The element tangent of pt_tled_element_tangent; with pbar, for the average nodal pressure
 * element: its volumetric stress is pbar J C^-1 with pbar held (the nodal part is apart). */
int ptu_tled_element_tangent_p(const pt_tled_model *m, int e, const double *u, const double *pbar, double K[144]);

/* The nodes of the elements around node n (n itself among them) into nodes; their count, or -1
 * past cap. */
int ptu_tled_patch(const pt_tled_model *m, int n, int *nodes, int cap);

/* dJ_n/du of node n at displacements u over its patch (nodes, np from ptu_tled_patch) into grad
 * (3 np). Returns 0, or -1 when an element around n is inverted. */
int ptu_tled_nodal_gradient(const pt_tled_model *m, int n, const double *u, const int *nodes, int np, double *grad);

/* Sum of the element forces on node n, in the fixed slot order. */
void ptu_tled_gather(const pt_tled_model *m, const double *fe, int n, double f[3]);

#endif
