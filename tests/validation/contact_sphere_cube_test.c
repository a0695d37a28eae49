/* The thesis's sphere-on-cube experiment (4.5.2, Table 4.4): rigid spheres of 10 kg and 15 kg
 * released under gravity onto a Neo-Hookean cube (K = 1 MPa, G = 66 kPa, rho = 1000 kg/m^3)
 * encastred at its base, on meshes of 126 to 12,490 tetrahedra.
 *
 * What is compared. The thesis gives neither the cube's size, the sphere's radius nor how the
 * load enters, so its deflections (17.86 to 28.77 mm) cannot be reproduced as printed. Here the
 * cube is 0.1 m, the sphere's radius 0.05 m (as wide as the cube), the load its weight m g, and
 * the acceptance test is what does not depend on those choices: the rest deflection (the
 * sphere's descent from first touch) converges as the mesh refines, and two independent
 * solution methods agree on every mesh:
 * - explicit: the scenario's TLED drop. The sphere starts touching the top face and falls
 *   under gravity, moving vertically only (as the thesis clamps it); the projection contact
 *   (frictionless) moves the cube's nodes out of it and returns the implied force; the cube
 *   has mass-proportional damping (25/s) and its density scaled for a 0.2 ms step, which leaves
 *   the rest state alone (the cube carries no weight of its own). Run for 1 s; the deflection
 *   is the sphere's mean descent over the last 0.2 s, when its contact force is its weight.
 * - implicit: static equilibrium by Newton with CHOLMOD (pt_implicit_static) and an active set,
 *   as in contact_hertz_test.c: a top node in contact has its vertical displacement prescribed
 *   onto the sphere's underside above where the node now is, and carries a horizontal load
 *   that turns its contact force normal to the sphere (frictionless, as the projection); nodes
 *   that pull leave the set, nodes inside the sphere join it. The sphere's descent is adjusted
 *   (secant on log force against log descent) until the contact force is m g to 1e-4. The mesh
 *   is mirror-symmetric about x = 0 and z = 0, so the quarter x, z >= 0 with those planes held
 *   normally is the same discrete problem at a quarter of the unknowns (the full mesh gives the
 *   same deflection to 1e-4 mm).
 *
 * Element. The average nodal pressure tetrahedron: K/G = 15 is nu = 0.467, where linear
 * tetrahedra lock (each keeps its own volume); on these meshes the linear element's implicit
 * 10 kg deflection is 11.12, 11.57, 11.97 mm on 1,280 to 14,580 elements, still short of what
 * the average nodal pressure element gives on 4,320 (12.10).
 *
 * Mesh. The cube [-0.05, 0.05] x [0, 0.1] x [-0.05, 0.05] m (y up) in 2k x k x 2k cells of five
 * tetrahedra, 20 k^3 elements: k = 2, 4, 6, 9 give 160, 1,280, 4,320 and 14,580, the thesis's
 * range. The even number of cells across puts a node at the top centre at every level, where
 * the sphere lands: node-wise contact then starts at the same point on every mesh (the odd and
 * even uniform meshes of earlier versions, which did not all have that node, gave 10 kg
 * deflections going up and down with the parity). The spacing is uniform: the contact patch
 * covers half of the top face (a radius of 25 to 30 mm against a half-width of 50 mm), so there
 * is no small patch to grade on. Meshes graded towards the top centre converged more slowly:
 * with sinh spacing, cells at the apex 4 times finer across and 11 times finer in depth than at
 * the sides and base, the 10 kg deflection still rose 1.3% from 14,580 to 34,560 elements, and a
 * milder grading (1.1 and 1.3 times) left the 15 kg changes not shrinking (0.21 then 0.23 mm):
 * what grading takes from the encastred base edges, where the near-incompressible material
 * concentrates stress, costs more than what it gives the contact.
 *
 * Tolerances. Convergence: every refinement changes the deflection by less than the one before,
 * and the last change is below 1.5% (it comes out at 0.8%). Agreement: explicit and implicit
 * within 0.5% on every mesh. The explicit rest state sits 0.2 to 0.3% deeper; that offset grows
 * in proportion to the explicit step (on the 1,280-element mesh 0.20% at 0.2 ms, 0.53% at
 * 0.5 ms, 1.2% at 1 ms), so it belongs to the time integration of the contact, not to the mesh. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "contact_tissue.h"
#include "partus/tled.h"

static const double SIDE = 0.1, R = 0.05, GRAV = 9.81;

#define NLEVEL 4
static const int level[NLEVEL] = {2, 4, 6, 9};

/* Node (i, j, l) of the 2k x k x 2k box sits at x = S (i - k) / 2k, y = S j / k, z = S (l - k) / 2k,
 * computed from the indices so that the top centre and the mirror planes are exact. */
static void cube_mesh(pt_tetmesh *mesh, int k)
{
    char err[256];
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    CHECK_MSG(pt_mesh_box(mesh, lo, hi, 2 * k, k, 2 * k, PTT_SPLIT5, err, sizeof err) == 0, "%s", err);
    int nx = 2 * k + 1, ny = k + 1;
    for (int n = 0; n < mesh->nnode; n++) {
        int i = n % nx, j = n / nx % ny, l = n / (nx * ny);
        double *q = mesh->node + 3 * n;
        q[0] = SIDE * (i - k) / (2.0 * k);
        q[1] = SIDE * (j / (double)k);
        q[2] = SIDE * (l - k) / (2.0 * k);
    }
}

/* The elements of full lying in x, z >= 0, with their nodes renumbered. */
static void quarter(const pt_tetmesh *full, pt_tetmesh *q)
{
    int *map = malloc(sizeof(int) * (size_t)full->nnode), nn = 0, ne = 0;
    for (int n = 0; n < full->nnode; n++) {
        const double *p = full->node + 3 * n;
        map[n] = p[0] >= 0 && p[2] >= 0 ? nn++ : -1;
    }
    for (int pass = 0; pass < 2; pass++) {
        if (pass) CHECK(pt_tetmesh_alloc(q, nn, ne) == 0);
        ne = 0;
        for (int e = 0; e < full->nelem; e++) {
            const int *el = full->elem + 4 * e;
            if (map[el[0]] < 0 || map[el[1]] < 0 || map[el[2]] < 0 || map[el[3]] < 0) continue;
            if (pass)
                for (int c = 0; c < 4; c++) q->elem[4 * ne + c] = map[el[c]];
            ne++;
        }
    }
    for (int n = 0; n < full->nnode; n++)
        if (map[n] >= 0) memcpy(q->node + 3 * map[n], full->node + 3 * n, 3 * sizeof(double));
    free(map);
}

typedef struct {
    double defl;   /* m, the sphere's descent from first touch */
    double force;  /* N, contact force on the sphere */
    double base;   /* N, carried by the base (implicit) */
    double speed;  /* m/s, the sphere's at the end (explicit) */
    double radius; /* m, midway between the outermost contact node and the nearest free top node (implicit) */
    int nodes;     /* contact nodes (of the quarter for the implicit solve) */
    int rounds;    /* active-set rounds (implicit) */
} rest;

static pt_tled_def cube_def(void)
{
    pt_tled_def def = pt_tled_default_def();
    def.element = PTT_TLED_ANP;
    /* One thread: the suites share the cores, and the results do not depend on it. */
    def.parallel_min_elems = 1 << 30;
    return def;
}

static rest explicit_rest(const pt_tetmesh *mesh, double mass)
{
    const double t_end = 1.0, t_avg = 0.2;
    rest r = {0, 0, 0, 0, 0, 0, 0};
    char err[256];
    int *fixed = malloc(sizeof(int) * (size_t)mesh->nnode), nf = 0;
    for (int n = 0; n < mesh->nnode; n++)
        if (mesh->node[3 * n + 1] == 0.0) fixed[nf++] = n;
    pt_tled_def def = cube_def();
    def.fixed = fixed;
    def.nfixed = nf;
    def.damping = 25.0;
    def.target_dt = 2e-4;
    pt_tled_model m;
    CHECK_MSG(pt_tled_compile(mesh, &def, &m, err, sizeof err) == 0, "%s", err);
    pt_tled_state s;
    pt_tled_scratch w;
    CHECK(pt_tled_state_init(&m, &s) == 0);
    CHECK(pt_tled_scratch_init(&m, &w, &s) == 0);
    double *x = malloc(sizeof(double) * 3 * (size_t)m.nnode), *xp = malloc(sizeof(double) * 3 * (size_t)m.nnode);
    /* The sphere's damper (critical for its weight on a 20 kN/m contact) only hastens the rest
     * state; it carries no load there. */
    double h = m.dt_stable, y = SIDE + R, v = 0, c = 2 * sqrt(2e4 * mass), fsum = 0, ysum = 0;
    long nsum = 0;
    pt_convex sphere = {.type = PTT_CONVEX_SPHERE, .size = {R}};
    pt_tissue_contact_params p = {0.0};
    while (s.time < t_end) {
        /* The sphere's free motion over the step (gravity, its damper), then the contact. */
        double yold = y, vpred = v + h * (-GRAV - c * v / mass), ypred = y + h * vpred;
        CHECK_EQ_INT(pt_tled_advance(&m, &s, &w, h), 0);
        for (int i = 0; i < 3 * m.nnode; i++) x[i] = m.x0[i] + s.u[i], xp[i] = m.x0[i] + s.u_prev[i];
        pt_vec3 ctr = {0, ypred, 0};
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
        if (s.time > t_end - t_avg) fsum += mass * d / (h * h), ysum += y, nsum++;
    }
    r.force = fsum / nsum;
    r.defl = SIDE + R - ysum / nsum;
    r.speed = fabs(v);
    CHECK_EQ_INT(s.warnings, 0);
    free(x);
    free(xp);
    pt_tled_scratch_free(&w);
    pt_tled_state_free(&s);
    pt_tled_model_free(&m);
    free(fixed);
    return r;
}

/* Height of the sphere's underside (centre at height cy on the axis) at horizontal offset
 * (dx, dz); infinite outside its footprint. */
static double underside(double cy, double dx, double dz)
{
    double r2 = dx * dx + dz * dz;
    return r2 < R * R ? cy - sqrt(R * R - r2) : INFINITY;
}

/* Hertz's approach of the sphere onto a half-space under force F, the first guess. */
static double hertz_approach(double force)
{
    const pt_tled_material mat = pt_tled_default_def().material;
    double E = 9 * mat.bulk * mat.shear / (3 * mat.bulk + mat.shear);
    double nu = (3 * mat.bulk - 2 * mat.shear) / (2 * (3 * mat.bulk + mat.shear)), Es = E / (1 - nu * nu);
    return cbrt(9 * force * force / (16 * R * Es * Es));
}

/* One static solve of the quarter mesh with the given constraints; u in and out, f the internal
 * forces at the solution. 0 on success. */
static int solve(const pt_tetmesh *mesh, const pt_tled_dirichlet *bc, int nbc, const double *f_ext, double *u,
                 double *f, double *fe, char *err, size_t errsz)
{
    size_t n3 = 3 * (size_t)mesh->nnode;
    pt_tled_def def = cube_def();
    def.dirichlet = bc;
    def.ndirichlet = nbc;
    pt_implicit_opts opts = pt_implicit_default_opts();
    opts.tol = 1e-8;
    pt_tled_model m;
    pt_tled_state s = {0};
    pt_implicit *im = NULL;
    if (pt_tled_compile(mesh, &def, &m, err, errsz) != 0) return -1;
    int ok = pt_tled_state_init(&m, &s) == 0 && (im = pt_implicit_create(&m, err, errsz)) != NULL;
    if (ok) {
        memcpy(s.u, u, sizeof(double) * n3);
        memcpy(s.f_ext, f_ext, sizeof(double) * n3);
        pt_implicit_report rep;
        ok = pt_implicit_static(&m, im, &s, &opts, &rep, err, errsz) == 0;
        memcpy(u, s.u, sizeof(double) * n3);
        if (ok && pt_tled_internal_forces(&m, u, fe, f) != 0) ok = 0, snprintf(err, errsz, "an element inverted");
    }
    pt_implicit_free(im);
    pt_tled_state_free(&s);
    pt_tled_model_free(&m);
    return ok ? 0 : -1;
}

/* The rest state of the quarter mesh under a quarter of the weight of mass (kg), starting from
 * the descent guess (m) with the top nodes within seed (m) of the axis in contact. */
static rest implicit_rest(const pt_tetmesh *mesh, double mass, double guess, double seed)
{
    rest res = {0, 0, 0, 0, 0, 0, 0};
    const int nn = mesh->nnode;
    const double W = 0.25 * mass * GRAV;
    unsigned char *in = calloc((size_t)nn, 1);
    double *u = calloc(3 * (size_t)nn, sizeof *u), *f = malloc(sizeof(double) * 3 * (size_t)nn);
    double *fh = calloc(3 * (size_t)nn, sizeof *fh), *fe = malloc(sizeof(double) * 12 * (size_t)mesh->nelem);
    double *ax = malloc(sizeof(double) * 2 * (size_t)nn);
    pt_tled_dirichlet *bc = malloc(sizeof *bc * (size_t)nn);
    for (int i = 0; i < nn; i++) {
        const double *p = mesh->node + 3 * i;
        in[i] = p[1] == SIDE && hypot(p[0], p[2]) < seed;
        ax[2 * i] = p[0], ax[2 * i + 1] = p[2];
    }
    double delta = guess, d_prev = 0, f_prev = 0;
    int settled = 0;
    char err[256] = "";
    while (!settled && res.rounds < 60) {
        /* Base held, mirror planes held normally, contact nodes onto the sphere above where
         * they were (ax, relaxed: the node's own sideways move halves the gap each round). */
        const double cy = SIDE + R - delta;
        int nbc = 0;
        for (int i = 0; i < nn; i++) {
            const double *p = mesh->node + 3 * i;
            int mask = p[1] == 0 ? 7 : (p[0] == 0 ? 1 : 0) | (p[2] == 0 ? 4 : 0) | (in[i] ? 2 : 0);
            double dy = in[i] ? underside(cy, ax[2 * i], ax[2 * i + 1]) - p[1] : 0;
            if (mask) bc[nbc++] = (pt_tled_dirichlet){i, mask, {0, dy, 0}};
        }
        res.rounds++;
        int ok = solve(mesh, bc, nbc, fh, u, f, fe, err, sizeof err) == 0;
        CHECK_MSG(ok, "round %d: %s", res.rounds, err);
        if (!ok) break;
        /* f is the force holding each node: downwards where the sphere presses. */
        int changed = 0;
        double gap = 0, F = 0, fb = 0, dfh = 0, r_in = 0, r_out = SIDE;
        res.nodes = 0;
        for (int i = 0; i < nn; i++) {
            const double *p = mesh->node + 3 * i;
            if (p[1] == 0) fb += f[3 * i + 1];
            if (p[1] != SIDE) continue;
            double px = p[0] + u[3 * i], py = p[1] + u[3 * i + 1], pz = p[2] + u[3 * i + 2];
            double ys = underside(cy, px, pz);
            if (in[i]) {
                F -= f[3 * i + 1];
                gap = fmax(gap, fabs(py - ys));
                if (f[3 * i + 1] > 0) in[i] = 0, changed++;
            } else if (py > ys) {
                in[i] = 1, changed++;
            }
            /* The sideways load that makes the node's contact force point from the centre. */
            double gx = in[i] ? f[3 * i + 1] * px / (py - cy) : 0, gz = in[i] ? f[3 * i + 1] * pz / (py - cy) : 0;
            dfh = fmax(dfh, fmax(fabs(gx - fh[3 * i]), fabs(gz - fh[3 * i + 2])));
            fh[3 * i] += 0.6 * (gx - fh[3 * i]);
            fh[3 * i + 2] += 0.6 * (gz - fh[3 * i + 2]);
            ax[2 * i] += 0.6 * (px - ax[2 * i]);
            ax[2 * i + 1] += 0.6 * (pz - ax[2 * i + 1]);
            res.nodes += in[i];
            double r = hypot(p[0], p[2]);
            if (in[i]) r_in = fmax(r_in, r);
            else r_out = fmin(r_out, r);
        }
        res.force = 4 * F;
        res.base = 4 * fb;
        res.defl = delta;
        res.radius = 0.5 * (r_in + r_out);
        /* The contact at this descent first, to a tolerance that tightens as the force nears
         * the weight; then the descent. */
        double tol = fmax(1e-4, 0.05 * fabs(F / W - 1));
        if (changed || gap > tol * delta || dfh > tol * W) continue;
        settled = fabs(F / W - 1) < 1e-4;
        if (settled) break;
        double pw = d_prev > 0 ? fmin(3, fmax(1, log(F / f_prev) / log(delta / d_prev))) : 1.5;
        d_prev = delta, f_prev = F;
        delta *= pow(W / F, 1 / pw);
    }
    CHECK_MSG(settled, "contact not settled after %d rounds", res.rounds);
    free(in);
    free(u);
    free(f);
    free(fh);
    free(fe);
    free(ax);
    free(bc);
    return res;
}

static void deflection_converges_and_methods_agree(void)
{
    const double masses[2] = {10, 15};
    printf("Sphere on cube (thesis 4.5.2): cube %.2f m encastred at its base, sphere R = %.2f m, K = 1 MPa, "
           "G = 66 kPa, average nodal pressure tetrahedra\n", SIDE, R);
    printf("%8s %4s %9s %13s %13s %9s %10s %10s %9s %7s\n", "mass kg", "k", "elements", "explicit mm",
           "implicit mm", "exp/imp", "change %", "force/mg", "base/F", "nodes");
    for (int mk = 0; mk < 2; mk++) {
        const double mg = masses[mk] * GRAV;
        double guess = hertz_approach(mg), seed = sqrt(2 * R * guess - guess * guess), d[NLEVEL];
        for (int i = 0; i < NLEVEL; i++) {
            pt_tetmesh mesh, qm;
            cube_mesh(&mesh, level[i]);
            quarter(&mesh, &qm);
            rest im = implicit_rest(&qm, masses[mk], guess, seed);
            rest ex = explicit_rest(&mesh, masses[mk]);
            guess = im.defl, seed = im.radius, d[i] = im.defl;
            double change = i ? 100 * (d[i] - d[i - 1]) / d[i] : 0;
            printf("%8.0f %4d %9d %13.4f %13.4f %9.4f %10.2f %10.5f %9.5f %7d\n", masses[mk], level[i], mesh.nelem,
                   1000 * ex.defl, 1000 * im.defl, ex.defl / im.defl, change, ex.force / mg, im.base / im.force,
                   ex.nodes);
            fflush(stdout);
            /* The explicit run ends at rest on the contact alone. */
            CHECK_REL(ex.force, mg, 0.005);
            CHECK_MSG(ex.speed < 1e-5, "sphere still moving at %g m/s", ex.speed);
            /* The implicit solution: weight on the contact, the same force through the base. */
            CHECK_REL(im.force, mg, 2e-4);
            CHECK_REL(im.base, im.force, 1e-3);
            CHECK_MSG(fabs(ex.defl / im.defl - 1) < 0.005, "%.0f kg, %d elements: explicit %.4f mm, implicit %.4f mm",
                      masses[mk], mesh.nelem, 1000 * ex.defl, 1000 * im.defl);
            pt_tetmesh_free(&qm);
            pt_tetmesh_free(&mesh);
        }
        for (int i = 2; i < NLEVEL; i++)
            CHECK_MSG(fabs(d[i] - d[i - 1]) < fabs(d[i - 1] - d[i - 2]),
                      "%.0f kg: change %.4f mm from k = %d to %d, %.4f mm before", masses[mk],
                      1000 * (d[i] - d[i - 1]), level[i - 1], level[i], 1000 * (d[i - 1] - d[i - 2]));
        CHECK_MSG(fabs(d[NLEVEL - 1] / d[NLEVEL - 2] - 1) < 0.015, "%.0f kg: last change %.2f%%", masses[mk],
                  100 * (d[NLEVEL - 1] / d[NLEVEL - 2] - 1));
    }
}

CHECK_MAIN("contact_sphere_cube", CASE(deflection_converges_and_methods_agree))
