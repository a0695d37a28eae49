/* A rigid sphere pressed into an elastic block, against Hertz's solution at small loads:
 * F = (4/3) E* sqrt(R) delta^(3/2), E* = E / (1 - nu^2), contact radius a = sqrt(R delta).
 *
 * Set-up. A quarter of the block (x, y >= 0, z <= 0; the symmetry planes x = 0 and y = 0 held
 * normally) of compressible Neo-Hookean material with G = 66 kPa (the thesis's shear modulus) and
 * nu = 0.3. Hertz's formula holds for any nu, and linear tetrahedra lock as nu nears 1/2, so a
 * moderate nu tests the contact rather than the element (at the thesis's 0.47 the meshes below
 * give F/Hertz 1.43, 1.20, 1.12, 1.07: converging, but only about as 1/n). The sphere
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
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "partus/tled.h"

static const double RAD = 0.05, SHEAR = 66e3, NU = 0.3;
static const double DEPTH = 0.01 * 0.05; /* delta = 0.01 R, m */

#define MAX_LAYERS 200

/* The box [0, b]^2 x [-b, 0] of n^3 cells, then prisms between the box's outer faces (x = b,
 * y = b, z = -b) scaled about the origin by successive factors out to L. A prism splits into
 * three tetrahedra by the order of its base's node indices, so neighbours share diagonals. */
static void graded_block(pt_tetmesh *out, double b, int n, double L)
{
    char err[256];
    pt_tetmesh in;
    const double lo[3] = {0, 0, -b}, hi[3] = {b, b, 0};
    CHECK_MSG(pt_mesh_box(&in, lo, hi, n, n, n, PTT_SPLIT5, err, sizeof err) == 0, "%s", err);
    double scale[MAX_LAYERS], r = b;
    int layers = 0;
    while (r < L && layers < MAX_LAYERS) {
        r *= 1 + 0.35 * sqrt(r / b) / n;
        scale[layers++] = r / b;
    }
    CHECK(r >= L);
    /* A power of the radius, monotone, brings the last shell onto L. */
    double g = log(L / b) / log(scale[layers - 1]);
    for (int k = 0; k < layers; k++) scale[k] = k == layers - 1 ? L / b : pow(scale[k], g);

    pt_surfmesh bd;
    CHECK_MSG(pt_tetmesh_boundary(&in, &bd, err, sizeof err) == 0, "%s", err);
    int *tri = malloc(sizeof(int) * 3 * (size_t)bd.ntri), nt = 0;
    int *slot = malloc(sizeof(int) * (size_t)in.nnode), ns = 0;
    for (int t = 0; t < bd.ntri; t++) {
        int v[3];
        memcpy(v, bd.tri + 3 * t, sizeof v);
        int outer = 0;
        for (int f = 0; f < 3; f++) {
            int all = 1;
            for (int c = 0; c < 3; c++) all &= (f == 2 ? -in.node[3 * v[c] + 2] : in.node[3 * v[c] + f]) == b;
            outer |= all;
        }
        if (!outer) continue;
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2 - i; j++)
                if (v[j] > v[j + 1]) {
                    int s = v[j];
                    v[j] = v[j + 1];
                    v[j + 1] = s;
                }
        memcpy(tri + 3 * nt++, v, sizeof v);
    }
    /* Each outer-face node gets a slot; shell k holds node i at nnode + (k-1) ns + slot[i]. The
     * triangles keep their box-index order in every shell, so every shell splits alike. */
    for (int i = 0; i < in.nnode; i++) slot[i] = -1;
    for (int t = 0; t < 3 * nt; t++) slot[tri[t]] = 0;
    for (int i = 0; i < in.nnode; i++)
        if (slot[i] == 0) slot[i] = ns++;
    CHECK(pt_tetmesh_alloc(out, in.nnode + layers * ns, in.nelem + 3 * layers * nt) == 0);
    memcpy(out->node, in.node, sizeof(double) * 3 * (size_t)in.nnode);
    memcpy(out->elem, in.elem, sizeof(int) * 4 * (size_t)in.nelem);
    for (int i = 0; i < in.nnode; i++) {
        if (slot[i] < 0) continue;
        for (int k = 1; k <= layers; k++)
            for (int c = 0; c < 3; c++)
                out->node[3 * (in.nnode + (k - 1) * ns + slot[i]) + c] = in.node[3 * i + c] * scale[k - 1];
    }
    int e = in.nelem;
    for (int k = 0; k < layers; k++) {
        for (int t = 0; t < nt; t++) {
            int bot[3], up[3];
            for (int c = 0; c < 3; c++) {
                int v = tri[3 * t + c];
                bot[c] = k == 0 ? v : in.nnode + (k - 1) * ns + slot[v];
                up[c] = in.nnode + k * ns + slot[v];
            }
            const int tet[3][4] = {
                {bot[0], bot[1], bot[2], up[2]}, {bot[0], bot[1], up[1], up[2]}, {bot[0], up[0], up[1], up[2]}};
            for (int j = 0; j < 3; j++, e++) {
                int *el = out->elem + 4 * e;
                memcpy(el, tet[j], sizeof tet[j]);
                if (pt_tet_signed_volume(out->node + 3 * el[0], out->node + 3 * el[1], out->node + 3 * el[2],
                                         out->node + 3 * el[3]) < 0) {
                    int s = el[1];
                    el[1] = el[2];
                    el[2] = s;
                }
            }
        }
    }
    CHECK_MSG(pt_tetmesh_check(out, 1e-9, err, sizeof err) == 0, "%s", err);
    /* Conforming: the only boundary is the block's six faces, L^2 each. */
    pt_surfmesh ob;
    CHECK_MSG(pt_tetmesh_boundary(out, &ob, err, sizeof err) == 0, "%s", err);
    double area = 0;
    for (int t = 0; t < ob.ntri; t++) {
        const double *p = ob.vert + 3 * ob.tri[3 * t], *q = ob.vert + 3 * ob.tri[3 * t + 1];
        const double *s = ob.vert + 3 * ob.tri[3 * t + 2];
        double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]}, w[3] = {s[0] - p[0], s[1] - p[1], s[2] - p[2]};
        double cx = u[1] * w[2] - u[2] * w[1], cy = u[2] * w[0] - u[0] * w[2], cz = u[0] * w[1] - u[1] * w[0];
        area += 0.5 * sqrt(cx * cx + cy * cy + cz * cz);
    }
    CHECK_REL(area, 6 * L * L, 1e-9);
    pt_surfmesh_free(&ob);
    free(tri);
    free(slot);
    pt_surfmesh_free(&bd);
    pt_tetmesh_free(&in);
}

typedef struct {
    int nelem;
    double force;  /* N, on the whole sphere (four quarters) */
    double base;   /* N, carried by the base */
    double radius; /* m, midway between the outermost contact node and the nearest free top node */
    int nodes;     /* contact nodes of the quarter */
    int rounds;    /* active-set rounds */
} press_result;

/* Height of the sphere's underside over (x, y); infinite outside its footprint. */
static double sphere_z(double delta, double x, double y)
{
    double r2 = x * x + y * y;
    return r2 < RAD * RAD ? RAD - delta - sqrt(RAD * RAD - r2) : INFINITY;
}

/* The sphere pressed delta (m) into the block. Top nodes within seed (m) of the axis start in
 * contact. */
static press_result press(const pt_tetmesh *mesh, double delta, double seed)
{
    press_result res = {mesh->nelem, 0, 0, 0, 0, 0};
    int nn = mesh->nnode;
    if (nn < 1) return res;
    double zmin = 0, side = 0;
    for (int i = 0; i < nn; i++) zmin = fmin(zmin, mesh->node[3 * i + 2]), side = fmax(side, mesh->node[3 * i]);
    unsigned char *in = calloc((size_t)nn, 1);
    double *u = calloc(3 * (size_t)nn, sizeof *u), *f = malloc(sizeof(double) * 3 * (size_t)nn);
    double *fe = malloc(sizeof(double) * 12 * (size_t)mesh->nelem);
    pt_tled_dirichlet *bc = malloc(sizeof *bc * (size_t)nn);
    for (int i = 0; i < nn; i++) {
        const double *p = mesh->node + 3 * i;
        in[i] = p[2] == 0 && hypot(p[0], p[1]) < seed;
    }
    pt_tled_def def = pt_tled_default_def();
    def.material = (pt_tled_material){1000, 2 * SHEAR * (1 + NU) / (3 * (1 - 2 * NU)), SHEAR};
    pt_implicit_opts opts = pt_implicit_default_opts();
    opts.tol = 1e-6;
    int settled = 0;
    char err[256] = "";
    while (!settled && res.rounds < 20) {
        int nbc = 0;
        for (int i = 0; i < nn; i++) {
            const double *p = mesh->node + 3 * i;
            int mask = (p[2] == zmin ? 7 : 0) | (p[0] == 0 ? 1 : 0) | (p[1] == 0 ? 2 : 0);
            double dz = in[i] ? sphere_z(delta, p[0] + u[3 * i], p[1] + u[3 * i + 1]) : 0;
            if (in[i]) mask |= 4;
            if (mask) bc[nbc++] = (pt_tled_dirichlet){i, mask, {0, 0, dz}};
        }
        def.dirichlet = bc;
        def.ndirichlet = nbc;
        pt_tled_model m;
        pt_tled_state s;
        pt_implicit *im = NULL;
        int ok = pt_tled_compile(mesh, &def, &m, err, sizeof err) == 0;
        if (ok) {
            ok = pt_tled_state_init(&m, &s) == 0 && (im = pt_implicit_create(&m, err, sizeof err)) != NULL;
            if (ok) {
                memcpy(s.u, u, sizeof(double) * 3 * (size_t)nn);
                pt_implicit_report rep;
                ok = pt_implicit_static(&m, im, &s, &opts, &rep, err, sizeof err) == 0;
                memcpy(u, s.u, sizeof(double) * 3 * (size_t)nn);
                if (ok && pt_tled_internal_forces(&m, u, fe, f) != 0)
                    ok = 0, snprintf(err, sizeof err, "an element inverted");
            }
            pt_implicit_free(im);
            pt_tled_state_free(&s);
            pt_tled_model_free(&m);
        }
        res.rounds++;
        CHECK_MSG(ok, "round %d: %s", res.rounds, err);
        if (!ok) break;
        /* f is the force holding each node: downwards where the sphere presses. */
        int changed = 0;
        double gap = 0, fz = 0, fb = 0, r_in = 0, r_out = side;
        for (int i = 0; i < nn; i++) {
            const double *p = mesh->node + 3 * i;
            if (p[2] == zmin) fb += f[3 * i + 2];
            if (p[2] != 0) continue;
            double zs = sphere_z(delta, p[0] + u[3 * i], p[1] + u[3 * i + 1]);
            if (in[i]) {
                fz -= f[3 * i + 2];
                gap = fmax(gap, fabs(u[3 * i + 2] - zs));
                if (f[3 * i + 2] > 0) in[i] = 0, changed++;
            } else if (u[3 * i + 2] > zs) {
                in[i] = 1, changed++;
            }
        }
        res.nodes = 0;
        for (int i = 0; i < nn; i++) {
            const double *p = mesh->node + 3 * i;
            if (p[2] != 0) continue;
            double r = hypot(p[0], p[1]);
            if (in[i]) res.nodes++, r_in = fmax(r_in, r);
            else r_out = fmin(r_out, r);
        }
        res.force = 4 * fz;
        res.base = 4 * fb;
        res.radius = 0.5 * (r_in + r_out);
        settled = !changed && gap <= 1e-3 * delta;
    }
    CHECK_MSG(settled, "active set not settled after %d rounds", res.rounds);
    free(in);
    free(u);
    free(f);
    free(fe);
    free(bc);
    return res;
}

static double hertz_force(double delta)
{
    double E = 2 * SHEAR * (1 + NU);
    return 4.0 / 3.0 * E / (1 - NU * NU) * sqrt(RAD) * pow(delta, 1.5);
}

static const double A_REF = 0.005; /* sqrt(R delta), m */

/* The sphere pressed delta into the n-mesh whose box is 2 a_mesh and block L. */
static press_result press_on(int n, double a_mesh, double L, double delta, double seed)
{
    pt_tetmesh mesh;
    graded_block(&mesh, 2 * a_mesh, n, L);
    press_result r = press(&mesh, delta, seed);
    pt_tetmesh_free(&mesh);
    return r;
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
