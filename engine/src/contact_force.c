/* Penalty contact with a Cundall-Strack style tangential spring: the spring stretches with the
 * tangential slip velocity while the force stays inside the Coulomb cone (stick) and is cut back
 * to the cone's edge when it would leave it (slip), so a resting body holds without creep. */
#include "contact_force.h"

#include <stdio.h>

pt_contact_params ptu_contact_params_default(double mass, double g, double depth, int npoint, double friction)
{
    double k = mass * g / (npoint * depth);
    double c = 2.0 * sqrt(k * mass / npoint);
    return (pt_contact_params){k, c, friction, k, c};
}

int ptu_contact_params_check(const pt_contact_params *p, char *err, size_t errsz)
{
    const double v[5] = {p->stiffness, p->damping, p->friction, p->tangent_stiffness, p->tangent_damping};
    static const char *name[5] = {"stiffness (N/m)", "damping (N s/m)", "friction", "tangent_stiffness (N/m)",
                                  "tangent_damping (N s/m)"};
    for (int i = 0; i < 5; i++)
        if (!(v[i] >= 0 && isfinite(v[i])) || (i == 2 && !(v[i] < 10))) {
            if (err && errsz) snprintf(err, errsz, "contact: %s = %g, must be finite and >= 0%s", name[i], v[i],
                                       i == 2 ? " and < 10" : "");
            return -1;
        }
    return 0;
}

static pt_vec3 point_vel(const pt_contact_body *b, pt_vec3 p)
{
    return ptu_v3_add(b->vel, ptu_v3_cross(b->angvel, ptu_v3_sub(p, b->pos)));
}

void ptu_contact_forces(const pt_contact_params *p, pt_manifold *mf, double dt, const pt_contact_body *a,
                        const pt_contact_body *b, pt_wrench *on_a, pt_wrench *on_b, pt_vec3 *point_force,
                        pt_contact_gain *gain)
{
    for (int i = 0; i < mf->n; i++) {
        pt_manifold_point *q = &mf->pt[i];
        pt_vec3 n = q->normal;
        pt_vec3 v = ptu_v3_sub(point_vel(a, q->pos), point_vel(b, q->pos));
        double vn = ptu_v3_dot(v, n);
        pt_vec3 vt = ptu_v3_madd(v, n, -vn);
        double fn = p->stiffness * q->depth - p->damping * vn;
        pt_vec3 ft = {0, 0, 0};
        pt_contact_gain g = {0, 0, 0, 0};
        int shown = 1;
        if (q->depth <= 0) {
            q->tangent = ptu_v3(0, 0, 0);
            fn = 0;
            shown = 0;
            if (q->depth - dt * vn > 0) {
                fn = p->stiffness * q->depth;
                g.kn = p->stiffness;
            }
        } else if (fn <= 0) {
            fn = 0;
            q->tangent = ptu_v3(0, 0, 0);
        } else {
            g.kn = p->stiffness;
            g.cn = p->damping;
            /* Keep the stretch in the current tangent plane, at its length, as the normal turns. */
            pt_vec3 s = q->tangent;
            double len = ptu_v3_norm(s);
            s = ptu_v3_madd(s, n, -ptu_v3_dot(s, n));
            double len2 = ptu_v3_norm(s);
            if (len2 > 0) s = ptu_v3_scale(s, len / len2);
            s = ptu_v3_madd(s, vt, dt);
            ft = ptu_v3_add(ptu_v3_scale(s, -p->tangent_stiffness), ptu_v3_scale(vt, -p->tangent_damping));
            double fmax = p->friction * fn, fm = ptu_v3_norm(ft);
            if (fm > fmax) {
                ft = ptu_v3_scale(ft, fmax / fm);
                s = p->tangent_stiffness > 0 ? ptu_v3_scale(ft, -1.0 / p->tangent_stiffness) : ptu_v3(0, 0, 0);
            } else {
                g.kt = p->tangent_stiffness;
                g.ct = p->tangent_damping;
            }
            q->tangent = s;
        }
        if (gain) gain[i] = g;
        pt_vec3 f = ptu_v3_madd(ft, n, fn);
        on_a->force = ptu_v3_add(on_a->force, f);
        on_a->torque = ptu_v3_add(on_a->torque, ptu_v3_cross(ptu_v3_sub(q->pos, a->pos), f));
        on_b->force = ptu_v3_sub(on_b->force, f);
        on_b->torque = ptu_v3_sub(on_b->torque, ptu_v3_cross(ptu_v3_sub(q->pos, b->pos), f));
        if (point_force) point_force[i] = shown ? f : ptu_v3(0, 0, 0);
    }
}
