/* The largest natural frequency of a deformed TLED mesh, by Lanczos on the mass-normalised
 * tangent with matrix-free products. The stable substep of the compiled model comes from the
 * reference configuration; a mesh stretched several times over stiffens past it. */
#include "partus/tled.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

static int is_fixed(const pt_tled_model *m, int i) { return (m->dmask[i / 3] >> (i % 3)) & 1u; }

static double dot(const double *a, const double *b, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++) s += a[i] * b[i];
    return s;
}

/* The largest eigenvalue of the symmetric tridiagonal matrix with diagonal a[0..k-1] and
 * off-diagonal b[1..k-1], by bisection on the Sturm count of eigenvalues below x. */
static double tridiagonal_largest(const double *a, const double *b, int k)
{
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < k; i++) {
        double r = (i > 0 ? fabs(b[i]) : 0) + (i + 1 < k ? fabs(b[i + 1]) : 0);
        lo = fmin(lo, a[i] - r), hi = fmax(hi, a[i] + r);
    }
    for (int it = 0; it < 200 && hi - lo > 1e-14 * fmax(fabs(hi), fabs(lo)); it++) {
        double x = 0.5 * (lo + hi), q = 1;
        int below = 0;
        for (int i = 0; i < k; i++) {
            q = a[i] - x - (i > 0 ? b[i] * b[i] / q : 0);
            if (q == 0) q = -1e-300;
            below += q < 0;
        }
        if (below == k) hi = x;
        else lo = x;
    }
    return 0.5 * (lo + hi);
}

double pt_tled_max_frequency(const pt_tled_model *m, const double *u, double *fe, double *work, int steps)
{
    const int n = 3 * m->nnode;
    double *f0 = work, *up = work + n, *qp = work + 2 * n, *q = work + 3 * n, *w = work + 4 * n;
    double a[64], b[65];
    if (steps > 64) steps = 64;
    pt_tled_internal_forces(m, u, fe, f0);
    /* A start with no structure of its own, so that it holds some of every mode. */
    for (int i = 0; i < n; i++) {
        uint32_t h = (uint32_t)i * 2654435761u;
        q[i] = is_fixed(m, i) ? 0 : (double)(h >> 8) / (double)(1u << 24) - 0.5;
        qp[i] = 0;
    }
    double nq = sqrt(dot(q, q, n));
    if (!(nq > 0)) return 0;
    for (int i = 0; i < n; i++) q[i] /= nq;
    /* Each product moves the nodes by about 1e-9 of the mesh's size (max_displacement is ten
     * times it): far inside the linear range, far above rounding. */
    const double step_size = 1e-10 * m->max_displacement;
    int k = 0;
    b[0] = 0;
    for (; k < steps; k++) {
        double xmax = 0;
        for (int i = 0; i < n; i++) xmax = fmax(xmax, fabs(q[i]) * sqrt(m->inv_mass[i / 3]));
        double eps = step_size / xmax;
        for (int i = 0; i < n; i++) up[i] = u[i] + eps * q[i] * sqrt(m->inv_mass[i / 3]);
        pt_tled_internal_forces(m, up, fe, w);
        for (int i = 0; i < n; i++) {
            double y = is_fixed(m, i) ? 0 : (w[i] - f0[i]) / eps * sqrt(m->inv_mass[i / 3]);
            if (!isfinite(y)) return -1;
            w[i] = y - b[k] * qp[i];
        }
        a[k] = dot(w, q, n);
        for (int i = 0; i < n; i++) w[i] -= a[k] * q[i];
        b[k + 1] = sqrt(dot(w, w, n));
        if (!(b[k + 1] > 1e-12 * fabs(a[k]))) {
            k++;
            break;
        }
        memcpy(qp, q, (size_t)n * sizeof *q);
        for (int i = 0; i < n; i++) q[i] = w[i] / b[k + 1];
    }
    double lam = tridiagonal_largest(a, b, k);
    return lam > 0 ? sqrt(lam) : 0;
}
