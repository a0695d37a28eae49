/* The public view of a scene's soft tissues (partus/tissue.h). */
#include "partus/tissue.h"
#include "partus/error.h"
#include "tissue_model.h"
#include "tled_internal.h"

#include <math.h>
#include <string.h>

int pt_tissue_count(const pt_model *m) { return m->tissues ? m->tissues->ntissue : 0; }

int pt_tissue_index(const pt_model *m, const char *name)
{
    for (int i = 0; i < pt_tissue_count(m); i++)
        if (strcmp(m->tissues->tissue[i].name, name) == 0) return i;
    return -1;
}

int pt_tissue_get(const pt_model *m, int i, pt_tissue_info *out)
{
    if (i < 0 || i >= pt_tissue_count(m)) return PT_ERANGE;
    const pt_tissue *t = &m->tissues->tissue[i];
    out->name = t->name;
    out->nnode = t->tled.nnode;
    out->nelem = t->tled.nelem;
    out->x0 = t->tled.x0;
    out->elem = t->mesh.elem;
    out->ntri = t->surface.ntri;
    out->tri = t->surface.tri;
    out->nfixed = t->tled.nconstrained;
    out->dt_substep = t->tled.dt_stable;
    out->mass_scale = t->tled.mass_scale;
    return PT_OK;
}

const double *pt_tissue_displacement(const pt_model *m, const pt_data *d, int i)
{
    if (i < 0 || i >= pt_tissue_count(m)) return NULL;
    return d->tissue_u + 3 * (size_t)m->tissues->tissue[i].node_adr;
}

int pt_tissue_status_get(const pt_model *m, const pt_data *d, int i, pt_tissue_status *out)
{
    if (i < 0 || i >= pt_tissue_count(m)) return PT_ERANGE;
    const pt_tissue *t = &m->tissues->tissue[i];
    memset(out, 0, sizeof *out);
    for (int j = 0; j < t->nbody; j++) {
        const double *c = &d->tissue_contact[(size_t)(t->contact_adr + j) * PT_TISSUE_CONTACT_STRIDE];
        for (int k = 0; k < 3; k++) out->force[k] += c[k];
        out->contact_mass += c[6];
    }
    const double *clock = d->tissue_clock + (size_t)i * PT_TISSUE_CLOCK_STRIDE;
    out->substeps = (long)clock[2];
    out->rollbacks = (int)clock[3];
    out->substep = clock[0];
    const double *p = d->param + t->param_adr;
    out->max_frequency = clock[4] * sqrt(p[PT_TP_BULK] + 4.0 / 3.0 * p[PT_TP_SHEAR]);
    return PT_OK;
}

/* Largest eigenvalue of a symmetric 3x3 matrix (row-major), by the trigonometric solution of
 * its characteristic cubic (Smith 1961). */
static double largest_eigenvalue(const double A[9])
{
    double p1 = A[1] * A[1] + A[2] * A[2] + A[5] * A[5];
    double q = (A[0] + A[4] + A[8]) / 3.0;
    if (p1 < 1e-30) return fmax(A[0], fmax(A[4], A[8]));
    double a0 = A[0] - q, a4 = A[4] - q, a8 = A[8] - q;
    double p = sqrt((a0 * a0 + a4 * a4 + a8 * a8 + 2.0 * p1) / 6.0);
    double B[9] = {a0 / p, A[1] / p, A[2] / p, A[3] / p, a4 / p, A[5] / p, A[6] / p, A[7] / p, a8 / p};
    double r = 0.5 * (B[0] * (B[4] * B[8] - B[5] * B[7]) - B[1] * (B[3] * B[8] - B[5] * B[6]) +
                      B[2] * (B[3] * B[7] - B[4] * B[6]));
    double phi = r <= -1 ? PT_PI / 3.0 : r >= 1 ? 0.0 : acos(r) / 3.0;
    return q + 2.0 * p * cos(phi);
}

/* The largest eigenvalue of C = F^T F of element e at displacements u. */
static double largest_stretch_squared(const pt_tled_model *tl, int e, const double *u)
{
    double X[9], g[4][3], C[9];
    ptu_tled_element_F(tl, e, u, X, g);
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) C[3 * a + b] = X[a] * X[b] + X[3 + a] * X[3 + b] + X[6 + a] * X[6 + b];
    return largest_eigenvalue(C);
}

/* Elements whose stretch bounds and volume ratios are computed together: the threads' shares. */
#define STRAIN_BLOCK 256

int pt_tissue_strain_get(const pt_model *m, const pt_data *d, int i, pt_tissue_strain *out)
{
    *out = (pt_tissue_strain){NAN, -1, -1};
    if (i < 0 || i >= pt_tissue_count(m)) return PT_ERANGE;
    const pt_tled_model *tl = &m->tissues->tissue[i].tled;
    const double *u = pt_tissue_displacement(m, d, i);
    double best = 0;
    int inverted = 0, best_e = -1;
    const int nblk = (tl->nelem + STRAIN_BLOCK - 1) / STRAIN_BLOCK;
    /* Each thread keeps its largest (the first element of it, in its share), and the largest of
     * those wins, the lowest element on a tie: the serial loop's answer for any thread count. The
     * shares interleave: the eigenvalues skipped depend on where the stretched elements lie. An
     * element whose bound cannot beat the best is skipped, which leaves the answer as it is; the
     * block's largest bound is tried first, so that few of its neighbours, whose stretches are
     * close to its own, still can. */
#pragma omp parallel if (tl->nelem >= tl->parallel_min_elems)
    {
        double mine = 0;
        int mine_e = -1, mine_inverted = 0;
#pragma omp for schedule(static, 1) nowait
        for (int blk = 0; blk < nblk; blk++) {
            int e0 = blk * STRAIN_BLOCK, n = tl->nelem - e0 < STRAIN_BLOCK ? tl->nelem - e0 : STRAIN_BLOCK;
            double bound[STRAIN_BLOCK], J[STRAIN_BLOCK];
            ptu_tled_stretch_bound_block(tl, u, e0, n, bound, J);
            int top = 0;
            for (int k = 0; k < n; k++) {
                mine_inverted += !(J[k] > tl->min_jacobian);
                if (bound[k] > bound[top]) top = k;
            }
            if (bound[top] > mine) {
                double l = largest_stretch_squared(tl, e0 + top, u);
                if (l > mine) mine = l, mine_e = e0 + top;
            }
            for (int k = 0; k < n; k++) {
                int e = e0 + k;
                if (k == top || !(bound[k] > mine || (bound[k] == mine && e < mine_e))) continue;
                double l = largest_stretch_squared(tl, e, u);
                if (l > mine || (l == mine && e < mine_e)) mine = l, mine_e = e;
            }
        }
#pragma omp critical
        {
            inverted += mine_inverted;
            if (mine_e >= 0 && (mine > best || (mine == best && mine_e < best_e))) best = mine, best_e = mine_e;
        }
    }
    out->max_stretch_elem = best_e;
    out->max_stretch = sqrt(best);
    out->inverted = inverted;
    return PT_OK;
}

double pt_tissue_max_stretch(const pt_model *m, const pt_data *d, int i, int *elem)
{
    pt_tissue_strain s;
    pt_tissue_strain_get(m, d, i, &s);
    if (elem) *elem = s.max_stretch_elem;
    return s.max_stretch;
}

int pt_tissue_inverted_elements(const pt_model *m, const pt_data *d, int i)
{
    pt_tissue_strain s;
    pt_tissue_strain_get(m, d, i, &s);
    return s.inverted;
}
