/* Support mappings of the convex shapes (van den Bergen, Collision Detection in Interactive 3D
 * Environments, 4.3) and their boxes at a pose. */
#include "contact_shape.h"

#include <stdio.h>
#include <string.h>

#include "partus/model.h"

int ptu_convex_from_shape(int shape, const double *size, pt_convex *out)
{
    memset(out, 0, sizeof *out);
    switch (shape) {
    case PT_SHAPE_SPHERE: out->type = PTT_CONVEX_SPHERE; break;
    case PT_SHAPE_ELLIPSOID: out->type = PTT_CONVEX_ELLIPSOID; break;
    case PT_SHAPE_BOX: out->type = PTT_CONVEX_BOX; break;
    case PT_SHAPE_CAPSULE: out->type = PTT_CONVEX_CAPSULE; break;
    case PT_SHAPE_CYLINDER: out->type = PTT_CONVEX_CYLINDER; break;
    default: return -1;
    }
    memcpy(out->size, size, sizeof out->size);
    return 0;
}

int ptu_convex_check(const pt_convex *s, char *err, size_t errsz)
{
    static const char *names[] = {"sphere", "capsule", "ellipsoid", "box", "hull", "cylinder"};
    int nsize = s->type == PTT_CONVEX_SPHERE                                       ? 1
                : s->type == PTT_CONVEX_CAPSULE || s->type == PTT_CONVEX_CYLINDER ? 2
                : s->type == PTT_CONVEX_HULL                                       ? 0
                                                                                   : 3;
    if ((unsigned)s->type > PTT_CONVEX_CYLINDER) {
        if (err && errsz) snprintf(err, errsz, "shape: unknown type %d", (int)s->type);
        return -1;
    }
    for (int k = 0; k < nsize; k++)
        if (!(s->size[k] > 0 && s->size[k] < 10)) {
            if (err && errsz)
                snprintf(err, errsz, "shape: %s size[%d] = %g m, must lie in (0, 10)", names[s->type], k, s->size[k]);
            return -1;
        }
    if (s->type == PTT_CONVEX_HULL) {
        if (s->npoint < 4 || !s->point) {
            if (err && errsz) snprintf(err, errsz, "shape: hull has %d points, needs at least 4", s->npoint);
            return -1;
        }
        for (int i = 0; i < 3 * s->npoint; i++)
            if (!isfinite(s->point[i])) {
                if (err && errsz) snprintf(err, errsz, "shape: hull point %d is not finite", i / 3);
                return -1;
            }
    }
    return 0;
}

pt_vec3 ptu_convex_support_local(const pt_convex *s, pt_vec3 d)
{
    const double *z = s->size;
    switch (s->type) {
    case PTT_CONVEX_SPHERE: {
        double n = ptu_v3_norm(d);
        return n > 0 ? ptu_v3_scale(d, z[0] / n) : ptu_v3(z[0], 0, 0);
    }
    case PTT_CONVEX_CAPSULE: {
        double n = ptu_v3_norm(d);
        pt_vec3 p = n > 0 ? ptu_v3_scale(d, z[0] / n) : ptu_v3(z[0], 0, 0);
        p.y += d.y >= 0 ? z[1] : -z[1];
        return p;
    }
    case PTT_CONVEX_ELLIPSOID: {
        pt_vec3 e = {z[0] * z[0] * d.x, z[1] * z[1] * d.y, z[2] * z[2] * d.z};
        double n = sqrt(e.x * d.x + e.y * d.y + e.z * d.z);
        return n > 0 ? ptu_v3_scale(e, 1.0 / n) : ptu_v3(z[0], 0, 0);
    }
    case PTT_CONVEX_BOX:
        return ptu_v3(d.x >= 0 ? z[0] : -z[0], d.y >= 0 ? z[1] : -z[1], d.z >= 0 ? z[2] : -z[2]);
    case PTT_CONVEX_CYLINDER: {
        double n = sqrt(d.x * d.x + d.z * d.z);
        pt_vec3 p = n > 0 ? ptu_v3(z[0] * d.x / n, 0, z[0] * d.z / n) : ptu_v3(z[0], 0, 0);
        p.y = d.y >= 0 ? z[1] : -z[1];
        return p;
    }
    case PTT_CONVEX_HULL: {
        int best = 0;
        double bd = -INFINITY;
        for (int i = 0; i < s->npoint; i++) {
            double v = ptu_v3_dot(ptu_v3_load(s->point + 3 * i), d);
            if (v > bd) bd = v, best = i;
        }
        return ptu_v3_load(s->point + 3 * best);
    }
    }
    return ptu_v3(0, 0, 0);
}

pt_vec3 ptu_convex_support(const pt_convex_pose *c, pt_vec3 d)
{
    pt_vec3 l = ptu_convex_support_local(c->shape, ptu_q_unrotate(c->quat, d));
    pt_vec3 p = ptu_v3_add(c->pos, ptu_q_rotate(c->quat, l));
    return c->margin > 0 ? ptu_v3_madd(p, ptu_v3_normalize(d), c->margin) : p;
}

void ptu_convex_aabb(const pt_convex_pose *c, double lo[3], double hi[3])
{
    const pt_convex *s = c->shape;
    pt_mat3 r = ptu_q_to_m3(c->quat);
    double p[3] = {c->pos.x, c->pos.y, c->pos.z};
    for (int k = 0; k < 3; k++) {
        const double *row = r.m + 3 * k;
        double e;
        switch (s->type) {
        case PTT_CONVEX_SPHERE: e = s->size[0]; break;
        case PTT_CONVEX_CAPSULE: e = s->size[0] + fabs(row[1]) * s->size[1]; break;
        case PTT_CONVEX_ELLIPSOID:
            /* Support along world axis k of an ellipsoid: sqrt(sum_j (R_kj a_j)^2). */
            e = sqrt(row[0] * row[0] * s->size[0] * s->size[0] + row[1] * row[1] * s->size[1] * s->size[1] +
                     row[2] * row[2] * s->size[2] * s->size[2]);
            break;
        case PTT_CONVEX_BOX:
            e = fabs(row[0]) * s->size[0] + fabs(row[1]) * s->size[1] + fabs(row[2]) * s->size[2];
            break;
        case PTT_CONVEX_CYLINDER:
            /* The rim disc spans r sqrt(1 - a_k^2) along world axis k, a the body y axis. */
            e = s->size[0] * sqrt(fmax(0.0, 1 - row[1] * row[1])) + fabs(row[1]) * s->size[1];
            break;
        default: {
            pt_vec3 ax = ptu_v3(k == 0, k == 1, k == 2);
            double up = ptu_v3_dot(ptu_convex_support(c, ax), ax) - p[k];
            double dn = p[k] - ptu_v3_dot(ptu_convex_support(c, ptu_v3_neg(ax)), ax);
            lo[k] = p[k] - dn;
            hi[k] = p[k] + up;
            continue;
        }
        }
        lo[k] = p[k] - e - c->margin;
        hi[k] = p[k] + e + c->margin;
    }
}

double ptu_convex_min_radius(const pt_convex *s)
{
    switch (s->type) {
    case PTT_CONVEX_SPHERE:
    case PTT_CONVEX_CAPSULE: return s->size[0];
    case PTT_CONVEX_CYLINDER: return fmin(s->size[0], s->size[1]);
    case PTT_CONVEX_ELLIPSOID:
    case PTT_CONVEX_BOX: return fmin(s->size[0], fmin(s->size[1], s->size[2]));
    case PTT_CONVEX_HULL: {
        double lo[3], hi[3];
        for (int k = 0; k < 3; k++) lo[k] = hi[k] = s->point[k];
        for (int i = 1; i < s->npoint; i++)
            for (int k = 0; k < 3; k++) lo[k] = fmin(lo[k], s->point[3 * i + k]), hi[k] = fmax(hi[k], s->point[3 * i + k]);
        return 0.5 * fmin(hi[0] - lo[0], fmin(hi[1] - lo[1], hi[2] - lo[2]));
    }
    }
    return 0;
}

/* Closest point of triangle abc to the origin (a local copy of Ericson's, distance only). */
static double origin_to_triangle2(pt_vec3 a, pt_vec3 b, pt_vec3 c)
{
    pt_vec3 ab = ptu_v3_sub(b, a), ac = ptu_v3_sub(c, a), ap = ptu_v3_neg(a);
    double d1 = ptu_v3_dot(ab, ap), d2 = ptu_v3_dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return ptu_v3_dot(a, a);
    pt_vec3 bp = ptu_v3_neg(b);
    double d3 = ptu_v3_dot(ab, bp), d4 = ptu_v3_dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return ptu_v3_dot(b, b);
    double vc = d1 * d4 - d3 * d2;
    pt_vec3 q;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        q = ptu_v3_madd(a, ab, d1 / (d1 - d3));
        return ptu_v3_dot(q, q);
    }
    pt_vec3 cp = ptu_v3_neg(c);
    double d5 = ptu_v3_dot(ab, cp), d6 = ptu_v3_dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return ptu_v3_dot(c, c);
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        q = ptu_v3_madd(a, ac, d2 / (d2 - d6));
        return ptu_v3_dot(q, q);
    }
    double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
        q = ptu_v3_madd(b, ptu_v3_sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6)));
        return ptu_v3_dot(q, q);
    }
    double den = 1.0 / (va + vb + vc);
    q = ptu_v3_add(a, ptu_v3_add(ptu_v3_scale(ab, vb * den), ptu_v3_scale(ac, vc * den)));
    return ptu_v3_dot(q, q);
}

static pt_vec3 to_unit(const pt_convex_pose *c, pt_vec3 p, const double *r)
{
    pt_vec3 l = ptu_q_unrotate(c->quat, ptu_v3_sub(p, c->pos));
    return ptu_v3(l.x / r[0], l.y / r[1], l.z / r[2]);
}

int ptu_convex_misses_triangle(const pt_convex_pose *c, pt_vec3 a, pt_vec3 b, pt_vec3 cc)
{
    const pt_convex *s = c->shape;
    if (s->type == PTT_CONVEX_SPHERE || s->type == PTT_CONVEX_ELLIPSOID) {
        const double *z = s->size;
        double r[3] = {z[0], s->type == PTT_CONVEX_SPHERE ? z[0] : z[1], s->type == PTT_CONVEX_SPHERE ? z[0] : z[2]};
        /* Growing by the margin is bounded by growing each semi-axis by it. */
        for (int k = 0; k < 3; k++) r[k] += c->margin;
        return origin_to_triangle2(to_unit(c, a, r), to_unit(c, b, r), to_unit(c, cc, r)) > 1.0;
    }
    double R = ptu_convex_bound_radius(s) + c->margin;
    return origin_to_triangle2(ptu_v3_sub(a, c->pos), ptu_v3_sub(b, c->pos), ptu_v3_sub(cc, c->pos)) > R * R;
}

int ptu_convex_may_contain(const pt_convex_pose *c, pt_vec3 p)
{
    return ptu_convex_may_contain_local(c->shape, ptu_q_unrotate(c->quat, ptu_v3_sub(p, c->pos)));
}

int ptu_convex_may_contain_local(const pt_convex *s, pt_vec3 l)
{
    const double *z = s->size;
    switch (s->type) {
    case PTT_CONVEX_SPHERE: return ptu_v3_dot(l, l) < z[0] * z[0];
    case PTT_CONVEX_ELLIPSOID: {
        double u = l.x / z[0], v = l.y / z[1], w = l.z / z[2];
        return u * u + v * v + w * w < 1;
    }
    case PTT_CONVEX_BOX: return fabs(l.x) < z[0] && fabs(l.y) < z[1] && fabs(l.z) < z[2];
    case PTT_CONVEX_CAPSULE: {
        double y = fmax(-z[1], fmin(z[1], l.y));
        return l.x * l.x + (l.y - y) * (l.y - y) + l.z * l.z < z[0] * z[0];
    }
    case PTT_CONVEX_CYLINDER: return fabs(l.y) < z[1] && l.x * l.x + l.z * l.z < z[0] * z[0];
    case PTT_CONVEX_HULL: {
        double R = ptu_convex_bound_radius(s);
        return ptu_v3_dot(l, l) < R * R;
    }
    }
    return 1;
}

double ptu_convex_bound_radius(const pt_convex *s)
{
    const double *z = s->size;
    switch (s->type) {
    case PTT_CONVEX_SPHERE: return z[0];
    case PTT_CONVEX_CAPSULE: return z[0] + z[1];
    case PTT_CONVEX_CYLINDER: return sqrt(z[0] * z[0] + z[1] * z[1]);
    case PTT_CONVEX_ELLIPSOID: return fmax(z[0], fmax(z[1], z[2]));
    case PTT_CONVEX_BOX: return sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    case PTT_CONVEX_HULL: {
        double r = 0;
        for (int i = 0; i < s->npoint; i++) r = fmax(r, ptu_v3_norm(ptu_v3_load(s->point + 3 * i)));
        return r;
    }
    }
    return 0;
}

int ptu_convex_ncorner(const pt_convex *s)
{
    switch (s->type) {
    case PTT_CONVEX_BOX: return 8;
    case PTT_CONVEX_HULL: return s->npoint;
    case PTT_CONVEX_CAPSULE: return 2;
    case PTT_CONVEX_CYLINDER: return 16;
    default: return 0;
    }
}

double ptu_convex_corner_radius(const pt_convex *s) { return s->type == PTT_CONVEX_CAPSULE ? s->size[0] : 0; }

pt_vec3 ptu_convex_corner(const pt_convex *s, int i)
{
    if (s->type == PTT_CONVEX_HULL) return ptu_v3_load(s->point + 3 * i);
    if (s->type == PTT_CONVEX_CAPSULE) return ptu_v3(0, i ? s->size[1] : -s->size[1], 0);
    if (s->type == PTT_CONVEX_CYLINDER) {
        double a = 2 * PT_PI * (i % 8) / 8.0;
        return ptu_v3(s->size[0] * cos(a), i < 8 ? -s->size[1] : s->size[1], s->size[0] * sin(a));
    }
    return ptu_v3(i & 1 ? s->size[0] : -s->size[0], i & 2 ? s->size[1] : -s->size[1], i & 4 ? s->size[2] : -s->size[2]);
}

void ptu_convex_ccd_support(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *out)
{
    pt_vec3 p = ptu_convex_support(obj, ptu_v3(dir->v[0], dir->v[1], dir->v[2]));
    ccdVec3Set(out, p.x, p.y, p.z);
}

void ptu_convex_ccd_center(const void *obj, ccd_vec3_t *out)
{
    const pt_convex_pose *c = obj;
    pt_vec3 p = c->pos;
    if (c->shape->type == PTT_CONVEX_HULL) {
        /* The hull's points need not be centred on the body origin. */
        pt_vec3 s = ptu_v3(0, 0, 0);
        for (int i = 0; i < c->shape->npoint; i++) s = ptu_v3_add(s, ptu_v3_load(c->shape->point + 3 * i));
        p = ptu_v3_add(p, ptu_q_rotate(c->quat, ptu_v3_scale(s, 1.0 / c->shape->npoint)));
    }
    ccdVec3Set(out, p.x, p.y, p.z);
}
