/* The thesis's sphere-on-cube experiment (4.5.2, Table 4.4): rigid spheres of 10 kg and 15 kg
 * released under gravity onto a Neo-Hookean cube (1 m, K = 1 MPa, G = 66 kPa, rho = 1000 kg/m^3)
 * encastred at its base, on meshes from ~130 to ~13,700 tetrahedra. TLED advances the cube, the
 * projection contact moves the cube's nodes out of the sphere and returns the implied force to
 * the sphere, which moves vertically only (as the thesis clamps it).
 *
 * Node projection feels the sphere only at nodes, so the contact patch (radius ~5 cm here) must
 * span several of them: the meshes are graded towards the top centre (cells shrink
 * quadratically), with the density scaled for a 1 ms step (statics unchanged). The thesis gives
 * no sphere radius; 0.5 m is used, so its figures are printed beside ours, not compared.
 * Reference: Hertz's rigid sphere on an elastic half-space, delta = (9 F^2 / (16 R E*^2))^(1/3)
 * (the 1 m cube is ~20 contact radii across, so its finite size shifts that by a few per cent).
 * Checks: the sphere ends at rest on the contact force alone (its weight to 0.5%); the
 * deflection grows with every refinement and stays below Hertz's, as a displacement model's
 * must. It does not yet converge at these sizes: the patch spans only a few nodes, and linear
 * tetrahedra lock at this Poisson ratio (0.47); the table shows how far it is. The average nodal
 * pressure element removes the locking (contact_hertz_incompressible_test.c) but not the first
 * cause: on these meshes with 11 to 20 cells (6,655 to 40,000 elements) its 10 kg deflection
 * goes 4.33, 4.57, 4.19, 4.36 mm, up with even and down with odd cell counts (a node at the
 * apex or not), against Hertz's 5.6 mm, so a converging table needs a mesh graded on the
 * contact radius, as the Hertz block is. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "contact_tissue.h"
#include "partus/tled.h"

#define NMESH 5
static const int cells[NMESH] = {3, 5, 7, 10, 14};

/* Cells shrink quadratically towards x = z = 0.5 and y = 1; a map monotone along each axis keeps
 * every cell a box, so every tetrahedron stays positive. */
static double grade_mid(double u)
{
    double t = 2 * u - 1;
    return 0.5 + 0.5 * (t < 0 ? -t * t : t * t);
}
static const double R = 0.5, G = 9.81;

typedef struct {
    int nelem;
    double uy_mm, approach_mm, force, speed;
    int nodes;
} result;

static result run(int nc, double mass)
{
    result r = {0, 0, 0, 0, 0, 0};
    pt_tetmesh mesh;
    char err[256];
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    CHECK_MSG(pt_mesh_box(&mesh, lo, hi, nc, nc, nc, PTT_SPLIT5, err, sizeof err) == 0, "%s", err);
    for (int n = 0; n < mesh.nnode; n++) {
        double *q = mesh.node + 3 * n;
        q[0] = grade_mid(q[0]);
        q[2] = grade_mid(q[2]);
        q[1] = 1 - (1 - q[1]) * (1 - q[1]);
    }
    int *fixed = malloc(sizeof(int) * (size_t)mesh.nnode), nf = 0;
    for (int n = 0; n < mesh.nnode; n++)
        if (mesh.node[3 * n + 1] == 0.0) fixed[nf++] = n;
    pt_tled_def def = pt_tled_default_def();
    def.fixed = fixed;
    def.nfixed = nf;
    def.damping = 25.0; /* about critical for the cube's lowest modes */
    def.target_dt = 1e-3;
    pt_tled_model m;
    CHECK_MSG(pt_tled_compile(&mesh, &def, &m, err, sizeof err) == 0, "%s", err);
    pt_tled_state s;
    pt_tled_scratch w;
    CHECK(pt_tled_state_init(&m, &s) == 0);
    CHECK(pt_tled_scratch_init(&m, &w, &s) == 0);
    double *x = malloc(sizeof(double) * 3 * (size_t)m.nnode), *xp = malloc(sizeof(double) * 3 * (size_t)m.nnode);
    /* The sphere starts touching the top face; its damper (critical for the weight on a cube of
     * this stiffness) only hastens the rest state, it carries no load there. */
    double h = m.dt_stable, y = 1 + R, v = 0, c = 2 * sqrt(5000.0 * mass), fsum = 0;
    long nsum = 0;
    pt_convex sphere = {.type = PTT_CONVEX_SPHERE, .size = {R}};
    pt_tissue_contact_params p = {0.0};
    while (s.time < 2.0) {
        /* The sphere's free motion over the step (gravity, its damper), then the contact. */
        double yold = y, vpred = v + h * (-G - c * v / mass), ypred = y + h * vpred;
        CHECK_EQ_INT(pt_tled_advance(&m, &s, &w, h), 0);
        for (int i = 0; i < 3 * m.nnode; i++) x[i] = m.x0[i] + s.u[i], xp[i] = m.x0[i] + s.u_prev[i];
        pt_vec3 ctr = {0.5, ypred, 0.5};
        pt_tissue_body b = {&sphere, NULL, NULL, NULL, ctr, ptu_q_identity(), {ctr, {0, vpred, 0}, {0, 0, 0}}};
        pt_wrench wr = {{0, 0, 0}, {0, 0, 0}};
        r.nodes = ptu_tissue_project(&p, &b, m.nnode, x, xp, m.mass, m.dmask, h, &wr);
        /* The sphere and the nodes it touches meet inelastically within the step: the nodes'
         * momentum m dx / h goes to the sphere, which gives way by d while they give way by
         * their correction less d (both masses of the same order on coarse meshes, where
         * pushing only the nodes makes the pair chatter). */
        double P = 0, mt = 0;
        for (int n = 0; n < m.nnode; n++) {
            double dy = x[3 * n + 1] - (m.x0[3 * n + 1] + s.u[3 * n + 1]);
            if (dy != 0 || x[3 * n] != m.x0[3 * n] + s.u[3 * n]) P += m.mass[n] * dy, mt += m.mass[n];
        }
        double d = -P / (mass + mt);
        for (int n = 0; n < m.nnode; n++) {
            double *xn = x + 3 * n;
            int moved = xn[0] != m.x0[3 * n] + s.u[3 * n] || xn[1] != m.x0[3 * n + 1] + s.u[3 * n + 1] ||
                        xn[2] != m.x0[3 * n + 2] + s.u[3 * n + 2];
            if (moved) xn[1] += d;
        }
        for (int i = 0; i < 3 * m.nnode; i++) s.u[i] = x[i] - m.x0[i];
        y = ypred + d;
        v = (y - yold) / h;
        if (s.time > 1.6) fsum += mass * d / (h * h), nsum++;
    }
    double F = fsum / nsum;
    for (int n = 0; n < m.nnode; n++) r.uy_mm = fmax(r.uy_mm, -1000.0 * s.u[3 * n + 1]);
    r.nelem = m.nelem;
    r.force = F;
    r.approach_mm = 1000.0 * (1 + R - y);
    r.speed = fabs(v);
    CHECK_EQ_INT(s.warnings, 0);
    free(x);
    free(xp);
    pt_tled_scratch_free(&w);
    pt_tled_state_free(&s);
    pt_tled_model_free(&m);
    free(fixed);
    pt_tetmesh_free(&mesh);
    return r;
}

static double hertz_mm(double force)
{
    const double K = 1e6, Gs = 66e3;
    double E = 9 * K * Gs / (3 * K + Gs), nu = (3 * K - 2 * Gs) / (2 * (3 * K + Gs)), Es = E / (1 - nu * nu);
    return 1000.0 * cbrt(9 * force * force / (16 * R * Es * Es));
}

static void deflection_grows_towards_hertz(void)
{
    const double masses[2] = {10, 15};
    const double thesis[2][5] = {{17.86, 19.23, 19.53, 20.19, 20.21}, {26.74, 27.69, 27.56, 28.77, 28.72}};
    printf("Sphere on cube (thesis 4.5.2): R = %.2f m, cube 1 m, K = 1 MPa, G = 66 kPa\n", R);
    printf("%8s %10s %12s %10s %13s %12s %12s %11s %7s\n", "mass kg", "elements", "Uy,max mm", "change %",
           "approach mm", "Hertz mm", "thesis mm", "force/mg", "nodes");
    for (int k = 0; k < 2; k++) {
        result r[NMESH];
        for (int i = 0; i < NMESH; i++) r[i] = run(cells[i], masses[k]);
        for (int i = 0; i < NMESH; i++) {
            double change = i ? 100.0 * (r[i].uy_mm - r[i - 1].uy_mm) / r[i].uy_mm : 0;
            printf("%8.0f %10d %12.3f %10.2f %13.3f %12.3f %12.2f %11.4f %7d\n", masses[k], r[i].nelem, r[i].uy_mm,
                   change, r[i].approach_mm, hertz_mm(masses[k] * G), thesis[k][i], r[i].force / (masses[k] * G),
                   r[i].nodes);
            /* At rest on the contact alone. */
            CHECK_REL(r[i].force, masses[k] * G, 0.005);
            CHECK_MSG(r[i].speed < 1e-3, "sphere still moving at %g m/s", r[i].speed);
        }
        /* A compatible displacement model is stiffer than the continuum, more so when coarse:
         * each refinement deepens the deflection, and none passes Hertz's. */
        for (int i = 1; i < NMESH; i++) CHECK(r[i].uy_mm > r[i - 1].uy_mm);
        for (int i = 0; i < NMESH; i++) CHECK(r[i].uy_mm < hertz_mm(masses[k] * G));
    }
}

CHECK_MAIN("contact_sphere_cube", CASE(deflection_grows_towards_hertz))
