/* TLED state and the explicit central-difference advance with rollback. */
#include "partus/tled.h"
#include "tled_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int pt_tled_state_init(const pt_tled_model *m, pt_tled_state *s)
{
    memset(s, 0, sizeof *s);
    size_t n3 = (size_t)m->nnode * 3;
    s->u = calloc(n3, sizeof *s->u);
    s->u_prev = calloc(n3, sizeof *s->u_prev);
    s->f_ext = calloc(n3, sizeof *s->f_ext);
    if (!s->u || !s->u_prev || !s->f_ext) {
        pt_tled_state_free(s);
        return -1;
    }
    s->load_scale = 1.0;
    return 0;
}

void pt_tled_state_free(pt_tled_state *s)
{
    free(s->u);
    free(s->u_prev);
    free(s->f_ext);
    memset(s, 0, sizeof *s);
}

int pt_tled_scratch_init(const pt_tled_model *m, pt_tled_scratch *w, const pt_tled_state *s)
{
    memset(w, 0, sizeof *w);
    size_t n3 = (size_t)m->nnode * 3;
    w->fe = malloc((size_t)m->nelem * 12 * sizeof *w->fe);
    w->p_node = calloc((size_t)m->nnode, sizeof *w->p_node);
    w->good_u = malloc(n3 * sizeof *w->good_u);
    w->good_u_prev = malloc(n3 * sizeof *w->good_u_prev);
    if (!w->fe || !w->p_node || !w->good_u || !w->good_u_prev) {
        pt_tled_scratch_free(w);
        return -1;
    }
    memcpy(w->good_u, s->u, n3 * sizeof *s->u);
    memcpy(w->good_u_prev, s->u_prev, n3 * sizeof *s->u_prev);
    w->good_h = s->h;
    w->good_time = s->time;
    w->good_steps = s->steps;
    return 0;
}

void pt_tled_scratch_free(pt_tled_scratch *w)
{
    free(w->fe);
    free(w->p_node);
    free(w->good_u);
    free(w->good_u_prev);
    memset(w, 0, sizeof *w);
}

static void restore(const pt_tled_model *m, pt_tled_state *s, const pt_tled_scratch *w)
{
    size_t n3 = (size_t)m->nnode * 3;
    memcpy(s->u, w->good_u, n3 * sizeof *s->u);
    memcpy(s->u_prev, w->good_u_prev, n3 * sizeof *s->u_prev);
    s->h = w->good_h;
    s->time = w->good_time;
    s->steps = w->good_steps;
    s->warnings++;
}

int pt_tled_advance(const pt_tled_model *m, pt_tled_state *s, pt_tled_scratch *w, double dt)
{
    if (!(dt > 0) || !isfinite(dt)) return -1;
    double ratio = dt / m->dt_stable;
    int nsub = ratio > 1 ? (int)ceil(ratio * (1.0 - 1e-12)) : 1;
    double h = dt / nsub;
    /* Central-difference coefficients (DESIGN.md 3): U+ = A (R - F) + B U + C U-, with
     * A = (1/m) h^2 / (1 + alpha h / 2), B = 2 / (1 + alpha h / 2), C = (alpha h / 2 - 1) / (1 + alpha h / 2). */
    double c = 0.5 * m->damping * h;
    double A = h * h / (1.0 + c), B = 2.0 / (1.0 + c), C = (c - 1.0) / (1.0 + c);
    /* The velocity (u - u_prev)/h is kept when the substep changes. */
    double rescale = s->h > 0 ? h / s->h : 1.0;
    double ls = s->load_scale;
    const double max_u = m->max_displacement;
    const double h0 = s->h, t0 = s->time;
    const long steps0 = s->steps;
    const int keep = w->good_u != NULL;
    int bad = 0, blown = 0, fail_k = -1;
    /* One team for all substeps. The counters only ever grow and are read after the barrier
     * that completes their substep, and a failure ends every thread's loop at the same k.
     * An inverted element does not fail the advance: retried from the same state, the tissue's
     * own motion would invert it again, every time. It pushes back out instead. */
#pragma omp parallel if (m->nelem >= m->parallel_min_elems)
    for (int k = 0; k < nsub; k++) {
        ptu_tled_elements(m, s->u, w->fe, w->p_node, &bad, NULL);
        if (bad) {
#pragma omp master
            fail_k = k;
            break;
        }
        const int first = k == 0;
        int mine = 0;
#pragma omp for schedule(static) nowait
        for (int n = 0; n < m->nnode; n++) {
            double *u = s->u + 3 * n, *up = s->u_prev + 3 * n;
            if (first) {
                if (keep) {
                    memcpy(w->good_u + 3 * n, u, 3 * sizeof *u);
                    memcpy(w->good_u_prev + 3 * n, up, 3 * sizeof *up);
                }
                for (int i = 0; i < 3; i++) up[i] = u[i] - (u[i] - up[i]) * rescale;
            }
            double f[3];
            ptu_tled_gather(m, w->fe, n, f);
            const double *r = m->load + 3 * n, *fx = s->f_ext + 3 * n, *dv = m->dvalue + 3 * n;
            double am = A * m->inv_mass[n];
            unsigned mask = m->dmask[n];
            for (int i = 0; i < 3; i++) {
                double un = am * (ls * r[i] + fx[i] - f[i]) + B * u[i] + C * up[i];
                if (mask & (1u << i)) un = ls * dv[i];
                mine += !(fabs(un) <= max_u);
                up[i] = u[i];
                u[i] = un;
            }
        }
        if (mine) {
#pragma omp atomic
            blown += mine;
        }
#pragma omp barrier
        if (blown) {
#pragma omp master
            fail_k = k;
            break;
        }
    }
    if (!keep) {
        if (fail_k >= 0) return 1;
    } else {
        /* The good copy holds this advance's start once its first substep passed; after a bad
         * first evaluation it still holds the previous advance's start. */
        if (!(fail_k == 0 && bad)) {
            w->good_h = h0;
            w->good_time = t0;
            w->good_steps = steps0;
        }
        if (fail_k >= 0) {
            restore(m, s, w);
            return 1;
        }
    }
    s->h = h;
    for (int k = 0; k < nsub; k++) s->time += h;
    s->steps += nsub;
    return 0;
}
