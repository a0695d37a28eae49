#include "bushing.h"

#include <math.h>

double bushing_axis_torque(double th, double k, double dead, double max, double factor,
                           double k_stop, double *tangent)
{
    double a = fabs(th), sign = th < 0 ? -1.0 : 1.0;
    if (a <= dead) {
        *tangent = 0.0;
        return 0.0;
    }
    if (max <= 0 || a <= max) {
        *tangent = k;
        return -sign * k * (a - dead);
    }
    /* beyond the range limit the stiffness rises steeply (the thesis multiplies it by 1000) */
    double kb = factor * (k > 0 ? k : k_stop);
    *tangent = kb;
    return -sign * (k * (max - dead) + kb * (a - max));
}

typedef struct {
    pt_quat qa;         /* parent anchor orientation, world */
    pt_quat qt;         /* parent anchor turned by the twist: the frame of the swing axes */
    pt_vec3 pa, pb;     /* parent and child anchor points, world */
    double angle[3];    /* bend, twist, lateral */
} bushing_frame;

static void frame_of(const pt_model *m, const pt_data *d, int b, bushing_frame *f)
{
    int p = m->bushing_parent[b], c = m->bushing_child[b];
    pt_quat qp = ptu_q_load(&d->body_quat[4 * p]), qc = ptu_q_load(&d->body_quat[4 * c]);
    f->qa = ptu_q_mul(qp, ptu_q_load(&m->bushing_parent_quat[4 * b]));
    pt_quat qb = ptu_q_mul(qc, ptu_q_load(&m->bushing_child_quat[4 * b]));
    f->pa = ptu_v3_add(ptu_v3_load(&d->body_pos[3 * p]), ptu_q_rotate(qp, ptu_v3_load(&m->bushing_parent_pos[3 * b])));
    f->pb = ptu_v3_add(ptu_v3_load(&d->body_pos[3 * c]), ptu_q_rotate(qc, ptu_v3_load(&m->bushing_child_pos[3 * b])));
    pt_quat rel = ptu_q_mul(ptu_q_conj(f->qa), qb);
    if (rel.w < 0) rel = (pt_quat){-rel.x, -rel.y, -rel.z, -rel.w};
    pt_quat swing, twist;
    const pt_vec3 y = {0, 1, 0};
    ptu_swing_twist(rel, y, &swing, &twist);
    pt_vec3 sv = ptu_q_log(swing);
    f->angle[0] = sv.x;
    f->angle[1] = ptu_twist_angle(twist, y);
    f->angle[2] = sv.z;
    f->qt = ptu_q_mul(f->qa, twist);
}

void bushing_angles(const pt_model *m, const pt_data *d, int b, double out[3])
{
    bushing_frame f;
    frame_of(m, d, b, &f);
    for (int i = 0; i < 3; i++) out[i] = f.angle[i];
}

static pt_mat3 outer_sum(const pt_vec3 e[3], const double k[3])
{
    pt_mat3 r = {{0}};
    for (int a = 0; a < 3; a++) {
        const double v[3] = {e[a].x, e[a].y, e[a].z};
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) r.m[3 * i + j] += k[a] * v[i] * v[j];
    }
    return r;
}

static void rotational(rigid_system *s, int b, const bushing_frame *f, const double *P)
{
    const pt_model *m = s->m;
    pt_data *d = s->d;
    int p = m->bushing_parent[b], c = m->bushing_child[b];
    pt_vec3 e[3] = {ptu_q_rotate(f->qt, ptu_v3(1, 0, 0)), ptu_q_rotate(f->qt, ptu_v3(0, 1, 0)),
                    ptu_q_rotate(f->qt, ptu_v3(0, 0, 1))};
    int flex = f->angle[0] >= 0;
    double k[3], dead[3], max[3], cd[3];
    k[0] = P[flex ? PT_BP_K_FLEXION : PT_BP_K_EXTENSION];
    dead[0] = P[flex ? PT_BP_DEAD_FLEXION : PT_BP_DEAD_EXTENSION];
    max[0] = P[flex ? PT_BP_MAX_FLEXION : PT_BP_MAX_EXTENSION];
    cd[0] = P[flex ? PT_BP_C_FLEXION : PT_BP_C_EXTENSION];
    k[1] = P[PT_BP_K_AXIAL], dead[1] = P[PT_BP_DEAD_AXIAL], max[1] = P[PT_BP_MAX_AXIAL], cd[1] = P[PT_BP_C_AXIAL];
    k[2] = P[PT_BP_K_LATERAL], dead[2] = P[PT_BP_DEAD_LATERAL], max[2] = P[PT_BP_MAX_LATERAL], cd[2] = P[PT_BP_C_LATERAL];
    pt_vec3 wrel = ptu_v3_sub(ptu_v3_load(&d->body_angvel[3 * c]), ptu_v3_load(&d->body_angvel[3 * p]));
    pt_vec3 torque = {0, 0, 0};
    double tangent[3];
    for (int a = 0; a < 3; a++) {
        double t = bushing_axis_torque(f->angle[a], k[a], dead[a], max[a], P[PT_BP_LIMIT_FACTOR],
                                       P[PT_BP_K_STOP], &tangent[a]);
        t -= cd[a] * ptu_v3_dot(wrel, e[a]);
        d->bushing_torque[3 * b + a] = t;
        torque = ptu_v3_madd(torque, e[a], t);
    }
    rigid_system_wrench(s, c, ptu_v3(0, 0, 0), torque);
    rigid_system_wrench(s, p, ptu_v3(0, 0, 0), ptu_v3_neg(torque));
    rigid_system_angular_coupling(s, p, c, outer_sum(e, tangent), outer_sum(e, cd));
}

static void translational(rigid_system *s, int b, const bushing_frame *f, const double *P)
{
    const pt_model *m = s->m;
    pt_data *d = s->d;
    int p = m->bushing_parent[b], c = m->bushing_child[b];
    double L = m->bushing_rest_length[b];
    pt_vec3 delta = ptu_v3_sub(f->pb, f->pa);
    pt_vec3 local = ptu_q_unrotate(f->qa, delta);
    pt_vec3 stretch = ptu_v3_sub(local, ptu_v3(0, L, 0));
    pt_vec3 force;
    pt_mat3 K;
    if (m->bushing_distance[b]) {
        double len = ptu_v3_norm(delta), e = len - L;
        double k = e < 0 ? P[PT_BP_K_COMPRESSION] : P[PT_BP_K_TENSION];
        pt_vec3 u = len > 1e-12 ? ptu_v3_scale(delta, 1.0 / len) : ptu_q_rotate(f->qa, ptu_v3(0, 1, 0));
        force = ptu_v3_scale(u, -k * e);
        /* axial stiffness plus the (positive, when stretched) geometric part across it */
        double kg = len > 1e-12 && e > 0 ? k * e / len : 0.0;
        const double uu[3] = {u.x, u.y, u.z};
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) K.m[3 * i + j] = (k - kg) * uu[i] * uu[j] + (i == j ? kg : 0.0);
    } else {
        double ky = stretch.y < 0 ? P[PT_BP_K_COMPRESSION] : P[PT_BP_K_TENSION], ks = P[PT_BP_K_SHEAR];
        pt_vec3 fl = {-ks * stretch.x, -ky * stretch.y, -ks * stretch.z};
        force = ptu_q_rotate(f->qa, fl);
        pt_vec3 e[3] = {ptu_q_rotate(f->qa, ptu_v3(1, 0, 0)), ptu_q_rotate(f->qa, ptu_v3(0, 1, 0)),
                        ptu_q_rotate(f->qa, ptu_v3(0, 0, 1))};
        const double kk[3] = {ks, ky, ks};
        K = outer_sum(e, kk);
    }
    /* the relative velocity of the coincident points at the child anchor */
    pt_vec3 rp = ptu_v3_sub(f->pb, ptu_v3_load(&d->body_pos[3 * p]));
    pt_vec3 rc = ptu_v3_sub(f->pb, ptu_v3_load(&d->body_pos[3 * c]));
    pt_vec3 vp = ptu_v3_add(ptu_v3_load(&d->body_vel[3 * p]), ptu_v3_cross(ptu_v3_load(&d->body_angvel[3 * p]), rp));
    pt_vec3 vc = ptu_v3_add(ptu_v3_load(&d->body_vel[3 * c]), ptu_v3_cross(ptu_v3_load(&d->body_angvel[3 * c]), rc));
    double cl = P[PT_BP_C_LINEAR];
    force = ptu_v3_madd(force, ptu_v3_sub(vc, vp), -cl);
    /* both forces act at the child anchor, so the pair exerts no spurious couple */
    rigid_system_force_at(s, c, f->pb, force);
    rigid_system_force_at(s, p, f->pb, ptu_v3_neg(force));
    rigid_system_point_coupling(s, p, rp, c, rc, K, ptu_m3_diag(cl, cl, cl));
    ptu_v3_store(&d->bushing_force[3 * b], ptu_q_unrotate(f->qa, force));
    ptu_v3_store(&d->bushing_stretch[3 * b], stretch);
}

void bushing_apply(rigid_system *s, int b)
{
    int release = s->m->bushing_release[b];
    if (release >= 0 && s->d->event_time[release] >= 0) {
        for (int i = 0; i < 3; i++)
            s->d->bushing_torque[3 * b + i] = s->d->bushing_force[3 * b + i] = 0.0;
        return;
    }
    bushing_frame f;
    frame_of(s->m, s->d, b, &f);
    const double *P = &s->d->param[s->m->bushing_param_adr[b]];
    for (int i = 0; i < 3; i++) s->d->bushing_angle[3 * b + i] = f.angle[i];
    rotational(s, b, &f, P);
    translational(s, b, &f, P);
}
