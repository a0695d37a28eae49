/* Uniaxial stretch and compression of a compressible Neo-Hookean bar with free lateral faces
 * against the closed-form solution, stretches 0.7 to 1.5: lateral stretch and end force within
 * 0.5%, by the implicit static solver at every stretch and by TLED driven to rest at the ends.
 * The bar is short (length 1.25 times its width) so that 30% compression stays below the
 * buckling strain of the clamped-guided column (pi^2 (r/L)^2 ~ 0.5). */
#include "check.h"
#include "partus/tled.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define LX 0.25
#define LY 0.2
#define LZ 0.2

/* Closed form: F = diag(l, b, b), sigma = mu J^-5/3 (B - I1/3 I) + K (J - 1) I, sigma_22 = 0
 * fixes b (bisection), and the end force is the first Piola-Kirchhoff P_11 = J sigma_11 / l
 * times the reference area. */
static double sigma(const pt_tled_material *mt, double l, double b, int axial)
{
    double J = l * b * b, I1 = l * l + 2 * b * b;
    double s = axial ? l * l : b * b;
    return mt->shear * pow(J, -5.0 / 3.0) * (s - I1 / 3.0) + mt->bulk * (J - 1.0);
}

static void closed_form(const pt_tled_material *mt, double l, double *b_out, double *force)
{
    double lo = 0.2, hi = 2.0;
    for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi);
        /* sigma_22 grows with b */
        if (sigma(mt, l, mid, 0) > 0) hi = mid;
        else lo = mid;
    }
    double b = 0.5 * (lo + hi);
    *b_out = b;
    *force = l * b * b * sigma(mt, l, b, 1) / l * LY * LZ;
}

typedef struct {
    pt_tetmesh mesh;
    pt_tled_model m;
    int corner_y; /* node at (0, LY, 0) */
} bar;

static void make_bar(bar *b, double stretch, double damping)
{
    char err[256];
    const double lo[3] = {0, 0, 0}, hi[3] = {LX, LY, LZ};
    CHECK_MSG(pt_mesh_box(&b->mesh, lo, hi, 5, 4, 4, PTT_SPLIT5, err, sizeof err) == 0, "%s", err);
    pt_tled_dirichlet *d = malloc(sizeof *d * b->mesh.nnode);
    int nd = 0;
    for (int n = 0; n < b->mesh.nnode; n++) {
        const double *p = b->mesh.node + 3 * n;
        /* x = 0 face on rollers, one corner pinned, one more corner held in z against rotation */
        if (p[0] == 0) {
            int mask = 1;
            if (p[1] == 0 && p[2] == 0) mask = 7;
            if (p[1] == LY && p[2] == 0) mask = 5, b->corner_y = n;
            d[nd++] = (pt_tled_dirichlet){n, mask, {0, 0, 0}};
        }
        if (p[0] == LX) d[nd++] = (pt_tled_dirichlet){n, 1, {(stretch - 1.0) * LX, 0, 0}};
    }
    pt_tled_def def = pt_tled_default_def();
    def.dirichlet = d, def.ndirichlet = nd;
    def.damping = damping;
    CHECK_MSG(pt_tled_compile(&b->mesh, &def, &b->m, err, sizeof err) == 0, "%s", err);
    free(d);
}

static void free_bar(bar *b)
{
    pt_tled_model_free(&b->m);
    pt_tetmesh_free(&b->mesh);
}

/* Lateral stretch and the axial force carried through the x = LX face. */
static void measure(const bar *b, const double *u, double *lateral, double *force)
{
    double *fe = malloc(sizeof(double) * 12 * b->m.nelem), *f = malloc(sizeof(double) * 3 * b->m.nnode);
    CHECK_EQ_INT(pt_tled_internal_forces(&b->m, u, fe, f), 0);
    double fx = 0;
    for (int n = 0; n < b->m.nnode; n++)
        if (b->mesh.node[3 * n] == LX) fx += f[3 * n];
    *force = fx;
    *lateral = 1.0 + u[3 * b->corner_y + 1] / LY;
    free(fe);
    free(f);
}

static void implicit_matches_closed_form(void)
{
    printf("%8s %12s %12s %14s %14s\n", "stretch", "lateral", "closed form", "force (N)", "closed form");
    for (int k = 0; k <= 8; k++) {
        double l = (7 + k) / 10.0;
        bar b;
        make_bar(&b, l, 0);
        char err[256];
        pt_implicit *im = pt_implicit_create(&b.m, err, sizeof err);
        CHECK_MSG(im != NULL, "%s", err);
        pt_tled_state s;
        CHECK(pt_tled_state_init(&b.m, &s) == 0);
        pt_implicit_report rep;
        CHECK_MSG(pt_implicit_static(&b.m, im, &s, NULL, &rep, err, sizeof err) == 0, "stretch %g: %s", l, err);
        double lat, force, lat_ref, force_ref;
        measure(&b, s.u, &lat, &force);
        closed_form(&b.m.material, l, &lat_ref, &force_ref);
        printf("%8.2f %12.6f %12.6f %14.4f %14.4f\n", l, lat, lat_ref, force, force_ref);
        CHECK_REL(lat, lat_ref, 0.005);
        if (k == 3) CHECK_NEAR(force, 0.0, 1e-9);
        else CHECK_REL(force, force_ref, 0.005);
        pt_tled_state_free(&s);
        pt_implicit_free(im);
        free_bar(&b);
    }
}

static void tled_at_rest_matches_closed_form(void)
{
    const double stretches[2] = {0.7, 1.5};
    for (int k = 0; k < 2; k++) {
        bar b;
        make_bar(&b, stretches[k], 40);
        pt_tled_state s;
        pt_tled_scratch w;
        CHECK(pt_tled_state_init(&b.m, &s) == 0);
        CHECK(pt_tled_scratch_init(&b.m, &w, &s) == 0);
        /* Ramp the prescribed stretch over 0.5 s, then hold for 1.5 s. */
        for (int f = 1; f <= 400; f++) {
            s.load_scale = fmin(1.0, f / 100.0);
            CHECK_EQ_INT(pt_tled_advance(&b.m, &s, &w, 0.005), 0);
        }
        double lat, force, lat_ref, force_ref;
        measure(&b, s.u, &lat, &force);
        closed_form(&b.m.material, stretches[k], &lat_ref, &force_ref);
        printf("TLED stretch %.2f: lateral %.6f (closed form %.6f), force %.4f N (closed form %.4f N)\n", stretches[k],
               lat, lat_ref, force, force_ref);
        CHECK_REL(lat, lat_ref, 0.005);
        CHECK_REL(force, force_ref, 0.005);
        pt_tled_scratch_free(&w);
        pt_tled_state_free(&s);
        free_bar(&b);
    }
}

CHECK_MAIN("tled_uniaxial", CASE(implicit_matches_closed_form), CASE(tled_at_rest_matches_closed_form))
