/* The Hertz tests' set-up (contact_hertz_test.c describes it): the graded quarter block, the
 * sphere pressed into it by the implicit solver with a frictionless active set. */
#ifndef PARTUS_TESTS_HERTZ_PRESS_H
#define PARTUS_TESTS_HERTZ_PRESS_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "partus/tled.h"

static const double RAD = 0.05, SHEAR = 66e3;

/* The material and element of a press: nu and the tetrahedron. */
typedef struct {
    double nu;
    ptt_tled_element element;
} solid;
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
static press_result press(const pt_tetmesh *mesh, const solid *sd, double delta, double seed)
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
    def.material = (pt_tled_material){1000, 2 * SHEAR * (1 + sd->nu) / (3 * (1 - 2 * sd->nu)), SHEAR};
    def.element = sd->element;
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

/* Hertz's force at depth delta for Poisson's ratio nu. */
static double hertz_force_nu(double nu, double delta)
{
    double E = 2 * SHEAR * (1 + nu);
    return 4.0 / 3.0 * E / (1 - nu * nu) * sqrt(RAD) * pow(delta, 1.5);
}

static const double A_REF = 0.005; /* sqrt(R delta), m */

/* The sphere pressed delta into the n-mesh whose box is 2 a_mesh and block L. */
static press_result press_with(const solid *sd, int n, double a_mesh, double L, double delta, double seed)
{
    pt_tetmesh mesh;
    graded_block(&mesh, 2 * a_mesh, n, L);
    press_result r = press(&mesh, sd, delta, seed);
    pt_tetmesh_free(&mesh);
    return r;
}

#endif
