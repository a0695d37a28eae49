/* Compiling a TLED model: per-element shape-function derivatives, volumes, lumped masses,
 * the critical time step and the nodal gather table. */
#include "partus/tled.h"
#include "tled_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

pt_tled_def pt_tled_default_def(void)
{
    pt_tled_def d;
    memset(&d, 0, sizeof d);
    d.material = (pt_tled_material){.density = 1000.0, .bulk = 1.0e6, .shear = 66.0e3};
    d.damping = 0.0;
    d.safety = 0.9;
    d.target_dt = 0.0;
    d.min_jacobian = 0.01;
    d.parallel_min_elems = 2048;
    return d;
}

void pt_tled_model_free(pt_tled_model *m)
{
    free(m->x0);
    free(m->elem);
    free(m->dhdx);
    free(m->vol);
    free(m->nodal_vol);
    free(m->mass);
    free(m->inv_mass);
    free(m->slot_ptr);
    free(m->slot);
    free(m->dmask);
    free(m->dvalue);
    free(m->load);
    memset(m, 0, sizeof *m);
}

static int alloc_model(pt_tled_model *m, int nnode, int nelem)
{
    size_t nn = (size_t)nnode, ne = (size_t)nelem;
    m->nnode = nnode;
    m->nelem = nelem;
    m->x0 = malloc(nn * 3 * sizeof *m->x0);
    m->elem = malloc(ne * 4 * sizeof *m->elem);
    m->dhdx = malloc(ne * 9 * sizeof *m->dhdx);
    m->vol = malloc(ne * sizeof *m->vol);
    m->nodal_vol = calloc(nn, sizeof *m->nodal_vol);
    m->mass = calloc(nn, sizeof *m->mass);
    m->inv_mass = malloc(nn * sizeof *m->inv_mass);
    m->slot_ptr = calloc(nn + 1, sizeof *m->slot_ptr);
    m->slot = malloc(ne * 4 * sizeof *m->slot);
    m->dmask = calloc(nn, 1);
    m->dvalue = calloc(nn * 3, sizeof *m->dvalue);
    m->load = calloc(nn * 3, sizeof *m->load);
    return m->x0 && m->elem && m->dhdx && m->vol && m->nodal_vol && m->mass && m->inv_mass && m->slot_ptr && m->slot &&
                   m->dmask && m->dvalue && m->load
               ? 0
               : -1;
}

static int check_def(const pt_tled_def *d, char *err, size_t errsz)
{
    const pt_tled_material *mt = &d->material;
    if (!(mt->density > 0 && mt->density < 1e6)) {
        ptu_tled_errf(err, errsz, "tled: density %g kg/m^3 must be in (0, 1e6)", mt->density);
        return -1;
    }
    if (!(mt->shear > 0 && mt->shear < 1e12) || !(mt->bulk > 0 && mt->bulk < 1e13)) {
        ptu_tled_errf(err, errsz, "tled: shear %g Pa and bulk %g Pa must be positive and finite", mt->shear, mt->bulk);
        return -1;
    }
    if (d->element != PTT_TLED_LINEAR && d->element != PTT_TLED_ANP) {
        ptu_tled_errf(err, errsz, "tled: element formulation %d is neither linear (%d) nor average nodal pressure (%d)",
                      (int)d->element, PTT_TLED_LINEAR, PTT_TLED_ANP);
        return -1;
    }
    if (!(d->damping >= 0 && d->damping < 1e6)) {
        ptu_tled_errf(err, errsz, "tled: damping %g 1/s must be in [0, 1e6)", d->damping);
        return -1;
    }
    if (!(d->safety > 0 && d->safety <= 1)) {
        ptu_tled_errf(err, errsz, "tled: safety factor %g must be in (0, 1]", d->safety);
        return -1;
    }
    if (!(d->target_dt >= 0 && d->target_dt < 10)) {
        ptu_tled_errf(err, errsz, "tled: target_dt %g s must be in [0, 10)", d->target_dt);
        return -1;
    }
    if (d->mass_scaling != PTT_TLED_MASS_UNIFORM && d->mass_scaling != PTT_TLED_MASS_SELECTIVE) {
        ptu_tled_errf(err, errsz, "tled: mass scaling %d is neither uniform (%d) nor selective (%d)", (int)d->mass_scaling,
                      PTT_TLED_MASS_UNIFORM, PTT_TLED_MASS_SELECTIVE);
        return -1;
    }
    if (d->parallel_min_elems < 0) {
        ptu_tled_errf(err, errsz, "tled: parallel_min_elems %d must be non-negative", d->parallel_min_elems);
        return -1;
    }
    if (!(d->min_jacobian >= 0 && d->min_jacobian < 1)) {
        ptu_tled_errf(err, errsz, "tled: min_jacobian %g must be in [0, 1)", d->min_jacobian);
        return -1;
    }
    return 0;
}

/* Gradients of the barycentric coordinates: with D = [x_a - x_3] (columns a = 0..2),
 * grad h_a is row a of D^-1 and grad h_3 = -(sum of the others). */
static void element_geometry(const pt_tetmesh *mesh, int e, double g[3][3], double *vol)
{
    const int *n = mesh->elem + 4 * e;
    const double *x3 = mesh->node + 3 * n[3];
    double D[3][3];
    for (int a = 0; a < 3; a++) {
        const double *xa = mesh->node + 3 * n[a];
        for (int i = 0; i < 3; i++) D[i][a] = xa[i] - x3[i];
    }
    double c00 = D[1][1] * D[2][2] - D[1][2] * D[2][1];
    double c01 = D[1][2] * D[2][0] - D[1][0] * D[2][2];
    double c02 = D[1][0] * D[2][1] - D[1][1] * D[2][0];
    double det = D[0][0] * c00 + D[0][1] * c01 + D[0][2] * c02;
    double inv = 1.0 / det;
    g[0][0] = c00 * inv;
    g[1][0] = c01 * inv;
    g[2][0] = c02 * inv;
    g[0][1] = (D[0][2] * D[2][1] - D[0][1] * D[2][2]) * inv;
    g[1][1] = (D[0][0] * D[2][2] - D[0][2] * D[2][0]) * inv;
    g[2][1] = (D[0][1] * D[2][0] - D[0][0] * D[2][1]) * inv;
    g[0][2] = (D[0][1] * D[1][2] - D[0][2] * D[1][1]) * inv;
    g[1][2] = (D[0][2] * D[1][0] - D[0][0] * D[1][2]) * inv;
    g[2][2] = (D[0][0] * D[1][1] - D[0][1] * D[1][0]) * inv;
    *vol = fabs(det) / 6.0;
}

/* Central differences are stable for h <= 2 / omega_max, and omega_max of the mesh is at most the
 * largest element frequency (Irons' bound), each element with its own share of the nodal masses;
 * that holds too when each element adds mass of its own. Into w2 (nelem): each element's largest
 * squared frequency, by power iteration on M_e^-1 K_e with the tangent at rest and the unscaled
 * lumped masses rho V / 4; returns the largest. */
static double element_frequencies(const pt_tled_model *m, double *w2)
{
    double wmax2 = 0;
    double *u0 = calloc((size_t)m->nnode * 3, sizeof *u0);
    if (!u0) return 0;
    for (int e = 0; e < m->nelem; e++) {
        double K[144], v[12], w[12], lam = 0;
        w2[e] = 0;
        if (pt_tled_element_tangent(m, e, u0, K) != 0) continue;
        for (int k = 0; k < 12; k++) v[k] = (k % 2 ? 1.0 : -1.0) + 0.1 * k;
        for (int it = 0; it < 40; it++) {
            double nv = 0, vw = 0;
            for (int p = 0; p < 12; p++) {
                w[p] = 0;
                for (int q = 0; q < 12; q++) w[p] += K[12 * p + q] * v[q];
            }
            for (int p = 0; p < 12; p++) nv += v[p] * v[p], vw += v[p] * w[p];
            lam = vw / nv;
            double nw = 0;
            for (int p = 0; p < 12; p++) nw += w[p] * w[p];
            nw = sqrt(nw);
            if (!(nw > 0)) break;
            for (int p = 0; p < 12; p++) v[p] = w[p] / nw;
        }
        w2[e] = lam / (m->material.density * m->vol[e] / 4.0);
        wmax2 = fmax(wmax2, w2[e]);
    }
    free(u0);
    return wmax2;
}

/* Adds mass so that the substep reaches def->target_dt: one density factor for all, or for
 * each element the factor (at least 1) that brings its own frequency, with its share of the
 * nodal masses, to the target. Sets dt_stable and mass_scale; m->mass holds rho V / 4 sums. */
static void scale_masses(pt_tled_model *m, const pt_tled_def *def, const double *w2)
{
    m->mass_scale = 1.0;
    if (!(def->target_dt > m->dt_stable)) return;
    double physical = 0, scaled = 0;
    for (int n = 0; n < m->nnode; n++) physical += m->mass[n];
    if (def->mass_scaling == PTT_TLED_MASS_SELECTIVE) {
        const double half = def->target_dt / (2.0 * def->safety), rho = m->material.density;
        for (int n = 0; n < m->nnode; n++) m->mass[n] = 0;
        for (int e = 0; e < m->nelem; e++) {
            double q = fmax(1.0, w2[e] * half * half) * rho * m->vol[e] / 4.0;
            for (int a = 0; a < 4; a++) m->mass[m->elem[a * m->nelem + e]] += q;
        }
    } else {
        double f = (def->target_dt / m->dt_stable) * (def->target_dt / m->dt_stable);
        for (int n = 0; n < m->nnode; n++) m->mass[n] *= f;
    }
    for (int n = 0; n < m->nnode; n++) scaled += m->mass[n];
    m->mass_scale = scaled / physical;
    m->dt_stable = def->target_dt;
}

int pt_tled_compile(const pt_tetmesh *mesh, const pt_tled_def *def, pt_tled_model *out, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    if (check_def(def, err, errsz) != 0) return -1;
    if (pt_tetmesh_check(mesh, 1e-6, err, errsz) != 0) return -1;
    pt_tled_model *m = out;
    if (alloc_model(m, mesh->nnode, mesh->nelem) != 0) {
        pt_tled_model_free(m);
        ptu_tled_errf(err, errsz, "tled: out of memory for %d nodes, %d elements", mesh->nnode, mesh->nelem);
        return -1;
    }
    m->material = def->material;
    m->element = def->element;
    m->damping = def->damping;
    m->min_jacobian = def->min_jacobian;
    m->parallel_min_elems = def->parallel_min_elems;
    memcpy(m->x0, mesh->node, (size_t)m->nnode * 3 * sizeof *m->x0);
    int ne = m->nelem;
    double min_alt = INFINITY;
    for (int e = 0; e < ne; e++) {
        double g[3][3], v;
        element_geometry(mesh, e, g, &v);
        for (int a = 0; a < 4; a++) m->elem[a * ne + e] = mesh->elem[4 * e + a];
        for (int a = 0; a < 3; a++)
            for (int i = 0; i < 3; i++) m->dhdx[(3 * a + i) * ne + e] = g[a][i];
        m->vol[e] = v;
        /* The altitude over the face opposite corner a is 1 / |grad h_a|. */
        double gmax = 0;
        for (int a = 0; a < 4; a++) {
            double gx = a < 3 ? g[a][0] : -(g[0][0] + g[1][0] + g[2][0]);
            double gy = a < 3 ? g[a][1] : -(g[0][1] + g[1][1] + g[2][1]);
            double gz = a < 3 ? g[a][2] : -(g[0][2] + g[1][2] + g[2][2]);
            gmax = fmax(gmax, sqrt(gx * gx + gy * gy + gz * gz));
        }
        min_alt = fmin(min_alt, 1.0 / gmax);
        for (int a = 0; a < 4; a++) {
            m->nodal_vol[mesh->elem[4 * e + a]] += v / 4.0;
            m->mass[mesh->elem[4 * e + a]] += def->material.density * v / 4.0;
        }
    }
    const pt_tled_material *mt = &def->material;
    m->wave_speed = sqrt((mt->bulk + 4.0 * mt->shear / 3.0) / mt->density);
    m->min_altitude = min_alt;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int n = 0; n < m->nnode; n++)
        for (int i = 0; i < 3; i++) lo[i] = fmin(lo[i], m->x0[3 * n + i]), hi[i] = fmax(hi[i], m->x0[3 * n + i]);
    m->max_displacement = 10.0 * sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                      (hi[2] - lo[2]) * (hi[2] - lo[2]));
    m->dt_critical = min_alt / m->wave_speed;
    for (int n = 0; n < m->nnode; n++) {
        if (!(m->mass[n] > 0)) {
            ptu_tled_errf(err, errsz, "tled: node %d belongs to no element", n);
            pt_tled_model_free(m);
            return -1;
        }
    }
    double *w2 = malloc((size_t)ne * sizeof *w2);
    if (!w2) {
        pt_tled_model_free(m);
        ptu_tled_errf(err, errsz, "tled: out of memory");
        return -1;
    }
    /* Also a bound for the average nodal pressure element: at rest its nodal volumetric energy,
     * sum V_n K/2 (sum_e w_ne (J_e - 1))^2 with weights w_ne summing to 1, is at most the
     * elements' sum V_e K/2 (J_e - 1)^2 (Jensen), so its stiffness and frequencies are lower. */
    double wmax2 = element_frequencies(m, w2);
    m->dt_bound = 2.0 / sqrt(wmax2);
    m->dt_stable = def->safety * m->dt_bound;
    scale_masses(m, def, w2);
    free(w2);
    for (int n = 0; n < m->nnode; n++) m->inv_mass[n] = 1.0 / m->mass[n];
    /* Slots in element order per node: the gather sums them in this fixed order. */
    for (int k = 0; k < 4 * ne; k++) m->slot_ptr[mesh->elem[k] + 1]++;
    for (int n = 0; n < m->nnode; n++) m->slot_ptr[n + 1] += m->slot_ptr[n];
    int *fill = malloc(((size_t)m->nnode + 1) * sizeof *fill);
    if (!fill) {
        pt_tled_model_free(m);
        ptu_tled_errf(err, errsz, "tled: out of memory");
        return -1;
    }
    memcpy(fill, m->slot_ptr, (size_t)m->nnode * sizeof *fill);
    for (int e = 0; e < ne; e++)
        for (int a = 0; a < 4; a++) m->slot[fill[mesh->elem[4 * e + a]]++] = 3 * (a * ne + e);
    free(fill);
    if (ptu_tled_compile_bc(m, def, err, errsz) != 0) {
        pt_tled_model_free(m);
        return -1;
    }
    return 0;
}
