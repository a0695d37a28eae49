/* How deep a point lies inside a convex shape, and the way out: the closest point of the surface.
 * libccd's MPR finds a direction out by refining a portal from the shape's centre towards the
 * point, to a tolerance and with a handed order of cross products; on the fetal head's ellipsoid
 * its directions are up to 12 degrees off the surface normal and not mirror images for mirrored
 * points. The primitives here have closed forms (the ellipsoid a one-dimensional root). */
#include "contact_shape.h"

#include <math.h>

/* The closest surface point q of the ellipsoid with semi-axes a to the interior point l: q_i =
 * a_i^2 l_i / (a_i^2 + t) with t in (-min a_i^2, 0] where q lies on the surface. The surface
 * condition falls monotonically in t there, so a bracketed root search finds it; when the point
 * lies in the plane of the smallest axis the root can sit at the end of that interval (the point
 * is nearer the two caps of that axis than the surface's rim), and q has its component along
 * that axis from the surface equation. */
static pt_vec3 ellipsoid_closest(const double a[3], const double l[3])
{
    int m = 0;
    for (int k = 1; k < 3; k++)
        if (a[k] < a[m]) m = k;
    /* Newton on the convex, falling condition, kept inside the bracket [lo, hi] that holds the
     * root (bisecting when a step would leave it): a few steps instead of fifty halvings. */
    double lo = -a[m] * a[m], hi = 0, q[3], t = 0, tol = 1e-15 * a[m] * a[m];
    for (int it = 0; it < 200 && hi - lo > tol; it++) {
        double f = -1, df = 0;
        for (int k = 0; k < 3; k++) {
            double w = 1 / (a[k] * a[k] + t), r = a[k] * l[k] * w;
            f += r * r;
            df -= 2 * r * r * w;
        }
        if (f > 0) lo = t;
        else hi = t;
        if (f == 0) break;
        double next = t - f / df;
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (fabs(next - t) <= tol) {
            t = next;
            break;
        }
        t = next;
    }
    double rest = 1;
    for (int k = 0; k < 3; k++) {
        q[k] = a[k] * a[k] * l[k] / (a[k] * a[k] + t);
        if (k != m) rest -= q[k] * q[k] / (a[k] * a[k]);
    }
    /* the end of the interval: q[m] from the surface, on the point's side */
    double qm = a[m] * sqrt(fmax(0, rest));
    if (fabs(q[m]) < qm) q[m] = l[m] < 0 ? -qm : qm;
    return ptu_v3(q[0], q[1], q[2]);
}

int ptu_convex_depth(const pt_convex_pose *c, pt_vec3 p, pt_vec3 *n, double *depth)
{
    const pt_convex *s = c->shape;
    const double *z = s->size;
    if (c->margin > 0 || s->type == PTT_CONVEX_HULL) return -1;
    pt_vec3 l = ptu_q_unrotate(c->quat, ptu_v3_sub(p, c->pos)), out;
    if (!ptu_convex_may_contain_local(s, l)) return 0;
    double d;
    switch (s->type) {
    case PTT_CONVEX_SPHERE:
    case PTT_CONVEX_CAPSULE: {
        pt_vec3 axis = ptu_v3(0, s->type == PTT_CONVEX_CAPSULE ? fmax(-z[1], fmin(z[1], l.y)) : 0, 0);
        pt_vec3 r = ptu_v3_sub(l, axis);
        double len = ptu_v3_norm(r);
        out = len > 0 ? ptu_v3_scale(r, 1 / len) : ptu_v3(0, 1, 0);
        d = z[0] - len;
        break;
    }
    case PTT_CONVEX_ELLIPSOID: {
        const double lv[3] = {l.x, l.y, l.z};
        pt_vec3 q = ellipsoid_closest(z, lv);
        out = ptu_v3_normalize(ptu_v3(q.x / (z[0] * z[0]), q.y / (z[1] * z[1]), q.z / (z[2] * z[2])));
        d = ptu_v3_norm(ptu_v3_sub(q, l));
        break;
    }
    case PTT_CONVEX_BOX: {
        const double lv[3] = {l.x, l.y, l.z};
        int k = 0;
        for (int j = 1; j < 3; j++)
            if (z[j] - fabs(lv[j]) < z[k] - fabs(lv[k])) k = j;
        double e[3] = {0, 0, 0};
        e[k] = lv[k] < 0 ? -1 : 1;
        out = ptu_v3(e[0], e[1], e[2]);
        d = z[k] - fabs(lv[k]);
        break;
    }
    case PTT_CONVEX_CYLINDER: {
        double rho = sqrt(l.x * l.x + l.z * l.z), side = z[0] - rho, cap = z[1] - fabs(l.y);
        if (cap < side) out = ptu_v3(0, l.y < 0 ? -1 : 1, 0), d = cap;
        else out = rho > 0 ? ptu_v3(l.x / rho, 0, l.z / rho) : ptu_v3(1, 0, 0), d = side;
        break;
    }
    default: return -1;
    }
    *n = ptu_q_rotate(c->quat, out);
    *depth = d;
    return d > 0;
}
