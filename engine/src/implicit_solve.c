/* Implicit solver on the TLED internal forces: Newton iterations with the tangent assembled
 * sparse (upper triangle) and factorised by CHOLMOD; the symbolic analysis is done once. */
#include "partus/tled.h"
#include "tled_internal.h"

#include <cholmod.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct pt_implicit {
    const pt_tled_model *m;
    cholmod_common c;
    int ndof;
    int *dof;           /* nnode x 3: free dof index, or -1 for a prescribed component */
    cholmod_triplet *T; /* capacity for every element's upper-triangle entries plus the diagonal */
    cholmod_factor *L;
    cholmod_dense *rhs;
    double *u, *u_ok;   /* nnode x 3 */
    double *target;     /* nnode x 3: loads R for this solve */
    double *fe;         /* 12 x nelem */
    double *f;          /* nnode x 3 */
    double *utilde;     /* nnode x 3: inertial reference of a dynamic step */
    double *dc;         /* nnode x 3: move of the prescribed components in this increment */
    double area;        /* (total volume)^(2/3), m^2 */
    /* average nodal pressure element: nodal pressures, one patch's nodes and dJ_n/du */
    double *pn;         /* nnode */
    int *patch;         /* patch_cap */
    double *grad;       /* 3 patch_cap */
    int patch_cap;
};

pt_implicit_opts pt_implicit_default_opts(void) { return (pt_implicit_opts){1e-10, 30, 64}; }

/* Tangent K + kappa M on the free dofs at im->u into a CHOLMOD sparse matrix (NULL if an element
 * is inverted). With dc (nnode x 3, changes of the prescribed components), subtracts the
 * coupling K_fc dc from the right-hand side b (free dofs). */
static cholmod_sparse *assemble(pt_implicit *im, double kappa, const double *dc, double *b)
{
    const pt_tled_model *m = im->m;
    cholmod_triplet *T = im->T;
    int *ti = T->i, *tj = T->j;
    double *tx = T->x;
    size_t nz = 0;
    const int anp = m->element == PTT_TLED_ANP;
    for (int n = 0; n < m->nnode && anp; n++) im->pn[n] = m->material.bulk * ptu_tled_nodal_dilatation(m, im->u, n);
    for (int e = 0; e < m->nelem; e++) {
        double K[144];
        double pbar = 0;
        for (int a = 0; a < 4 && anp; a++) pbar += 0.25 * im->pn[m->elem[a * m->nelem + e]];
        if (ptu_tled_element_tangent_p(m, e, im->u, anp ? &pbar : NULL, K) != 0) return NULL;
        int d[12], gd[12];
        for (int a = 0; a < 4; a++)
            for (int i = 0; i < 3; i++) {
                gd[3 * a + i] = 3 * m->elem[a * m->nelem + e] + i;
                d[3 * a + i] = im->dof[gd[3 * a + i]];
            }
        for (int p = 0; p < 12; p++) {
            if (d[p] < 0) continue;
            for (int q = 0; q < 12; q++) {
                if (d[q] < 0 && dc) b[d[p]] -= K[p * 12 + q] * dc[gd[q]];
                if (d[q] < d[p]) continue;
                ti[nz] = d[p];
                tj[nz] = d[q];
                tx[nz] = K[p * 12 + q];
                nz++;
            }
        }
    }
    /* The nodal volumetric energy V_n K/2 (J_n - 1)^2: V_n K dJ_n/du (dJ_n/du)^T over the patch
     * (its second derivative of J_n goes with the elements' pressure term above). */
    for (int n = 0; n < m->nnode && anp; n++) {
        int np = ptu_tled_patch(m, n, im->patch, im->patch_cap);
        if (ptu_tled_nodal_gradient(m, n, im->u, im->patch, np, im->grad) != 0) return NULL;
        const double kn = m->nodal_vol[n] * m->material.bulk;
        for (int p = 0; p < 3 * np; p++) {
            int gp = 3 * im->patch[p / 3] + p % 3, dp = im->dof[gp];
            if (dp < 0) continue;
            for (int q = 0; q < 3 * np; q++) {
                int gq = 3 * im->patch[q / 3] + q % 3, dq = im->dof[gq];
                double k = kn * im->grad[p] * im->grad[q];
                if (dq < 0 && dc) b[dp] -= k * dc[gq];
                if (dq < dp) continue;
                ti[nz] = dp;
                tj[nz] = dq;
                tx[nz++] = k;
            }
        }
    }
    for (int n = 0; n < m->nnode; n++) {
        for (int i = 0; i < 3; i++) {
            int r = im->dof[3 * n + i];
            if (r < 0) continue;
            ti[nz] = tj[nz] = r;
            tx[nz++] = kappa * m->mass[n];
        }
    }
    T->nnz = nz;
    return cholmod_triplet_to_sparse(T, 0, &im->c);
}

void pt_implicit_free(pt_implicit *im)
{
    if (!im) return;
    if (im->T) cholmod_free_triplet(&im->T, &im->c);
    if (im->L) cholmod_free_factor(&im->L, &im->c);
    if (im->rhs) cholmod_free_dense(&im->rhs, &im->c);
    cholmod_finish(&im->c);
    free(im->dof);
    free(im->u);
    free(im->u_ok);
    free(im->target);
    free(im->fe);
    free(im->f);
    free(im->utilde);
    free(im->dc);
    free(im->pn);
    free(im->patch);
    free(im->grad);
    free(im);
}

pt_implicit *pt_implicit_create(const pt_tled_model *m, char *err, size_t errsz)
{
    pt_implicit *im = calloc(1, sizeof *im);
    if (!im) {
        ptu_tled_errf(err, errsz, "implicit: out of memory");
        return NULL;
    }
    im->m = m;
    cholmod_start(&im->c);
    im->c.print = 0;
    im->c.error_handler = NULL;
    size_t n3 = (size_t)m->nnode * 3;
    im->dof = malloc(n3 * sizeof *im->dof);
    im->u = calloc(n3, sizeof *im->u);
    im->u_ok = calloc(n3, sizeof *im->u_ok);
    im->target = calloc(n3, sizeof *im->target);
    im->f = calloc(n3, sizeof *im->f);
    im->utilde = calloc(n3, sizeof *im->utilde);
    im->dc = calloc(n3, sizeof *im->dc);
    im->fe = malloc((size_t)m->nelem * 12 * sizeof *im->fe);
    if (!im->dof || !im->u || !im->u_ok || !im->target || !im->f || !im->utilde || !im->dc || !im->fe) {
        pt_implicit_free(im);
        ptu_tled_errf(err, errsz, "implicit: out of memory");
        return NULL;
    }
    double vol = 0;
    for (int e = 0; e < m->nelem; e++) vol += m->vol[e];
    im->area = pow(vol, 2.0 / 3.0);
    int nd = 0;
    for (size_t k = 0; k < n3; k++) im->dof[k] = (m->dmask[k / 3] & (1 << (k % 3))) ? -1 : nd++;
    im->ndof = nd;
    if (nd == 0) {
        pt_implicit_free(im);
        ptu_tled_errf(err, errsz, "implicit: every degree of freedom is prescribed");
        return NULL;
    }
    size_t cap = (size_t)m->nelem * 78 + (size_t)nd;
    if (m->element == PTT_TLED_ANP) {
        /* A patch has at most 4 nodes per element around its node. */
        size_t pc = 0;
        for (int n = 0; n < m->nnode; n++) {
            size_t v = 4 * (size_t)(m->slot_ptr[n + 1] - m->slot_ptr[n]);
            if (v > pc) pc = v;
        }
        im->patch_cap = (int)pc;
        im->pn = calloc(n3 / 3, sizeof *im->pn);
        im->patch = malloc(pc * sizeof *im->patch);
        im->grad = malloc(3 * pc * sizeof *im->grad);
        if (!im->pn || !im->patch || !im->grad) {
            pt_implicit_free(im);
            ptu_tled_errf(err, errsz, "implicit: out of memory");
            return NULL;
        }
        for (int n = 0; n < m->nnode; n++) {
            size_t w = 3 * (size_t)ptu_tled_patch(m, n, im->patch, im->patch_cap);
            cap += w * (w + 1) / 2;
        }
    }
    im->T = cholmod_allocate_triplet((size_t)nd, (size_t)nd, cap, 1, CHOLMOD_REAL, &im->c);
    im->rhs = cholmod_zeros((size_t)nd, 1, CHOLMOD_REAL, &im->c);
    if (!im->T || !im->rhs) {
        pt_implicit_free(im);
        ptu_tled_errf(err, errsz, "implicit: out of memory for the tangent of %d dofs", nd);
        return NULL;
    }
    /* The pattern does not depend on the displacement: analyse it at the reference state. */
    cholmod_sparse *A = assemble(im, 1.0, NULL, NULL);
    if (A) im->L = cholmod_analyze(A, &im->c);
    if (A) cholmod_free_sparse(&A, &im->c);
    if (!im->L) {
        pt_implicit_free(im);
        ptu_tled_errf(err, errsz, "implicit: CHOLMOD analysis failed (status %d)", im->c.status);
        return NULL;
    }
    return im;
}

static double free_norm(const pt_implicit *im, const double *v)
{
    double s = 0;
    for (int k = 0; k < 3 * im->m->nnode; k++)
        if (im->dof[k] >= 0) s += v[k] * v[k];
    return sqrt(s);
}

/* Residual target - f(u) - kappa M (u - utilde) into im->f on free dofs; -1 if inverted. */
static int residual(pt_implicit *im, double kappa, double *rnorm, double *scale)
{
    const pt_tled_model *m = im->m;
    if (pt_tled_internal_forces(m, im->u, im->fe, im->f) != 0) return -1;
    double fn = 0, tn = free_norm(im, im->target);
    for (int k = 0; k < 3 * m->nnode; k++) fn += im->f[k] * im->f[k];
    *scale = fmax(sqrt(fn), tn);
    for (int k = 0; k < 3 * m->nnode; k++) {
        double r = im->target[k] - im->f[k] - kappa * m->mass[k / 3] * (im->u[k] - im->utilde[k]);
        im->f[k] = im->dof[k] >= 0 ? r : 0.0;
    }
    *rnorm = free_norm(im, im->f);
    if (kappa > 0) {
        double in = 0;
        for (int k = 0; k < 3 * m->nnode; k++) in = fmax(in, fabs(kappa * m->mass[k / 3] * (im->u[k] - im->utilde[k])));
        *scale = fmax(*scale, in);
    }
    return isfinite(*rnorm) ? 0 : -1;
}

/* Relative to the force norms, with a floor of the force of a 1e-12 strain so that an unloaded
 * state converges despite rounding. */
static int converged(const pt_implicit *im, const pt_implicit_opts *o, double rn, double sc)
{
    return rn <= o->tol * sc + 1e-12 * im->m->material.shear * im->area;
}

/* Newton from im->u. dc (or NULL) moves the prescribed components by that much in the first
 * iteration, with the coupling in the right-hand side so that the move spreads over the body.
 * 0 when converged. */
static int newton(pt_implicit *im, double kappa, const double *dc, const pt_implicit_opts *o, pt_implicit_report *rep)
{
    const pt_tled_model *m = im->m;
    size_t n3 = (size_t)m->nnode * 3;
    double rn, sc;
    if (residual(im, kappa, &rn, &sc) != 0) return -1;
    for (int it = 0; it < o->max_iter; it++) {
        rep->residual = rn / sc;
        if (!dc && converged(im, o, rn, sc)) return 0;
        double *b = im->rhs->x;
        for (size_t k = 0; k < n3; k++)
            if (im->dof[k] >= 0) b[im->dof[k]] = im->f[k];
        cholmod_sparse *A = assemble(im, kappa, dc, b);
        if (!A) return -1;
        int ok = cholmod_factorize(A, im->L, &im->c);
        cholmod_free_sparse(&A, &im->c);
        if (!ok || im->c.status != CHOLMOD_OK || im->L->minor < (size_t)im->ndof) return -1;
        cholmod_dense *du = cholmod_solve(CHOLMOD_A, im->L, im->rhs, &im->c);
        if (!du) return -1;
        const double *x = du->x;
        memcpy(im->u_ok, im->u, n3 * sizeof *im->u);
        rep->iterations++;
        /* Backtracking when the full step inverts an element or increases the residual a lot;
         * the step that moves prescribed components is taken whole. */
        double step = 1.0, rn_new = 0;
        int accepted = 0, tries = dc ? 1 : 12;
        for (int ls = 0; ls < tries && !accepted; ls++, step *= 0.5) {
            for (size_t k = 0; k < n3; k++)
                im->u[k] = im->dof[k] >= 0 ? im->u_ok[k] + step * x[im->dof[k]] : im->u_ok[k] + (dc ? dc[k] : 0.0);
            if (residual(im, kappa, &rn_new, &sc) == 0 && (dc || rn_new < 10.0 * rn || ls == tries - 1)) accepted = 1;
        }
        cholmod_free_dense(&du, &im->c);
        if (!accepted) return -1;
        rn = rn_new;
        dc = NULL;
    }
    rep->residual = rn / sc;
    return converged(im, o, rn, sc) ? 0 : -1;
}

static int check_opts(const pt_implicit_opts *o, char *err, size_t errsz)
{
    if (!(o->tol > 0 && o->tol < 1) || o->max_iter < 1 || o->max_increments < 1) {
        ptu_tled_errf(err, errsz, "implicit: tol must be in (0, 1), max_iter and max_increments at least 1");
        return -1;
    }
    return 0;
}

int pt_implicit_static(const pt_tled_model *m, pt_implicit *im, pt_tled_state *s, const pt_implicit_opts *opts,
                       pt_implicit_report *rep, char *err, size_t errsz)
{
    pt_implicit_report r0 = {0, 0, 0};
    pt_implicit_opts o = opts ? *opts : pt_implicit_default_opts();
    if (!rep) rep = &r0;
    *rep = r0;
    if (im->m != m) {
        ptu_tled_errf(err, errsz, "implicit: solver was created for another model");
        return -1;
    }
    if (check_opts(&o, err, errsz) != 0) return -1;
    size_t n3 = (size_t)m->nnode * 3;
    double *conv = im->utilde; /* the last converged increment (statics has no inertia) */
    double *dc = im->dc;
    memcpy(conv, s->u, n3 * sizeof *conv);
    double done = 0, inc = 1.0;
    int tries = 0;
    while (done < 1.0) {
        double lam = fmin(1.0, done + inc);
        for (size_t k = 0; k < n3; k++) {
            double d_end = s->load_scale * m->dvalue[k];
            im->u[k] = conv[k];
            dc[k] = im->dof[k] >= 0 ? 0.0 : s->u[k] + lam * (d_end - s->u[k]) - conv[k];
            im->target[k] = lam * (s->load_scale * m->load[k] + s->f_ext[k]);
        }
        if (newton(im, 0.0, dc, &o, rep) == 0) {
            memcpy(conv, im->u, n3 * sizeof *conv);
            done = lam;
            rep->increments++;
            inc = fmin(1.0, inc * 2.0);
        } else {
            inc *= 0.5;
            if (++tries > o.max_increments) {
                ptu_tled_errf(err, errsz, "implicit: no static equilibrium found (reached %.3g of the load, residual %.3g)",
                              done, rep->residual);
                return -1;
            }
        }
    }
    memcpy(s->u, conv, n3 * sizeof *s->u);
    memcpy(s->u_prev, conv, n3 * sizeof *s->u_prev);
    return 0;
}

int pt_implicit_step(const pt_tled_model *m, pt_implicit *im, pt_tled_state *s, double h, const pt_implicit_opts *opts,
                     pt_implicit_report *rep, char *err, size_t errsz)
{
    pt_implicit_report r0 = {0, 0, 0};
    pt_implicit_opts o = opts ? *opts : pt_implicit_default_opts();
    if (!rep) rep = &r0;
    *rep = r0;
    if (im->m != m) {
        ptu_tled_errf(err, errsz, "implicit: solver was created for another model");
        return -1;
    }
    if (check_opts(&o, err, errsz) != 0) return -1;
    if (!(h > 0) || !isfinite(h)) {
        ptu_tled_errf(err, errsz, "implicit: step %g s must be positive", h);
        return -1;
    }
    size_t n3 = (size_t)m->nnode * 3;
    double kappa = 1.0 / (h * h) + m->damping / h;
    for (size_t k = 0; k < n3; k++) {
        double v = s->h > 0 ? (s->u[k] - s->u_prev[k]) / s->h : 0.0;
        double up = s->u[k] - v * h;
        /* M (u1 - 2u + up)/h^2 + alpha M (u1 - u)/h = kappa M (u1 - utilde) */
        im->utilde[k] = ((2.0 * s->u[k] - up) / (h * h) + m->damping * s->u[k] / h) / kappa;
        /* Newton starts from the current state: extrapolating the velocity over a long step
         * can land on inverted elements. */
        im->u[k] = s->u[k];
        im->dc[k] = im->dof[k] >= 0 ? 0.0 : s->load_scale * m->dvalue[k] - s->u[k];
        im->target[k] = s->load_scale * m->load[k] + s->f_ext[k];
    }
    if (newton(im, kappa, im->dc, &o, rep) != 0) {
        ptu_tled_errf(err, errsz, "implicit: the dynamic step of %g s did not converge (residual %.3g)", h, rep->residual);
        return -1;
    }
    rep->increments = 1;
    memcpy(s->u_prev, s->u, n3 * sizeof *s->u);
    memcpy(s->u, im->u, n3 * sizeof *s->u);
    s->h = h;
    s->time += h;
    s->steps++;
    return 0;
}
