/* A rigid sphere pressed into an elastic block, against Hertz's solution at small loads:
 * F = (4/3) E* sqrt(R) delta^(3/2), E* = E / (1 - nu^2), contact radius a = sqrt(R delta).
 *
 * Set-up. A quarter of the block (x, y >= 0, z <= 0; the symmetry planes x = 0 and y = 0 held
 * normally) of compressible Neo-Hookean material with G = 66 kPa (the thesis's shear modulus) and
 * nu = 0.3. Hertz's formula holds for any nu, and linear tetrahedra lock as nu nears 1/2, so a
 * moderate nu tests the contact rather than the element (at the thesis's 0.47 the meshes below
 * give F/Hertz 1.43, 1.20, 1.12, 1.07: converging, but only about as 1/n; the average nodal
 * pressure element at 0.47 is contact_hertz_incompressible_test.c). The sphere
 * (R = 50 mm) is pressed down delta = 0.01 R, so a = R/10 and strains are a few per cent;
 * displacement control. The block is L = 100 a wide and deep, base fixed, sides and top free.
 *
 * Mesh. A box of side b = 2a at the contact with n^3 cells, then shells of prisms, each the
 * box's outer faces scaled about the first contact point, out to L: cells shrink towards the
 * contact in every direction and n refines them all together. Shell k+1 is 1 + 0.35 sqrt(r/b)/n
 * times shell k: about three times thinner than wide near the box, thickening outwards (a few
 * gradings were tried for accuracy per unknown; the convergence below does not depend on the
 * choice). n is even, which puts a node at r = a on each symmetry line: with odd n Hertz's edge
 * falls mid-cell there and the force comes out level with the even n below (n = 5 as 4, 7 as 6),
 * so the sequence keeps the edge's place in the mesh the same.
 *
 * Contact. Static equilibrium by the implicit solver alternated with an active set: a top node in
 * contact has its vertical displacement prescribed onto the sphere above its current horizontal
 * position and moves freely sideways, Hertz's frictionless condition (no shear traction on the
 * surface); nodes whose reaction pulls on the sphere leave the set, nodes that have entered the
 * sphere join it, until neither happens and every contact node lies on the sphere to 0.1% of
 * delta. F is the sum of the contact nodes' internal forces; the fixed base carries the same
 * force (to 0.1%), which checks the measure.
 *
 * Tolerances. The error must fall with every refinement, and the finest mesh (n = 8) must be
 * within 4% of Hertz: its budget is the discretisation (the last refinement moves F by 1.2%,
 * the changes shrinking as n^-2, so ~2% remains), the finite block (F at L/2 is measured; the
 * effect goes as a/L, so its shift from L/2 to L, 0.8%, is also the shift from L to no bounds),
 * large deformation (0.2%, below) and the sphere against Hertz's paraboloid (0.1% at a/R = 0.1
 * by Sneddon's sphere solution). The Richardson extrapolation of the last three meshes removes
 * the discretisation and must be within 2.5% of Hertz (block and deformation, 1%, plus the
 * extrapolation's own uncertainty). The force-depth exponent, F(2 delta) / F(delta) against
 * 2^(3/2): on the n = 6 mesh within 2%, since that mesh's error (4%) differs between the depths
 * (a/h and the contact's distance to the shells both change by sqrt 2) and 2% allows half of it
 * to; on n = 6 meshes scaled with a, where a linear discretisation would give 2^(3/2) exactly,
 * within 0.5%, a bound on the large-deformation departure from Hertz's linear theory at these
 * strains (it comes out at 0.2%). */
#include "hertz_press.h"

static const double NU = 0.3;
static const solid MODERATE = {NU, PTT_TLED_LINEAR};

static double hertz_force(double delta) { return hertz_force_nu(NU, delta); }

static press_result press_on(int n, double a_mesh, double L, double delta, double seed)
{
    return press_with(&MODERATE, n, a_mesh, L, delta, seed);
}

/* (F(n0) - F(n1)) / (F(n1) - F(n2)) for F = F_inf + C n^-p; it grows with p. */
static double change_ratio(const int n[3], double p)
{
    return (pow(n[0], -p) - pow(n[1], -p)) / (pow(n[1], -p) - pow(n[2], -p));
}

/* F_inf and p of F(n) = F_inf + C n^-p through three meshes (Richardson). Returns -1 when no p
 * in [0.25, 4] fits. */
static int extrapolate(const int n[3], const double F[3], double *p_out, double *f_inf)
{
    double rho = (F[0] - F[1]) / (F[1] - F[2]), lo = 0.25, hi = 4;
    if (!(rho >= change_ratio(n, lo) && rho <= change_ratio(n, hi))) return -1;
    for (int it = 0; it < 100; it++) {
        double mid = 0.5 * (lo + hi);
        if (change_ratio(n, mid) < rho) lo = mid;
        else hi = mid;
    }
    double p = 0.5 * (lo + hi);
    *p_out = p;
    *f_inf = F[2] - (F[1] - F[2]) * pow(n[2], -p) / (pow(n[1], -p) - pow(n[2], -p));
    return 0;
}

#define NMESH 4
static const int cells[NMESH] = {2, 4, 6, 8};

static void force_converges_to_hertz(void)
{
    const double L = 100 * A_REF, FH = hertz_force(DEPTH);
    press_result r[NMESH];
    printf("Rigid sphere into a Neo-Hookean block: R = %.0f mm, delta = %.2f mm, G = %.0f kPa, nu = %.2f, "
           "block %.0f a\n", 1000 * RAD, 1000 * DEPTH, SHEAR / 1000, NU, L / A_REF);
    printf("Hertz: F = %.5f N, a = %.3f mm\n", FH, 1000 * sqrt(RAD * DEPTH));
    printf("%4s %9s %11s %10s %10s %9s %10s %7s %7s\n", "n", "elements", "F N", "F/Hertz", "change %", "base/F",
           "radius/a", "nodes", "rounds");
    /* The sphere's footprint at the reference surface seeds the coarsest mesh; each finer one
     * starts from the contact found on the previous. */
    double seed = sqrt(2 * RAD * DEPTH - DEPTH * DEPTH);
    for (int k = 0; k < NMESH; k++) {
        r[k] = press_on(cells[k], A_REF, L, DEPTH, seed);
        seed = r[k].radius;
        double change = k ? 100 * (r[k].force - r[k - 1].force) / r[k].force : 0;
        printf("%4d %9d %11.5f %10.4f %10.2f %9.5f %10.3f %7d %7d\n", cells[k], r[k].nelem, r[k].force,
               r[k].force / FH, change, r[k].base / r[k].force, r[k].radius / A_REF, r[k].nodes, r[k].rounds);
        CHECK_REL(r[k].base, r[k].force, 1e-3);
        fflush(stdout);
    }
    for (int k = 1; k < NMESH; k++)
        CHECK_MSG(fabs(r[k].force / FH - 1) < fabs(r[k - 1].force / FH - 1), "error grew from n = %d to %d",
                  cells[k - 1], cells[k]);
    CHECK_REL(r[NMESH - 1].force, FH, 0.04);
    double F3[3] = {r[NMESH - 3].force, r[NMESH - 2].force, r[NMESH - 1].force}, p = 0, f_inf = 0;
    CHECK(extrapolate(cells + NMESH - 3, F3, &p, &f_inf) == 0);
    printf("extrapolated from n = %d, %d, %d: F/Hertz %.4f (error falling as n^-%.2f)\n", cells[NMESH - 3],
           cells[NMESH - 2], cells[NMESH - 1], f_inf / FH, p);
    CHECK_REL(f_inf, FH, 0.025);
    /* The contact radius to within a node spacing of the inner box. */
    CHECK_NEAR(r[NMESH - 1].radius, A_REF, 2 * A_REF / cells[NMESH - 1]);
    /* The finite block: halving it stiffens the contact by a/L-order, about 1%. */
    press_result half = press_on(cells[NMESH - 2], A_REF, L / 2, DEPTH, r[NMESH - 2].radius);
    printf("block %.0f a on n = %d: F/Hertz %.4f, %.2f%% above the %.0f a block\n", L / 2 / A_REF,
           cells[NMESH - 2], half.force / FH, 100 * (half.force / r[NMESH - 2].force - 1), L / A_REF);
    CHECK(half.force > r[NMESH - 2].force);
    CHECK_REL(half.force, r[NMESH - 2].force, 0.02);
}

/* Depths delta and 2 delta. On one mesh the contact spreads over more nodes, which is what the
 * exponent tests; on meshes scaled with the contact radius (and the block with it) a linear
 * discretisation gives exactly 2^(3/2), so what remains there is the large deformation. */
static void force_grows_as_depth_to_three_halves(void)
{
    const int n = cells[NMESH - 2];
    const double L = 100 * A_REF, A2 = sqrt(2 * RAD * DEPTH), hz = pow(2, 1.5);
    press_result r1 = press_on(n, A_REF, L, DEPTH, sqrt(2 * RAD * DEPTH));
    press_result r2 = press_on(n, A_REF, L, 2 * DEPTH, sqrt(4 * RAD * DEPTH));
    double ratio = r2.force / r1.force;
    printf("n = %d: F(%.1f mm) / F(%.1f mm) = %.4f, Hertz %.4f; F/Hertz %.4f and %.4f\n", n, 2000 * DEPTH,
           1000 * DEPTH, ratio, hz, r1.force / hertz_force(DEPTH), r2.force / hertz_force(2 * DEPTH));
    CHECK_REL(ratio, hz, 0.02);
    press_result s2 = press_on(n, A2, L * A2 / A_REF, 2 * DEPTH, sqrt(4 * RAD * DEPTH));
    double scaled = s2.force / r1.force;
    printf("n = %d scaled with a: F(%.1f mm) / F(%.1f mm) = %.4f, %+.2f%% from Hertz\n", n, 2000 * DEPTH,
           1000 * DEPTH, scaled, 100 * (scaled / hz - 1));
    CHECK_REL(scaled, hz, 0.005);
}

CHECK_MAIN("contact_hertz", CASE(force_converges_to_hertz), CASE(force_grows_as_depth_to_three_halves))
