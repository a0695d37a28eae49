#include "bushing.h"
#include "partus/metrics.h"

#include <string.h>

void pt_metrics(const pt_model *m, const pt_data *d, pt_metrics_t *out)
{
    memset(out, 0, sizeof *out);
    out->time = d->time;
    for (int b = 0; b < m->nbody; b++) {
        pt_quat q = ptu_q_load(&d->body_quat[4 * b]);
        pt_vec3 v = ptu_v3_load(&d->body_vel[3 * b]), wl = ptu_q_unrotate(q, ptu_v3_load(&d->body_angvel[3 * b]));
        const double *I = &m->body_inertia[3 * b];
        out->kinetic_energy += 0.5 * m->body_mass[b] * ptu_v3_dot(v, v) +
                               0.5 * (I[0] * wl.x * wl.x + I[1] * wl.y * wl.y + I[2] * wl.z * wl.z);
    }
    if (m->neck_bushing < 0) return;
    int top = m->neck_bushing;
    /* NM04's two pivots in series: the head's angle relative to the trunk is their sum for
       rotations about one axis; each bushing's own angles stay in bushing_angle */
    double a[3];
    bushing_angles(m, d, top, a);
    if (m->neck_bushing_lower >= 0) {
        double lo[3];
        bushing_angles(m, d, m->neck_bushing_lower, lo);
        for (int i = 0; i < 3; i++) a[i] += lo[i];
    }
    out->neck_flexion = a[0];
    out->neck_axial = a[1];
    out->neck_lateral = a[2];
    memcpy(out->neck_torque, &d->bushing_torque[3 * top], sizeof out->neck_torque);
    memcpy(out->neck_force, &d->bushing_force[3 * top], sizeof out->neck_force);
    out->neck_stretch = d->bushing_stretch[3 * top + 1];
    if (m->neck_bushing_lower >= 0) out->neck_stretch += d->bushing_stretch[3 * m->neck_bushing_lower + 1];
}

void pt_body_pose(const pt_model *m, const pt_data *d, int b, double pos[3], double quat[4])
{
    pt_quat q = ptu_q_load(&d->body_quat[4 * b]);
    ptu_v3_store(pos, ptu_v3_sub(ptu_v3_load(&d->body_pos[3 * b]), ptu_q_rotate(q, ptu_v3_load(&m->body_com[3 * b]))));
    ptu_q_store(quat, q);
}
