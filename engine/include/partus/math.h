/* Small-vector math: vec3, quaternion (stored x, y, z, w), 3x3 matrix (row-major).
 * Everything is double and passed by value; the functions are inline and allocate nothing. */
#ifndef PARTUS_MATH_H
#define PARTUS_MATH_H

#include <math.h>

#define PT_PI 3.14159265358979323846
#define PT_DEG (PT_PI / 180.0) /* multiply degrees by this to get radians */

typedef struct { double x, y, z; } pt_vec3;
typedef struct { double x, y, z, w; } pt_quat;
typedef struct { double m[9]; } pt_mat3; /* row-major: m[3*row + col] */

/* ---- vec3 ---- */
static inline pt_vec3 ptu_v3(double x, double y, double z) { return (pt_vec3){x, y, z}; }
static inline pt_vec3 ptu_v3_load(const double *p) { return (pt_vec3){p[0], p[1], p[2]}; }
static inline void ptu_v3_store(double *p, pt_vec3 a) { p[0] = a.x; p[1] = a.y; p[2] = a.z; }
static inline pt_vec3 ptu_v3_add(pt_vec3 a, pt_vec3 b) { return (pt_vec3){a.x + b.x, a.y + b.y, a.z + b.z}; }
static inline pt_vec3 ptu_v3_sub(pt_vec3 a, pt_vec3 b) { return (pt_vec3){a.x - b.x, a.y - b.y, a.z - b.z}; }
static inline pt_vec3 ptu_v3_scale(pt_vec3 a, double s) { return (pt_vec3){a.x * s, a.y * s, a.z * s}; }
static inline pt_vec3 ptu_v3_neg(pt_vec3 a) { return (pt_vec3){-a.x, -a.y, -a.z}; }
static inline pt_vec3 ptu_v3_madd(pt_vec3 a, pt_vec3 b, double s) /* a + s b */
{
    return (pt_vec3){a.x + s * b.x, a.y + s * b.y, a.z + s * b.z};
}
static inline double ptu_v3_dot(pt_vec3 a, pt_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline pt_vec3 ptu_v3_cross(pt_vec3 a, pt_vec3 b)
{
    return (pt_vec3){a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
static inline double ptu_v3_norm(pt_vec3 a) { return sqrt(ptu_v3_dot(a, a)); }
/* Unit vector along a; the zero vector stays zero. */
static inline pt_vec3 ptu_v3_normalize(pt_vec3 a)
{
    double n = ptu_v3_norm(a);
    return n > 0 ? ptu_v3_scale(a, 1.0 / n) : a;
}

/* ---- quaternion: q = (x, y, z, w), w the scalar part; unit quaternions rotate ---- */
static inline pt_quat ptu_q_identity(void) { return (pt_quat){0, 0, 0, 1}; }
static inline pt_quat ptu_q_load(const double *p) { return (pt_quat){p[0], p[1], p[2], p[3]}; }
static inline void ptu_q_store(double *p, pt_quat q) { p[0] = q.x; p[1] = q.y; p[2] = q.z; p[3] = q.w; }
static inline pt_quat ptu_q_conj(pt_quat q) { return (pt_quat){-q.x, -q.y, -q.z, q.w}; }
static inline double ptu_q_dot(pt_quat a, pt_quat b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }
/* Hamilton product: rotating by b, then by a. */
static inline pt_quat ptu_q_mul(pt_quat a, pt_quat b)
{
    return (pt_quat){
        a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
        a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
        a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
        a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
    };
}
static inline pt_quat ptu_q_normalize(pt_quat q)
{
    double n = sqrt(ptu_q_dot(q, q));
    if (n <= 0) return ptu_q_identity();
    return (pt_quat){q.x / n, q.y / n, q.z / n, q.w / n};
}
/* Rotation by angle (rad) about a unit axis. */
static inline pt_quat ptu_q_axis_angle(pt_vec3 axis, double angle)
{
    double s = sin(0.5 * angle);
    return (pt_quat){axis.x * s, axis.y * s, axis.z * s, cos(0.5 * angle)};
}
/* v rotated by unit quaternion q. */
static inline pt_vec3 ptu_q_rotate(pt_quat q, pt_vec3 v)
{
    pt_vec3 u = {q.x, q.y, q.z};
    pt_vec3 t = ptu_v3_scale(ptu_v3_cross(u, v), 2.0);
    return ptu_v3_add(ptu_v3_add(v, ptu_v3_scale(t, q.w)), ptu_v3_cross(u, t));
}
/* v rotated by the inverse of unit quaternion q. */
static inline pt_vec3 ptu_q_unrotate(pt_quat q, pt_vec3 v) { return ptu_q_rotate(ptu_q_conj(q), v); }
/* Rotation vector (axis times angle, angle in [0, pi]) of a unit quaternion. */
static inline pt_vec3 ptu_q_log(pt_quat q)
{
    if (q.w < 0) q = (pt_quat){-q.x, -q.y, -q.z, -q.w};
    pt_vec3 u = {q.x, q.y, q.z};
    double s = ptu_v3_norm(u);
    if (s < 1e-12) return ptu_v3_scale(u, 2.0); /* small-angle limit */
    return ptu_v3_scale(u, 2.0 * atan2(s, q.w) / s);
}
/* Unit quaternion of a rotation vector. */
static inline pt_quat ptu_q_exp(pt_vec3 r)
{
    double a = ptu_v3_norm(r);
    if (a < 1e-12) return ptu_q_normalize((pt_quat){0.5 * r.x, 0.5 * r.y, 0.5 * r.z, 1.0});
    return ptu_q_axis_angle(ptu_v3_scale(r, 1.0 / a), a);
}
/* q advanced by a world-frame angular velocity w over dt. */
static inline pt_quat ptu_q_integrate(pt_quat q, pt_vec3 w, double dt)
{
    return ptu_q_normalize(ptu_q_mul(ptu_q_exp(ptu_v3_scale(w, dt)), q));
}

/* Swing-twist decomposition of a unit quaternion q about a unit axis a:
 * q = twist * swing, where twist rotates about a and swing rotates about an axis
 * perpendicular to a. The twist is applied last, so the swing is expressed in the
 * frame already turned by the twist (the child's own transverse axes).
 * Well defined for every rotation except a swing of exactly 180 degrees. */
static inline void ptu_swing_twist(pt_quat q, pt_vec3 a, pt_quat *swing, pt_quat *twist)
{
    double p = q.x * a.x + q.y * a.y + q.z * a.z;
    pt_quat t = {a.x * p, a.y * p, a.z * p, q.w};
    double n2 = ptu_q_dot(t, t);
    t = n2 < 1e-24 ? ptu_q_identity() : ptu_q_normalize(t);
    *twist = t;
    *swing = ptu_q_mul(ptu_q_conj(t), q);
}
/* Signed twist angle (rad, in (-pi, pi]) of a twist quaternion about axis a. */
static inline double ptu_twist_angle(pt_quat twist, pt_vec3 a)
{
    double s = twist.x * a.x + twist.y * a.y + twist.z * a.z;
    double ang = 2.0 * atan2(s, twist.w);
    if (ang > PT_PI) ang -= 2 * PT_PI;
    if (ang <= -PT_PI) ang += 2 * PT_PI;
    return ang;
}

/* ---- mat3 ---- */
static inline pt_mat3 ptu_m3_identity(void) { return (pt_mat3){{1, 0, 0, 0, 1, 0, 0, 0, 1}}; }
static inline pt_mat3 ptu_m3_diag(double a, double b, double c) { return (pt_mat3){{a, 0, 0, 0, b, 0, 0, 0, c}}; }
static inline pt_vec3 ptu_m3_mulv(pt_mat3 m, pt_vec3 v)
{
    const double *a = m.m;
    return (pt_vec3){a[0] * v.x + a[1] * v.y + a[2] * v.z,
                     a[3] * v.x + a[4] * v.y + a[5] * v.z,
                     a[6] * v.x + a[7] * v.y + a[8] * v.z};
}
static inline pt_vec3 ptu_m3_tmulv(pt_mat3 m, pt_vec3 v) /* transpose(m) v */
{
    const double *a = m.m;
    return (pt_vec3){a[0] * v.x + a[3] * v.y + a[6] * v.z,
                     a[1] * v.x + a[4] * v.y + a[7] * v.z,
                     a[2] * v.x + a[5] * v.y + a[8] * v.z};
}
static inline pt_mat3 ptu_m3_mul(pt_mat3 a, pt_mat3 b)
{
    pt_mat3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r.m[3 * i + j] = a.m[3 * i] * b.m[j] + a.m[3 * i + 1] * b.m[3 + j] + a.m[3 * i + 2] * b.m[6 + j];
    return r;
}
static inline pt_mat3 ptu_m3_transpose(pt_mat3 a)
{
    return (pt_mat3){{a.m[0], a.m[3], a.m[6], a.m[1], a.m[4], a.m[7], a.m[2], a.m[5], a.m[8]}};
}
static inline double ptu_m3_det(pt_mat3 a)
{
    const double *m = a.m;
    return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
           m[2] * (m[3] * m[7] - m[4] * m[6]);
}
/* Inverse; returns 0 (and leaves *out unchanged) when |det| <= tiny. */
static inline int ptu_m3_inverse(pt_mat3 a, pt_mat3 *out, double tiny)
{
    const double *m = a.m;
    double d = ptu_m3_det(a);
    if (!(fabs(d) > tiny)) return 0;
    double k = 1.0 / d;
    *out = (pt_mat3){{(m[4] * m[8] - m[5] * m[7]) * k, (m[2] * m[7] - m[1] * m[8]) * k, (m[1] * m[5] - m[2] * m[4]) * k,
                      (m[5] * m[6] - m[3] * m[8]) * k, (m[0] * m[8] - m[2] * m[6]) * k, (m[2] * m[3] - m[0] * m[5]) * k,
                      (m[3] * m[7] - m[4] * m[6]) * k, (m[1] * m[6] - m[0] * m[7]) * k, (m[0] * m[4] - m[1] * m[3]) * k}};
    return 1;
}
/* Rotation matrix of a unit quaternion. */
static inline pt_mat3 ptu_q_to_m3(pt_quat q)
{
    double x = q.x, y = q.y, z = q.z, w = q.w;
    return (pt_mat3){{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
                      2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                      2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
}
/* Unit quaternion of a rotation matrix (Shepperd's method: the largest diagonal term first,
 * for accuracy near 180 degrees). */
static inline pt_quat ptu_q_from_m3(pt_mat3 r)
{
    const double *m = r.m;
    double tr = m[0] + m[4] + m[8];
    pt_quat q;
    if (tr > 0) {
        double s = 2.0 * sqrt(1.0 + tr);
        q = (pt_quat){(m[7] - m[5]) / s, (m[2] - m[6]) / s, (m[3] - m[1]) / s, 0.25 * s};
    } else if (m[0] > m[4] && m[0] > m[8]) {
        double s = 2.0 * sqrt(1.0 + m[0] - m[4] - m[8]);
        q = (pt_quat){0.25 * s, (m[1] + m[3]) / s, (m[2] + m[6]) / s, (m[7] - m[5]) / s};
    } else if (m[4] > m[8]) {
        double s = 2.0 * sqrt(1.0 + m[4] - m[0] - m[8]);
        q = (pt_quat){(m[1] + m[3]) / s, 0.25 * s, (m[5] + m[7]) / s, (m[2] - m[6]) / s};
    } else {
        double s = 2.0 * sqrt(1.0 + m[8] - m[0] - m[4]);
        q = (pt_quat){(m[2] + m[6]) / s, (m[5] + m[7]) / s, 0.25 * s, (m[3] - m[1]) / s};
    }
    return ptu_q_normalize(q);
}

/* Skew-symmetric matrix [v]x, so that [v]x u = v x u. */
static inline pt_mat3 ptu_m3_skew(pt_vec3 v)
{
    return (pt_mat3){{0, -v.z, v.y, v.z, 0, -v.x, -v.y, v.x, 0}};
}

#endif
