/* TLED model compile, kernel and step: precomputed quantities against hand values, objectivity,
 * the tangent against finite differences, thread-count determinism, forces through inversion and
 * recovery from it, rollback on a non-finite value. */
#include "check.h"
#include "partus/tled.h"
#include "spec_tissue.h"
#include "eigen_reference.h"
#include "tled_gradient.h"
#include "tled_internal.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

static pt_tetmesh box(int nx, int ny, int nz, ptt_split split)
{
    pt_tetmesh m;
    char err[256];
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 0.5, 0.25};
    int rc = pt_mesh_box(&m, lo, hi, nx, ny, nz, split, err, sizeof err);
    CHECK_MSG(rc == 0, "%s", err);
    return m;
}

static void compile_precomputes(void)
{
    pt_tetmesh mesh = box(4, 2, 2, PTT_SPLIT6);
    pt_tled_def def = pt_tled_default_def();
    pt_tled_model m;
    char err[256];
    CHECK_MSG(pt_tled_compile(&mesh, &def, &m, err, sizeof err) == 0, "%s", err);
    double vol = 0, mass = 0;
    for (int e = 0; e < m.nelem; e++) vol += m.vol[e];
    for (int n = 0; n < m.nnode; n++) mass += m.mass[n];
    CHECK_REL(vol, 0.125, 1e-12);
    CHECK_REL(mass, 125.0, 1e-12);
    /* c = sqrt((K + 4G/3)/rho) = sqrt(1.088e6 / 1000) */
    CHECK_REL(m.wave_speed, 32.984845, 1e-6);
    /* Smallest altitude by brute force: 3 V / largest face area over all elements. */
    double amin = INFINITY;
    for (int e = 0; e < mesh.nelem; e++) {
        const int *n = mesh.elem + 4 * e;
        double amax = 0;
        for (int f = 0; f < 4; f++) {
            const double *p[3];
            for (int k = 0, j = 0; k < 4; k++)
                if (k != f) p[j++] = mesh.node + 3 * n[k];
            double u[3], v[3];
            for (int i = 0; i < 3; i++) u[i] = p[1][i] - p[0][i], v[i] = p[2][i] - p[0][i];
            double cx = u[1] * v[2] - u[2] * v[1], cy = u[2] * v[0] - u[0] * v[2], cz = u[0] * v[1] - u[1] * v[0];
            amax = fmax(amax, 0.5 * sqrt(cx * cx + cy * cy + cz * cz));
        }
        double V = pt_tet_signed_volume(mesh.node + 3 * n[0], mesh.node + 3 * n[1], mesh.node + 3 * n[2], mesh.node + 3 * n[3]);
        amin = fmin(amin, 3 * V / amax);
    }
    CHECK_REL(m.min_altitude, amin, 1e-12);
    CHECK_REL(m.dt_critical, amin / m.wave_speed, 1e-12);
    CHECK_REL(m.dt_stable, 0.9 * m.dt_bound, 1e-12);
    /* The element bound is below the mesh's own limit 2 / omega_max, found here by power
     * iteration on M^-1 K with K v from central differences of the internal forces. */
    int n3 = 3 * m.nnode;
    double *v = malloc(sizeof(double) * n3), *up = malloc(sizeof(double) * n3), *um = malloc(sizeof(double) * n3),
           *fp = malloc(sizeof(double) * n3), *fm = malloc(sizeof(double) * n3), *fe = malloc(sizeof(double) * 12 * m.nelem);
    for (int k = 0; k < n3; k++) v[k] = ((k * 7919) % 13) - 6.0;
    double lam = 0;
    for (int it = 0; it < 300; it++) {
        double nv = 0;
        for (int k = 0; k < n3; k++) nv += v[k] * v[k];
        nv = sqrt(nv);
        for (int k = 0; k < n3; k++) up[k] = 1e-7 * v[k] / nv, um[k] = -up[k];
        pt_tled_internal_forces(&m, up, fe, fp);
        pt_tled_internal_forces(&m, um, fe, fm);
        double num = 0, den = 0, nn = 0;
        for (int k = 0; k < n3; k++) {
            double kv = (fp[k] - fm[k]) / 2e-7 * nv; /* K v */
            num += v[k] * kv, den += v[k] * v[k] * m.mass[k / 3];
            v[k] = kv / m.mass[k / 3];
            nn += v[k] * v[k];
        }
        for (int k = 0; k < n3; k++) v[k] /= sqrt(nn);
        lam = num / den;
    }
    double dt_mesh = 2.0 / sqrt(lam);
    printf("dt_critical %.4g s, element bound %.4g s, mesh limit %.4g s\n", m.dt_critical, m.dt_bound, dt_mesh);
    CHECK(m.dt_bound <= dt_mesh * 1.0001);
    CHECK(m.dt_bound >= 0.5 * dt_mesh);
    CHECK(m.dt_bound < m.dt_critical);
    free(v), free(up), free(um), free(fp), free(fm), free(fe);
    CHECK_NEAR(m.mass_scale, 1.0, 0);
    /* Shape-function gradients sum to zero and reproduce a linear field exactly. */
    for (int e = 0; e < m.nelem; e++) {
        double gsum[3] = {0, 0, 0};
        for (int a = 0; a < 3; a++)
            for (int i = 0; i < 3; i++) gsum[i] += m.dhdx[(3 * a + i) * m.nelem + e];
        int n3 = m.elem[3 * m.nelem + e];
        double grad_x0 = 0; /* d(x)/dX from the nodal x values: must be 1 */
        for (int a = 0; a < 3; a++) grad_x0 += (m.x0[3 * m.elem[a * m.nelem + e]] - m.x0[3 * n3]) * m.dhdx[(3 * a) * m.nelem + e];
        CHECK_NEAR(grad_x0, 1.0, 1e-12);
    }
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
}

static void rejects_bad_input(void)
{
    pt_tetmesh mesh = box(2, 1, 1, PTT_SPLIT5);
    pt_tled_def def = pt_tled_default_def();
    pt_tled_model m;
    char err[256] = "";
    /* Inverted element 3: swap two of its nodes. */
    int t = mesh.elem[4 * 3 + 1];
    mesh.elem[4 * 3 + 1] = mesh.elem[4 * 3 + 2];
    mesh.elem[4 * 3 + 2] = t;
    CHECK(pt_tled_compile(&mesh, &def, &m, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "element 3 is inverted") != NULL, "message: %s", err);
    CHECK(m.x0 == NULL && m.nelem == 0);
    mesh.elem[4 * 3 + 2] = mesh.elem[4 * 3 + 1];
    mesh.elem[4 * 3 + 1] = t;
    /* Degenerate element 5: flatten it by moving one node onto the plane of the others. */
    pt_tetmesh flat;
    CHECK(pt_tetmesh_alloc(&flat, 4, 1) == 0);
    double pts[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.3, 0.3, 1e-12};
    memcpy(flat.node, pts, sizeof pts);
    for (int a = 0; a < 4; a++) flat.elem[a] = a;
    CHECK(pt_tled_compile(&flat, &def, &m, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "element 0 is degenerate") != NULL, "message: %s", err);
    pt_tetmesh_free(&flat);
    /* Out-of-range node, bad material, bad boundary condition. */
    mesh.elem[7] = 999;
    CHECK(pt_tled_compile(&mesh, &def, &m, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "element 1 refers to node 999") != NULL, "message: %s", err);
    pt_tetmesh_free(&mesh);
    mesh = box(2, 1, 1, PTT_SPLIT5);
    def.material.shear = -1;
    CHECK(pt_tled_compile(&mesh, &def, &m, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "shear") != NULL, "message: %s", err);
    def = pt_tled_default_def();
    int fixed[1] = {mesh.nnode};
    def.fixed = fixed;
    def.nfixed = 1;
    CHECK(pt_tled_compile(&mesh, &def, &m, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "fixed[0]") != NULL, "message: %s", err);
    def = pt_tled_default_def();
    def.safety = 1.5;
    CHECK(pt_tled_compile(&mesh, &def, &m, err, sizeof err) != 0);
    pt_tetmesh_free(&mesh);
}

/* A rigid rotation and translation produce no internal force (objectivity). */
static void rigid_motion_is_force_free(void)
{
    pt_tetmesh mesh = box(3, 2, 2, PTT_SPLIT5);
    pt_tled_def def = pt_tled_default_def();
    pt_tled_model m;
    char err[256];
    CHECK_MSG(pt_tled_compile(&mesh, &def, &m, err, sizeof err) == 0, "%s", err);
    double *u = malloc(sizeof(double) * 3 * m.nnode), *fe = malloc(sizeof(double) * 12 * m.nelem),
           *f = malloc(sizeof(double) * 3 * m.nnode);
    double c = cos(1.1), s = sin(1.1);
    for (int n = 0; n < m.nnode; n++) {
        const double *X = m.x0 + 3 * n;
        double x = c * X[0] - s * X[1] + 0.3, y = s * X[0] + c * X[1] - 2.0, z = X[2] + 0.7;
        u[3 * n] = x - X[0], u[3 * n + 1] = y - X[1], u[3 * n + 2] = z - X[2];
    }
    CHECK_EQ_INT(pt_tled_internal_forces(&m, u, fe, f), 0);
    double fmax_ = 0;
    for (int k = 0; k < 3 * m.nnode; k++) fmax_ = fmax(fmax_, fabs(f[k]));
    /* Against the force scale of a unit strain: G * element area ~ 66e3 * 0.01 */
    CHECK_NEAR(fmax_, 0.0, 1e-8);
    free(u), free(fe), free(f);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
}

/* The tangent equals central differences of the element forces at a strained state. */
static void tangent_matches_finite_differences(void)
{
    pt_tetmesh mesh;
    CHECK(pt_tetmesh_alloc(&mesh, 4, 1) == 0);
    double pts[12] = {0, 0, 0, 0.1, 0.01, 0, 0.02, 0.09, 0.01, 0.01, 0.02, 0.11};
    memcpy(mesh.node, pts, sizeof pts);
    for (int a = 0; a < 4; a++) mesh.elem[a] = a;
    pt_tled_def def = pt_tled_default_def();
    pt_tled_model m;
    char err[256];
    CHECK_MSG(pt_tled_compile(&mesh, &def, &m, err, sizeof err) == 0, "%s", err);
    double u[12] = {0.01, -0.005, 0.002, -0.003, 0.02, 0.001, 0.004, -0.01, 0.015, -0.002, 0.003, -0.02};
    double K[144], fe[12], fp[12], fm[12];
    CHECK(pt_tled_element_tangent(&m, 0, u, K) == 0);
    double kmax = 0, errmax = 0;
    for (int q = 0; q < 12; q++) {
        double h = 1e-7, up[12], um[12];
        memcpy(up, u, sizeof u);
        memcpy(um, u, sizeof u);
        up[q] += h, um[q] -= h;
        pt_tled_internal_forces(&m, up, fe, fp);
        pt_tled_internal_forces(&m, um, fe, fm);
        for (int p = 0; p < 12; p++) {
            double fd = (fp[p] - fm[p]) / (2 * h);
            kmax = fmax(kmax, fabs(K[12 * p + q]));
            errmax = fmax(errmax, fabs(fd - K[12 * p + q]));
        }
    }
    CHECK_MSG(errmax <= 1e-6 * kmax, "tangent error %g against max entry %g", errmax, kmax);
    /* Symmetric (hyperelastic). */
    for (int p = 0; p < 12; p++)
        for (int q = 0; q < p; q++) CHECK_NEAR(K[12 * p + q], K[12 * q + p], 1e-9 * kmax);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
}

/* A loaded, damped block fixed on one face; parallel: use a thread team however small. */
static void loaded_block_par(pt_tetmesh *mesh, pt_tled_model *m, double load, int parallel)
{
    *mesh = box(6, 3, 3, PTT_SPLIT5);
    int *fixed = malloc(sizeof(int) * mesh->nnode), nf = 0;
    pt_tled_nodal_load *loads = malloc(sizeof *loads * mesh->nnode);
    int nl = 0;
    for (int n = 0; n < mesh->nnode; n++) {
        if (mesh->node[3 * n] == 0) fixed[nf++] = n;
        if (mesh->node[3 * n] == 1) loads[nl++] = (pt_tled_nodal_load){n, {0, -load, 0.3 * load}};
    }
    pt_tled_def def = pt_tled_default_def();
    if (parallel) def.parallel_min_elems = 0;
    def.damping = 20;
    def.fixed = fixed, def.nfixed = nf;
    def.loads = loads, def.nloads = nl;
    char err[256];
    CHECK_MSG(pt_tled_compile(mesh, &def, m, err, sizeof err) == 0, "%s", err);
    free(fixed);
    free(loads);
}

static void loaded_block(pt_tetmesh *mesh, pt_tled_model *m, double load) { loaded_block_par(mesh, m, load, 0); }

static void threads_bit_identical(void)
{
    pt_tetmesh mesh;
    pt_tled_model m;
    loaded_block_par(&mesh, &m, 50, 1);
    double *ref = malloc(sizeof(double) * 3 * m.nnode);
    int counts[3] = {1, 2, 4};
    int saved = omp_get_max_threads();
    for (int t = 0; t < 3; t++) {
        omp_set_num_threads(counts[t]);
        pt_tled_state s;
        pt_tled_scratch w;
        CHECK(pt_tled_state_init(&m, &s) == 0);
        CHECK(pt_tled_scratch_init(&m, &w, &s) == 0);
        for (int k = 0; k < 50; k++) CHECK_EQ_INT(pt_tled_advance(&m, &s, &w, 3.3 * m.dt_stable), 0);
        CHECK_EQ_INT(s.steps, 200);
        double umax = 0;
        for (int k = 0; k < 3 * m.nnode; k++) umax = fmax(umax, fabs(s.u[k]));
        CHECK(umax > 1e-4);
        if (t == 0) memcpy(ref, s.u, sizeof(double) * 3 * m.nnode);
        else CHECK_MSG(memcmp(ref, s.u, sizeof(double) * 3 * m.nnode) == 0, "%d threads differ from 1", counts[t]);
        pt_tled_scratch_free(&w);
        pt_tled_state_free(&s);
    }
    omp_set_num_threads(saved);
    free(ref);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
}

/* The vectorised bound of the largest eigenvalue of C = F^T F holds for a stretched, sheared block
 * with one element turned inside out, and is that eigenvalue where two principal stretches are
 * equal (a pure stretch along x); the volume ratios are the scalar gradient's to the last bit,
 * from any first element. */
static void stretch_bounds_hold_and_volume_ratios_match(void)
{
    pt_tetmesh mesh;
    pt_tled_model m;
    loaded_block(&mesh, &m, 1);
    double *u = malloc(sizeof(double) * 3 * m.nnode);
    double bound[64], J[64];
    for (int field = 0; field < 2; field++) {
        for (int n = 0; n < m.nnode; n++) {
            const double *x = mesh.node + 3 * n;
            if (field == 0) {
                u[3 * n] = 0.3 * x[0] * x[0] + 0.1 * x[1];
                u[3 * n + 1] = -0.2 * x[1] + 0.05 * sin(7 * x[0]);
                u[3 * n + 2] = 0.15 * x[0] * x[2];
            } else {
                u[3 * n] = 0.8 * x[0], u[3 * n + 1] = u[3 * n + 2] = 0;
            }
        }
        if (field == 0) u[3 * m.elem[3 * m.nelem + 5] + 1] += 2.0; /* element 5's last corner, through its face */
        int inverted = 0;
        double worst_gap = 0;
        for (int e0 = 0; e0 + 37 <= m.nelem; e0 += 37) {
            ptu_tled_stretch_bound_block(&m, u, e0, 37, bound, J);
            for (int k = 0; k < 37; k++) {
                double X[9], g[4][3], C[9];
                ptu_tled_element_F(&m, e0 + k, u, X, g);
                for (int a = 0; a < 3; a++)
                    for (int b = 0; b < 3; b++) C[3 * a + b] = X[a] * X[b] + X[3 + a] * X[3 + b] + X[6 + a] * X[6 + b];
                double det = ptu_det3(X), l = power_largest(C);
                inverted += !(det > 0);
                CHECK_MSG(memcmp(&det, &J[k], sizeof det) == 0, "element %d: J %.17g against %.17g", e0 + k, det, J[k]);
                CHECK_MSG(bound[k] >= l, "element %d: bound %.17g below the eigenvalue %.17g", e0 + k, bound[k], l);
                worst_gap = fmax(worst_gap, (bound[k] - l) / l);
            }
        }
        if (field == 0) CHECK(inverted > 0);
        else CHECK_MSG(worst_gap < 1e-9, "uniaxial stretch: bound %.3g above the eigenvalue", worst_gap);
    }
    free(u);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
}

static void substeps_follow_critical_step(void)
{
    pt_tetmesh mesh;
    pt_tled_model m;
    loaded_block(&mesh, &m, 1);
    pt_tled_state s;
    pt_tled_scratch w;
    CHECK(pt_tled_state_init(&m, &s) == 0);
    CHECK(pt_tled_scratch_init(&m, &w, &s) == 0);
    CHECK_EQ_INT(pt_tled_advance(&m, &s, &w, 10 * m.dt_stable), 0);
    CHECK_EQ_INT(s.steps, 10);
    CHECK_EQ_INT(pt_tled_advance(&m, &s, &w, 2.5 * m.dt_stable), 0);
    CHECK_EQ_INT(s.steps, 13);
    CHECK(s.h <= m.dt_stable);
    CHECK_REL(s.time, 12.5 * m.dt_stable, 1e-12);
    CHECK_EQ_INT(pt_tled_advance(&m, &s, &w, 0), -1);
    CHECK_EQ_INT(pt_tled_advance(&m, &s, &w, NAN), -1);
    CHECK_EQ_INT(s.steps, 13);
    pt_tled_scratch_free(&w);
    pt_tled_state_free(&s);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
}

/* Internal forces against central differences of the strain energy, for both element
 * formulations, with one corner of a cell moved towards the opposite corner and past it: the
 * elements around it go through J = 0.2, where the isochoric term changes form, to J = 0 and
 * below. The forces stay the energy's gradient, finite, and push the corner back. */
static void forces_are_the_energy_gradient_through_inversion(void)
{
    for (int anp = 0; anp < 2; anp++) {
        pt_tetmesh mesh = box(1, 1, 1, PTT_SPLIT6);
        pt_tled_def def = pt_tled_default_def();
        def.element = anp ? PTT_TLED_ANP : PTT_TLED_LINEAR;
        pt_tled_model m;
        char err[256];
        CHECK_MSG(pt_tled_compile(&mesh, &def, &m, err, sizeof err) == 0, "%s", err);
        int n3 = 3 * m.nnode, corner = -1;
        for (int n = 0; n < m.nnode; n++)
            if (m.x0[3 * n] == 1 && m.x0[3 * n + 1] == 0.5 && m.x0[3 * n + 2] == 0.25) corner = n;
        CHECK(corner >= 0);
        double *u = calloc(n3, sizeof *u), *f = malloc(sizeof(double) * n3), *fe = malloc(sizeof(double) * 12 * m.nelem);
        const double travel[] = {0.5, 0.8, 0.85, 0.95, 1.0, 1.2};
        for (int t = 0; t < 6; t++) {
            for (int i = 0; i < 3; i++) u[3 * corner + i] = -travel[t] * m.x0[3 * corner + i];
            int inverted = pt_tled_internal_forces(&m, u, fe, f);
            double fbig = 0, err_max = tled_energy_gradient_error(&m, u, f);
            for (int k = 0; k < n3; k++) fbig = fmax(fbig, fabs(f[k]));
            double push = 0; /* the force on the corner along its way back */
            for (int i = 0; i < 3; i++) push -= f[3 * corner + i] * m.x0[3 * corner + i];
            printf("%s, corner %.0f%% of the way: %d inverted, |f| %.4g N, |f - dW/du| %.3g N, pushed back %s\n",
                   anp ? "ANP" : "linear", 100 * travel[t], inverted, fbig, err_max, push > 0 ? "yes" : "no");
            CHECK(isfinite(fbig) && fbig > 0);
            CHECK_MSG(err_max < 1e-5 * fbig, "travel %g: forces off the energy gradient by %g of %g", travel[t],
                      err_max, fbig);
            CHECK_MSG(push > 0, "travel %g: the corner is not pushed back", travel[t]);
            if (travel[t] >= 1.0) CHECK(inverted > 0);
        }
        free(u), free(f), free(fe);
        pt_tled_model_free(&m);
        pt_tetmesh_free(&mesh);
    }
}

/* A node thrown through the elements above it inverts them. The advance does not stop: their
 * restoring force pushes the node back, and the block returns to its reference shape with no
 * element inverted. */
static void a_crushed_block_recovers(void)
{
    pt_tetmesh mesh = box(6, 3, 3, PTT_SPLIT5);
    int *fixed = malloc(sizeof(int) * mesh.nnode), nf = 0, node = -1;
    for (int n = 0; n < mesh.nnode; n++) {
        const double *x = mesh.node + 3 * n;
        if (x[0] == 0) fixed[nf++] = n;
        if (fabs(x[0] - 0.5) < 1e-9 && fabs(x[1] - 0.5 / 3) < 1e-9 && fabs(x[2] - 0.25 / 3) < 1e-9) node = n;
    }
    CHECK(node >= 0);
    pt_tled_def def = pt_tled_default_def();
    def.damping = 50;
    def.fixed = fixed, def.nfixed = nf;
    pt_tled_model m;
    char err[256];
    CHECK_MSG(pt_tled_compile(&mesh, &def, &m, err, sizeof err) == 0, "%s", err);
    free(fixed);
    pt_tled_state s;
    pt_tled_scratch w;
    CHECK(pt_tled_state_init(&m, &s) == 0);
    /* 1.3 layers up, past the node above (a throw of 2 layers needs half the stable substep: the
     * substep is the one at rest, and the stretched elements under the node are stiffer) */
    const double throw_m = 1.3 * 0.25 / 3;
    s.u[3 * node + 2] = s.u_prev[3 * node + 2] = throw_m;
    CHECK(pt_tled_scratch_init(&m, &w, &s) == 0);
    int n3 = 3 * m.nnode;
    double *f = malloc(sizeof(double) * n3), *fe = malloc(sizeof(double) * 12 * m.nelem);
    int inverted = pt_tled_internal_forces(&m, s.u, fe, f);
    CHECK(inverted > 0);
    int refused = 0;
    for (int k = 0; k < 1000; k++) refused += pt_tled_advance(&m, &s, &w, 2 * m.dt_stable) != 0;
    double umax = 0;
    for (int k = 0; k < n3; k++) umax = fmax(umax, fabs(s.u[k]));
    int after = pt_tled_internal_forces(&m, s.u, fe, f);
    printf("%d elements inverted at the start; after %.3f s: %d refused advances, %d inverted, |u| max %.2g m\n",
           inverted, s.time, refused, after, umax);
    CHECK_EQ_INT(refused, 0);
    CHECK_EQ_INT(s.warnings, 0);
    CHECK_EQ_INT(after, 0);
    CHECK(umax < 1e-2 * throw_m);
    free(f), free(fe);
    pt_tled_scratch_free(&w);
    pt_tled_state_free(&s);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
}

static int all_finite(const double *v, int n)
{
    for (int k = 0; k < n; k++)
        if (!isfinite(v[k])) return 0;
    return 1;
}

/* A non-finite load makes a non-finite value: the advance is rolled back to its start, and the
 * next one (from that good state, with the load gone) passes. Without a good copy nothing is
 * rolled back. */
static void a_non_finite_value_rolls_back(void)
{
    pt_tetmesh mesh;
    pt_tled_model m;
    loaded_block(&mesh, &m, 1);
    pt_tled_state s;
    pt_tled_scratch w;
    CHECK(pt_tled_state_init(&m, &s) == 0);
    CHECK(pt_tled_scratch_init(&m, &w, &s) == 0);
    int n3 = 3 * m.nnode;
    for (int k = 0; k < 5; k++) CHECK_EQ_INT(pt_tled_advance(&m, &s, &w, 5 * m.dt_stable), 0);
    double *before = malloc(sizeof(double) * n3);
    memcpy(before, s.u, sizeof(double) * n3);
    long steps = s.steps;
    s.f_ext[3 * (m.nnode - 1)] = NAN;
    CHECK_EQ_INT(pt_tled_advance(&m, &s, &w, 5 * m.dt_stable), 1);
    CHECK_EQ_INT(s.warnings, 1);
    CHECK(s.steps == steps);
    CHECK(memcmp(before, s.u, sizeof(double) * n3) == 0);
    s.f_ext[3 * (m.nnode - 1)] = 0;
    CHECK_EQ_INT(pt_tled_advance(&m, &s, &w, 5 * m.dt_stable), 0);
    CHECK(all_finite(s.u, n3));
    /* Without the good copy (a caller that keeps its own, as pt_step does) the failed advance
     * is reported and left as it is, for that caller to restore. */
    pt_tled_scratch bare = w;
    bare.good_u = bare.good_u_prev = NULL;
    memcpy(before, s.u, sizeof(double) * n3);
    steps = s.steps;
    s.f_ext[3 * (m.nnode - 1)] = NAN;
    CHECK_EQ_INT(pt_tled_advance(&m, &s, &bare, 5 * m.dt_stable), 1);
    CHECK_EQ_INT(s.warnings, 1);
    CHECK(s.steps == steps);
    CHECK(!all_finite(s.u, n3));
    free(before);
    pt_tled_scratch_free(&w);
    pt_tled_state_free(&s);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
}

/* An explicit step beyond the stable one grows through finite values before it overflows: the
 * block's physical masses stepped at three times their stable substep. The advance in which a
 * node passes max_displacement (ten times the mesh's extent) is rolled back like a non-finite
 * one, so the state kept is the last one before it, still finite and within that bound. */
static void a_runaway_rolls_back(void)
{
    pt_tetmesh mesh;
    pt_tled_model m;
    loaded_block(&mesh, &m, 1);
    CHECK_MSG(m.max_displacement > 10.0 && m.max_displacement < 12.0, "%g m (the block's diagonal is 1.15 m)",
              m.max_displacement);
    pt_tled_state s;
    pt_tled_scratch w;
    CHECK(pt_tled_state_init(&m, &s) == 0);
    CHECK(pt_tled_scratch_init(&m, &w, &s) == 0);
    const double h = 3 * m.dt_stable;
    m.dt_stable = h;
    int n3 = 3 * m.nnode, k = 0, rc = 0;
    for (; k < 100000 && rc == 0; k++) rc = pt_tled_advance(&m, &s, &w, h);
    CHECK_EQ_INT(rc, 1);
    double umax = 0;
    for (int i = 0; i < n3; i++) umax = fmax(umax, fabs(s.u[i]));
    printf("runaway caught after %d substeps; largest displacement kept %g m\n", k, umax);
    CHECK(all_finite(s.u, n3));
    CHECK(umax <= m.max_displacement);
    CHECK_EQ_INT(s.warnings, 1);
    pt_tled_scratch_free(&w);
    pt_tled_state_free(&s);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
}

static void mass_scaling_reports_factor(void)
{
    pt_tetmesh mesh = box(4, 2, 2, PTT_SPLIT6);
    pt_tled_def def = pt_tled_default_def();
    pt_tled_model m0, m;
    char err[256];
    CHECK(pt_tled_compile(&mesh, &def, &m0, err, sizeof err) == 0);
    def.target_dt = 4 * m0.dt_stable;
    CHECK(pt_tled_compile(&mesh, &def, &m, err, sizeof err) == 0);
    CHECK_REL(m.mass_scale, 16.0, 1e-12);
    CHECK_REL(m.dt_stable, def.target_dt, 1e-15);
    CHECK_REL(m.mass[5], 16.0 * m0.mass[5], 1e-12);
    /* A target below the stable step changes nothing. */
    pt_tled_model_free(&m);
    def.target_dt = 0.5 * m0.dt_stable;
    CHECK(pt_tled_compile(&mesh, &def, &m, err, sizeof err) == 0);
    CHECK_NEAR(m.mass_scale, 1.0, 0);
    pt_tled_model_free(&m);
    pt_tled_model_free(&m0);
    pt_tetmesh_free(&mesh);
}

/* Undamped free vibration about the state s (a copy is stepped from a small smooth displacement
 * off it, one substep of h at a time whatever m's stable substep): the largest displacement from s
 * over nsub substeps, over the starting one (inf when it blew up). */
static double vibration_growth_about(const pt_tled_model *m0, const pt_tled_state *s, double h, int nsub)
{
    pt_tled_model m = *m0;
    m.dt_stable = h;
    pt_tled_state v;
    pt_tled_scratch w;
    CHECK(pt_tled_state_init(&m, &v) == 0);
    v.load_scale = s->load_scale;
    double d0 = 0, dmax = 0;
    for (int n = 0; n < m.nnode; n++) {
        const double *x = m.x0 + 3 * n;
        for (int i = 0; i < 3; i++) {
            double p = (m.dmask[n] >> i) & 1u ? 0 : 1e-6 * sin(3.0 * x[0] + 1.0 + i) * cos(5.0 * x[1] + 7.0 * x[2]);
            v.u[3 * n + i] = v.u_prev[3 * n + i] = s->u[3 * n + i] + p;
            d0 = fmax(d0, fabs(p));
        }
    }
    CHECK(pt_tled_scratch_init(&m, &w, &v) == 0);
    for (int k = 0; k < nsub && isfinite(dmax); k++) {
        if (pt_tled_advance(&m, &v, &w, h) != 0) dmax = INFINITY;
        for (int i = 0; i < 3 * m.nnode && isfinite(dmax); i++) dmax = fmax(dmax, fabs(v.u[i] - s->u[i]));
        if (dmax > 1e6 * d0) dmax = INFINITY;
    }
    pt_tled_scratch_free(&w);
    pt_tled_state_free(&v);
    return dmax / d0;
}

/* The same about the rest state. */
static double vibration_growth(const pt_tled_model *m, double h, int nsub)
{
    pt_tled_state rest;
    CHECK(pt_tled_state_init(m, &rest) == 0);
    double g = vibration_growth_about(m, &rest, h, nsub);
    pt_tled_state_free(&rest);
    return g;
}

/* A box whose last layer of cells is squeezed to a fifth of its width: its elements alone set
 * the stable step. Asked for twice that step, uniform scaling makes every node four times as
 * heavy; selective scaling adds mass only to the squeezed elements, so nodes away from them
 * keep their physical mass, the mesh as a whole is lighter, and it is still stable at the
 * target: undamped free vibration stays bounded over 4000 substeps. The same mesh with its
 * physical masses at that step blows up, so the bound is what keeps it stable. */
static void selective_mass_scaling_adds_mass_where_needed(void)
{
    pt_tetmesh mesh = box(8, 2, 2, PTT_SPLIT5);
    for (int n = 0; n < mesh.nnode; n++)
        if (mesh.node[3 * n] > 0.9) mesh.node[3 * n] = 0.875 + 0.2 * (mesh.node[3 * n] - 0.875);
    pt_tled_def def = pt_tled_default_def();
    pt_tled_model m0, mu, ms;
    char err[256];
    CHECK_MSG(pt_tled_compile(&mesh, &def, &m0, err, sizeof err) == 0, "%s", err);
    def.target_dt = 2 * m0.dt_stable;
    CHECK(pt_tled_compile(&mesh, &def, &mu, err, sizeof err) == 0);
    def.mass_scaling = PTT_TLED_MASS_SELECTIVE;
    CHECK(pt_tled_compile(&mesh, &def, &ms, err, sizeof err) == 0);
    CHECK_REL(mu.mass_scale, 4.0, 1e-12);
    CHECK_REL(ms.dt_stable, def.target_dt, 1e-15);
    printf("selective mass scaling: %.3f times the physical mass (uniform: %.3f)\n", ms.mass_scale, mu.mass_scale);
    CHECK(ms.mass_scale > 1.0 && ms.mass_scale < 0.5 * mu.mass_scale);
    int far = 0, heavier = 0;
    for (int n = 0; n < mesh.nnode; n++) {
        double x = mesh.node[3 * n], r = ms.mass[n] / m0.mass[n];
        if (x < 0.7) {
            far++;
            CHECK_REL(r, 1.0, 1e-12);
        }
        if (x > 0.89) heavier += r > 1.5;
    }
    CHECK(far > 0 && heavier > 0);
    double g = vibration_growth(&ms, ms.dt_stable, 4000);
    printf("free vibration at the target step: selective %.2f times the start, physical masses %g\n", g,
           vibration_growth(&m0, ms.dt_stable, 4000));
    CHECK(g < 10);
    CHECK(!isfinite(vibration_growth(&m0, ms.dt_stable, 4000)));
    pt_tled_model_free(&m0);
    pt_tled_model_free(&mu);
    pt_tled_model_free(&ms);
    pt_tetmesh_free(&mesh);
}

static void boundary_conditions(void)
{
    pt_tetmesh mesh = box(4, 2, 2, PTT_SPLIT5);
    /* The x = 0 face as a surface a little outside the mesh: nodes within 1 mm of it are fixed. */
    pt_surfmesh wall;
    CHECK(pt_surfmesh_alloc(&wall, 4, 2) == 0);
    double v[12] = {-0.0005, -1, -1, -0.0005, 2, -1, -0.0005, 2, 2, -0.0005, -1, 2};
    int t[6] = {0, 1, 2, 0, 2, 3};
    memcpy(wall.vert, v, sizeof v);
    memcpy(wall.tri, t, sizeof t);
    pt_tled_def def = pt_tled_default_def();
    def.fixed_surface = &wall;
    def.fixed_distance = 0.001;
    pt_tled_surface_load sl[2];
    /* The x = 1 face as two triangles with a traction of 100 Pa along -y: 100 * 0.125 N. */
    sl[0] = (pt_tled_surface_load){{-1, -1, -1}, {0, -100, 0}};
    sl[1] = sl[0];
    int corner[4] = {-1, -1, -1, -1};
    for (int n = 0; n < mesh.nnode; n++) {
        const double *p = mesh.node + 3 * n;
        if (p[0] == 1 && (p[1] == 0 || p[1] == 0.5) && (p[2] == 0 || p[2] == 0.25))
            corner[(p[1] == 0.5) + 2 * (p[2] == 0.25)] = n;
    }
    sl[0].node[0] = corner[0], sl[0].node[1] = corner[1], sl[0].node[2] = corner[3];
    sl[1].node[0] = corner[0], sl[1].node[1] = corner[3], sl[1].node[2] = corner[2];
    def.surface_loads = sl, def.nsurface_loads = 2;
    pt_tled_dirichlet d = {3, 2, {9, 0.01, 9}};
    def.dirichlet = &d, def.ndirichlet = 1;
    pt_tled_model m;
    char err[256];
    CHECK_MSG(pt_tled_compile(&mesh, &def, &m, err, sizeof err) == 0, "%s", err);
    int nfixed = 0;
    for (int n = 0; n < m.nnode; n++) nfixed += m.dmask[n] == 7;
    CHECK_EQ_INT(nfixed, 3 * 3);
    double fy = 0;
    for (int n = 0; n < m.nnode; n++) fy += m.load[3 * n + 1];
    CHECK_REL(fy, -12.5, 1e-12);
    CHECK_EQ_INT(m.dmask[3], 2);
    CHECK_NEAR(m.dvalue[3 * 3 + 1], 0.01, 0);
    CHECK_NEAR(m.dvalue[3 * 3], 0, 0);
    pt_tled_state s;
    CHECK(pt_tled_state_init(&m, &s) == 0);
    CHECK_NEAR(s.u[3 * 3 + 1], 0.0, 0);
    pt_tled_state_free(&s);
    pt_tled_model_free(&m);
    /* A surface triangle naming a missing vertex is an error. */
    wall.tri[1] = 7;
    CHECK(pt_tled_compile(&mesh, &def, &m, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "fixed surface triangle 0") != NULL, "message: %s", err);
    pt_surfmesh_free(&wall);
    pt_tetmesh_free(&mesh);
}

/* Implicit dynamic steps far above the explicit limit stay bounded and settle on the static
 * solution; a rejected step leaves the state as it was. */
static void implicit_steps_settle_on_static(void)
{
    pt_tetmesh mesh;
    pt_tled_model m;
    loaded_block(&mesh, &m, 50);
    char err[256];
    pt_implicit *im = pt_implicit_create(&m, err, sizeof err);
    CHECK_MSG(im != NULL, "%s", err);
    pt_tled_state st, dy;
    CHECK(pt_tled_state_init(&m, &st) == 0);
    CHECK(pt_tled_state_init(&m, &dy) == 0);
    CHECK_MSG(pt_implicit_static(&m, im, &st, NULL, NULL, err, sizeof err) == 0, "%s", err);
    double h = 200 * m.dt_stable, umax = 0;
    for (int k = 0; k < 60; k++) {
        CHECK_MSG(pt_implicit_step(&m, im, &dy, h, NULL, NULL, err, sizeof err) == 0, "%s", err);
        for (int i = 0; i < 3 * m.nnode; i++) umax = fmax(umax, fabs(dy.u[i]));
    }
    double diff = 0, ref = 0;
    for (int i = 0; i < 3 * m.nnode; i++) {
        diff = fmax(diff, fabs(dy.u[i] - st.u[i]));
        ref = fmax(ref, fabs(st.u[i]));
    }
    CHECK(ref > 1e-4);
    CHECK_MSG(diff <= 1e-6 * ref, "implicit dynamics end %g from static (max %g)", diff, ref);
    CHECK(umax < 3 * ref);
    CHECK_EQ_INT(dy.steps, 60);
    CHECK_REL(dy.time, 60 * h, 1e-12);
    /* Bad input: a non-positive step, options out of range, another model's solver. */
    double before = dy.u[3 * (m.nnode - 1) + 1];
    CHECK(pt_implicit_step(&m, im, &dy, -1, NULL, NULL, err, sizeof err) != 0);
    pt_implicit_opts o = pt_implicit_default_opts();
    o.tol = 0;
    CHECK(pt_implicit_static(&m, im, &dy, &o, NULL, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "tol") != NULL, "message: %s", err);
    pt_tled_model other;
    pt_tetmesh mesh2;
    loaded_block(&mesh2, &other, 5);
    CHECK(pt_implicit_static(&other, im, &dy, NULL, NULL, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "another model") != NULL, "message: %s", err);
    CHECK_NEAR(dy.u[3 * (m.nnode - 1) + 1], before, 0);
    CHECK_EQ_INT(dy.steps, 60);
    pt_tled_model_free(&other);
    pt_tetmesh_free(&mesh2);
    pt_tled_state_free(&st);
    pt_tled_state_free(&dy);
    pt_implicit_free(im);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
}

/* A bar fixed at x = 0 with its end x = 1 held at x = stretch (rollers across), brought to
 * equilibrium by the implicit static solver: a state stiffer than the rest. */
static void stretched_bar(pt_tetmesh *mesh, pt_tled_model *m, pt_tled_state *s, double stretch)
{
    *mesh = box(4, 2, 2, PTT_SPLIT5);
    pt_tled_dirichlet *d = malloc(sizeof *d * mesh->nnode);
    int nd = 0;
    for (int n = 0; n < mesh->nnode; n++) {
        double x = mesh->node[3 * n];
        if (x == 0 || x == 1) d[nd++] = (pt_tled_dirichlet){n, x == 0 ? 7 : 1, {x * (stretch - 1), 0, 0}};
    }
    pt_tled_def def = pt_tled_default_def();
    def.dirichlet = d, def.ndirichlet = nd;
    char err[256];
    CHECK_MSG(pt_tled_compile(mesh, &def, m, err, sizeof err) == 0, "%s", err);
    free(d);
    CHECK(pt_tled_state_init(m, s) == 0);
    pt_implicit *im = pt_implicit_create(m, err, sizeof err);
    CHECK_MSG(im != NULL, "%s", err);
    CHECK_MSG(pt_implicit_static(m, im, s, NULL, NULL, err, sizeof err) == 0, "%s", err);
    pt_implicit_free(im);
}

/* The largest eigenvalue of M^-1/2 K M^-1/2 over the free components, K assembled from the
 * element tangents, by cyclic Jacobi rotations: a second method for pt_tled_max_frequency. */
static double assembled_max_frequency(const pt_tled_model *m, const double *u)
{
    int n = 0, *dof = malloc(sizeof(int) * 3 * m->nnode), *at = malloc(sizeof(int) * 3 * m->nnode);
    for (int i = 0; i < 3 * m->nnode; i++) {
        at[i] = (m->dmask[i / 3] >> (i % 3)) & 1u ? -1 : n;
        if (at[i] >= 0) dof[n++] = i;
    }
    double *A = calloc((size_t)n * n, sizeof *A), K[144];
    for (int e = 0; e < m->nelem; e++) {
        CHECK(pt_tled_element_tangent(m, e, u, K) == 0);
        for (int p = 0; p < 12; p++)
            for (int q = 0; q < 12; q++) {
                int gp = at[3 * m->elem[(p / 3) * m->nelem + e] + p % 3];
                int gq = at[3 * m->elem[(q / 3) * m->nelem + e] + q % 3];
                if (gp >= 0 && gq >= 0) A[(size_t)gp * n + gq] += K[12 * p + q];
            }
    }
    for (int p = 0; p < n; p++)
        for (int q = 0; q < n; q++) A[(size_t)p * n + q] *= sqrt(m->inv_mass[dof[p] / 3] * m->inv_mass[dof[q] / 3]);
    for (int sweep = 0; sweep < 30; sweep++) {
        double off = 0;
        for (int p = 0; p < n; p++)
            for (int q = p + 1; q < n; q++) off += A[(size_t)p * n + q] * A[(size_t)p * n + q];
        if (off < 1e-26 * A[0] * A[0]) break;
        for (int p = 0; p < n; p++)
            for (int q = p + 1; q < n; q++) {
                double apq = A[(size_t)p * n + q];
                if (apq == 0) continue;
                double theta = (A[(size_t)q * n + q] - A[(size_t)p * n + p]) / (2 * apq);
                double t = (theta >= 0 ? 1 : -1) / (fabs(theta) + sqrt(theta * theta + 1)), c = 1 / sqrt(t * t + 1),
                       sn = t * c;
                for (int k = 0; k < n; k++) {
                    double akp = A[(size_t)k * n + p], akq = A[(size_t)k * n + q];
                    A[(size_t)k * n + p] = c * akp - sn * akq, A[(size_t)k * n + q] = sn * akp + c * akq;
                }
                for (int k = 0; k < n; k++) {
                    double apk = A[(size_t)p * n + k], aqk = A[(size_t)q * n + k];
                    A[(size_t)p * n + k] = c * apk - sn * aqk, A[(size_t)q * n + k] = sn * apk + c * aqk;
                }
            }
    }
    double lam = 0;
    for (int p = 0; p < n; p++) lam = fmax(lam, A[(size_t)p * n + p]);
    free(A);
    free(dof);
    free(at);
    return sqrt(lam);
}

/* pt_tled_max_frequency at rest and with the bar stretched threefold, against the assembled
 * tangent's eigenvalue (Jacobi) and against the dynamics: undamped free vibration about each
 * state stays bounded at 0.98 of 2 / omega and grows without bound at 1.05 of it. The stretched
 * bar is stiffer: its stable substep is below the one compiled at rest, which therefore blows up. */
static void max_frequency_is_the_stability_limit(void)
{
    pt_tetmesh mesh;
    pt_tled_model m;
    pt_tled_state s;
    stretched_bar(&mesh, &m, &s, 3.0);
    double *fe = malloc(sizeof(double) * 12 * m.nelem), *work = malloc(sizeof(double) * 15 * m.nnode);
    pt_tled_state rest;
    CHECK(pt_tled_state_init(&m, &rest) == 0);
    /* The rest state has the end at x = 1 held at its prescribed place: load_scale 0. */
    rest.load_scale = 0;
    double omega[2];
    const pt_tled_state *states[2] = {&rest, &s};
    for (int k = 0; k < 2; k++) {
        double exact = assembled_max_frequency(&m, states[k]->u);
        double lanczos = pt_tled_max_frequency(&m, states[k]->u, fe, work, 40);
        double few = pt_tled_max_frequency(&m, states[k]->u, fe, work, 8);
        printf("%s: largest frequency %.6g rad/s (Jacobi), %.6g (40 Lanczos steps), %.6g (8)\n",
               k ? "stretched threefold" : "at rest", exact, lanczos, few);
        CHECK_REL(lanczos, exact, 1e-5);
        CHECK(few <= exact * (1 + 1e-6) && few >= 0.9 * exact);
        omega[k] = lanczos;
    }
    CHECK(omega[1] > 1.2 * omega[0]);
    CHECK(2.0 / omega[1] < m.dt_bound);
    for (int k = 0; k < 2; k++) {
        double h = 2.0 / omega[k];
        double below = vibration_growth_about(&m, states[k], 0.98 * h, 4000);
        double above = vibration_growth_about(&m, states[k], 1.05 * h, 4000);
        printf("%s: free vibration at 0.98 of 2/omega %.2f times the start, at 1.05 %g\n",
               k ? "stretched threefold" : "at rest", below, above);
        CHECK(below < 10);
        CHECK(!isfinite(above));
    }
    CHECK(!isfinite(vibration_growth_about(&m, &s, m.dt_bound, 4000)));
    /* Fixed-order sums: the same estimate on any number of threads. */
    pt_tled_model mp = m;
    mp.parallel_min_elems = 0;
    int threads = omp_get_max_threads();
    omp_set_num_threads(2);
    double two = pt_tled_max_frequency(&mp, s.u, fe, work, 8);
    omp_set_num_threads(1);
    double one = pt_tled_max_frequency(&mp, s.u, fe, work, 8);
    omp_set_num_threads(threads);
    CHECK(one == two);
    free(fe);
    free(work);
    pt_tled_state_free(&rest);
    pt_tled_state_free(&s);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
}

/* A scenario's tissue entry: a box fixed below a plane builds into a model; bad entries name
 * their JSON paths, all at once. */
static void scenario_tissue(void)
{
    const char *good = "{\"name\": \"floor\", \"box\": {\"lo_m\": [0, 0, 0], \"hi_m\": [0.04, 0.01, 0.03],"
                       " \"cells\": [4, 2, 3], \"split\": 6}, \"shear_pa\": 50000, \"damping_per_s\": 10,"
                       " \"fix_plane\": {\"normal\": [0, -1, 0], \"offset_m\": -0.005}}";
    json_error_t je;
    json_t *o = json_loads(good, 0, &je);
    CHECK(o != NULL);
    char buf[1024] = "";
    spec_errors e = {buf, sizeof buf, 0, 0};
    spec_tissue t;
    spec_read_tissue(o, "tissues[0]", &t, &e);
    CHECK_MSG(e.count == 0, "%s", buf);
    pt_tetmesh mesh;
    pt_tled_model m;
    char err[512];
    anat_pelves pelves = {0};
    CHECK_MSG(tissue_build(&t, &pelves, &mesh, &m, err, sizeof err) == 0, "%s", err);
    CHECK_EQ_INT(m.nelem, 4 * 2 * 3 * 6);
    CHECK_NEAR(m.material.shear, 50000, 0);
    CHECK_NEAR(m.damping, 10, 0);
    int nfixed = 0;
    for (int n = 0; n < m.nnode; n++) nfixed += m.dmask[n] == 7;
    /* -y <= -0.005: the nodes at y = 0.005 and 0.01, two of the three layers. */
    CHECK_EQ_INT(nfixed, 2 * 5 * 4);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
    json_decref(o);

    const char *bad = "{\"box\": {\"lo_m\": [0, 0, 0], \"hi_m\": [0.04, 0, 0.03], \"cells\": [0, 2, 2.5]},"
                      " \"mesh\": \"x.msh\", \"shear_pa\": -3, \"fix_distance_m\": 0.01, \"colour\": 1}";
    o = json_loads(bad, 0, &je);
    e = (spec_errors){buf, sizeof buf, 0, 0};
    spec_read_tissue(o, "tissues[1]", &t, &e);
    const char *want[] = {"tissues[1].colour", "tissues[1].mesh: give exactly one", "tissues[1].box.cells",
                          "tissues[1].box.hi_m", "tissues[1].shear_pa", "tissues[1].fix_distance_m"};
    for (int k = 0; k < 6; k++) CHECK_MSG(strstr(buf, want[k]) != NULL, "errors lack %s:\n%s", want[k], buf);
    json_decref(o);
    /* A missing mesh file names the tissue and the file. */
    o = json_loads("{\"name\": \"cervix\", \"mesh\": \"/nonexistent/cervix.msh\"}", 0, &je);
    e = (spec_errors){buf, sizeof buf, 0, 0};
    spec_read_tissue(o, "tissues[2]", &t, &e);
    CHECK_EQ_INT(e.count, 0);
    CHECK(tissue_build(&t, &pelves, &mesh, &m, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "tissue 'cervix': /nonexistent/cervix.msh") != NULL, "message: %s", err);
    CHECK(m.x0 == NULL && mesh.node == NULL);
    json_decref(o);
    anat_pelves_free(&pelves);
}

CHECK_MAIN("tled", CASE(compile_precomputes), CASE(rejects_bad_input), CASE(rigid_motion_is_force_free),
           CASE(tangent_matches_finite_differences), CASE(threads_bit_identical), CASE(stretch_bounds_hold_and_volume_ratios_match),
           CASE(substeps_follow_critical_step),
           CASE(forces_are_the_energy_gradient_through_inversion),
           CASE(a_crushed_block_recovers), CASE(a_non_finite_value_rolls_back), CASE(a_runaway_rolls_back), CASE(mass_scaling_reports_factor),
           CASE(selective_mass_scaling_adds_mass_where_needed), CASE(boundary_conditions),
           CASE(implicit_steps_settle_on_static), CASE(max_frequency_is_the_stability_limit), CASE(scenario_tissue))
