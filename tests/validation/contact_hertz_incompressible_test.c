/* The Hertz press of contact_hertz_test.c at nu = 0.47 (the thesis's K = 1 MPa, G = 66 kPa give
 * 0.467), where linear tetrahedra lock: each must keep its own volume, too many constraints for
 * the nodes, and the block comes out stiff (F/Hertz 1.46, 1.21, 1.13 on the meshes below, the
 * error falling only about as 1/n). The average nodal pressure tetrahedron constrains the volume
 * per node instead.
 *
 * What is asserted, against Hertz's F = (4/3) E/(1 - nu^2) sqrt(R) delta^(3/2):
 * - the linear element locks: F/Hertz above 1.1 on every mesh here (the control);
 * - the average nodal pressure element is within 3% of Hertz on every mesh, its error falls with
 *   every refinement and is below a fifth of the linear element's on the same mesh; on the
 *   coarsest mesh (976 elements) it is already below the linear element's on the finest
 *   (22,464), 23 times the elements;
 * - on the finest mesh it is within 2% of Hertz. The budget is the one of contact_hertz_test.c
 *   without most of the discretisation: the finite block (0.8%), large deformation (0.2%), and
 *   the contact edge, which node-wise contact resolves to a node spacing whatever the element.
 * Its error is then mostly those terms, which do not shrink with n, so no rate is fitted: the
 * changes between these meshes (0.5%) are below the block's size effect. */
#include "hertz_press.h"

static void nodal_pressure_removes_locking(void)
{
    const double L = 100 * A_REF, NU47 = 0.47;
    enum { NM = 3 };
    const int nc[NM] = {2, 4, 6};
    const solid sd[2] = {{NU47, PTT_TLED_LINEAR}, {NU47, PTT_TLED_ANP}};
    const char *name[2] = {"linear", "anp"};
    const double FH = hertz_force_nu(NU47, DEPTH);
    double err[2][NM];
    printf("Rigid sphere into a Neo-Hookean block: R = %.0f mm, delta = %.2f mm, G = %.0f kPa, nu = %.2f, block %.0f a\n",
           1000 * RAD, 1000 * DEPTH, SHEAR / 1000, NU47, L / A_REF);
    printf("Hertz: F = %.5f N\n%8s %4s %9s %11s %10s %9s %7s\n", FH, "element", "n", "elements", "F N", "F/Hertz",
           "base/F", "nodes");
    for (int k = 0; k < 2; k++) {
        double seed = sqrt(2 * RAD * DEPTH - DEPTH * DEPTH);
        for (int i = 0; i < NM; i++) {
            press_result r = press_with(&sd[k], nc[i], A_REF, L, DEPTH, seed);
            seed = r.radius;
            err[k][i] = r.force / FH - 1;
            printf("%8s %4d %9d %11.5f %10.4f %9.5f %7d\n", name[k], nc[i], r.nelem, r.force, r.force / FH,
                   r.base / r.force, r.nodes);
            CHECK_REL(r.base, r.force, 1e-3);
            fflush(stdout);
        }
    }
    for (int i = 0; i < NM; i++) {
        CHECK_MSG(err[0][i] > 0.1, "linear n = %d: F/Hertz %.4f, expected locking", nc[i], 1 + err[0][i]);
        CHECK_MSG(fabs(err[1][i]) < 0.03, "anp n = %d: F/Hertz %.4f", nc[i], 1 + err[1][i]);
        CHECK_MSG(fabs(err[1][i]) < 0.2 * err[0][i], "anp n = %d: error %.4f against linear %.4f", nc[i], err[1][i],
                  err[0][i]);
        if (i) CHECK_MSG(fabs(err[1][i]) < fabs(err[1][i - 1]), "anp error grew from n = %d to %d", nc[i - 1], nc[i]);
    }
    CHECK(fabs(err[1][0]) < err[0][NM - 1]);
    CHECK_MSG(fabs(err[1][NM - 1]) < 0.02, "anp finest F/Hertz %.4f", 1 + err[1][NM - 1]);
}

CHECK_MAIN("contact_hertz_incompressible", CASE(nodal_pressure_removes_locking))
