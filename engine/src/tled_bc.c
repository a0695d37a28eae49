/* Boundary conditions of a TLED model: fixed node sets, nodes near a surface, prescribed
 * displacements, nodal and surface loads. */
#include "partus/tled.h"
#include "tled_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

void ptu_tled_errf(char *err, size_t errsz, const char *fmt, ...)
{
    if (!err || errsz == 0) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errsz, fmt, ap);
    va_end(ap);
}

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Squared distance from p to triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5). */
static double point_triangle_dist2(const double *p, const double *a, const double *b, const double *c)
{
    double ab[3], ac[3], ap[3], q[3];
    for (int i = 0; i < 3; i++) {
        ab[i] = b[i] - a[i];
        ac[i] = c[i] - a[i];
        ap[i] = p[i] - a[i];
    }
    double d1 = dot3(ab, ap), d2 = dot3(ac, ap);
    double s, t;
    if (d1 <= 0 && d2 <= 0) {
        s = 0, t = 0;
    } else {
        double bp[3] = {p[0] - b[0], p[1] - b[1], p[2] - b[2]};
        double d3 = dot3(ab, bp), d4 = dot3(ac, bp);
        double cp[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
        double d5 = dot3(ab, cp), d6 = dot3(ac, cp);
        double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
        if (d3 >= 0 && d4 <= d3) {
            s = 1, t = 0;
        } else if (vc <= 0 && d1 >= 0 && d3 <= 0) {
            s = d1 / (d1 - d3), t = 0;
        } else if (d6 >= 0 && d5 <= d6) {
            s = 0, t = 1;
        } else if (vb <= 0 && d2 >= 0 && d6 <= 0) {
            s = 0, t = d2 / (d2 - d6);
        } else if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
            t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
            s = 1 - t;
        } else {
            double den = 1.0 / (va + vb + vc);
            s = vb * den, t = vc * den;
        }
    }
    for (int i = 0; i < 3; i++) q[i] = a[i] + s * ab[i] + t * ac[i] - p[i];
    return dot3(q, q);
}

static int check_node(const pt_tled_model *m, int n, const char *what, int k, char *err, size_t errsz)
{
    if (n >= 0 && n < m->nnode) return 0;
    ptu_tled_errf(err, errsz, "tled: %s[%d] names node %d outside 0..%d", what, k, n, m->nnode - 1);
    return -1;
}

static int finite3(const double *v) { return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]); }

int ptu_tled_compile_bc(pt_tled_model *m, const pt_tled_def *def, char *err, size_t errsz)
{
    for (int k = 0; k < def->nfixed; k++) {
        if (check_node(m, def->fixed[k], "fixed", k, err, errsz) != 0) return -1;
        m->dmask[def->fixed[k]] = 7;
    }
    if (def->fixed_surface) {
        const pt_surfmesh *s = def->fixed_surface;
        if (!(def->fixed_distance >= 0)) {
            ptu_tled_errf(err, errsz, "tled: fixed_distance %g m must be non-negative", def->fixed_distance);
            return -1;
        }
        for (int t = 0; t < s->ntri; t++) {
            for (int c = 0; c < 3; c++) {
                if (s->tri[3 * t + c] < 0 || s->tri[3 * t + c] >= s->nvert) {
                    ptu_tled_errf(err, errsz, "tled: fixed surface triangle %d names vertex %d outside 0..%d", t,
                                  s->tri[3 * t + c], s->nvert - 1);
                    return -1;
                }
            }
        }
        double d2 = def->fixed_distance * def->fixed_distance;
        for (int n = 0; n < m->nnode; n++) {
            const double *p = m->x0 + 3 * n;
            for (int t = 0; t < s->ntri; t++) {
                const int *v = s->tri + 3 * t;
                if (point_triangle_dist2(p, s->vert + 3 * v[0], s->vert + 3 * v[1], s->vert + 3 * v[2]) <= d2) {
                    m->dmask[n] = 7;
                    break;
                }
            }
        }
    }
    for (int k = 0; k < def->ndirichlet; k++) {
        const pt_tled_dirichlet *d = def->dirichlet + k;
        if (check_node(m, d->node, "dirichlet", k, err, errsz) != 0) return -1;
        if (d->mask < 1 || d->mask > 7 || !finite3(d->disp)) {
            ptu_tled_errf(err, errsz, "tled: dirichlet[%d] needs a mask in 1..7 and a finite displacement", k);
            return -1;
        }
        m->dmask[d->node] |= (unsigned char)d->mask;
        for (int i = 0; i < 3; i++)
            if (d->mask & (1 << i)) m->dvalue[3 * d->node + i] = d->disp[i];
    }
    for (int k = 0; k < def->nloads; k++) {
        const pt_tled_nodal_load *l = def->loads + k;
        if (check_node(m, l->node, "loads", k, err, errsz) != 0) return -1;
        if (!finite3(l->force)) {
            ptu_tled_errf(err, errsz, "tled: loads[%d] has a non-finite force", k);
            return -1;
        }
        for (int i = 0; i < 3; i++) m->load[3 * l->node + i] += l->force[i];
    }
    for (int k = 0; k < def->nsurface_loads; k++) {
        const pt_tled_surface_load *l = def->surface_loads + k;
        for (int c = 0; c < 3; c++)
            if (check_node(m, l->node[c], "surface_loads", k, err, errsz) != 0) return -1;
        if (!finite3(l->traction)) {
            ptu_tled_errf(err, errsz, "tled: surface_loads[%d] has a non-finite traction", k);
            return -1;
        }
        const double *a = m->x0 + 3 * l->node[0], *b = m->x0 + 3 * l->node[1], *c = m->x0 + 3 * l->node[2];
        double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double nx = u[1] * v[2] - u[2] * v[1], ny = u[2] * v[0] - u[0] * v[2], nz = u[0] * v[1] - u[1] * v[0];
        double area = 0.5 * sqrt(nx * nx + ny * ny + nz * nz);
        for (int c2 = 0; c2 < 3; c2++)
            for (int i = 0; i < 3; i++) m->load[3 * l->node[c2] + i] += l->traction[i] * area / 3.0;
    }
    m->nconstrained = 0;
    for (int n = 0; n < m->nnode; n++) m->nconstrained += m->dmask[n] != 0;
    return 0;
}
