/* pt_step: one time step of the scene (DESIGN.md 3, step pipeline). */
#include "arena.h"
#include "bushing.h"
#include "labour.h"
#include "contact_step.h"
#include "rigid_system.h"
#include "tissue_step.h"
#include "state_fields.h"
#include "partus/step.h"
#include "partus/error.h"

#include <math.h>
#include <string.h>

static void body_forces(rigid_system *s)
{
    const pt_model *m = s->m;
    pt_data *d = s->d;
    for (int b = 0; b < m->nbody; b++) {
        if (m->body_free_index[b] < 0) continue;
        double c_lin = d->param[m->body_param_adr[b]], c_rot = d->param[m->body_param_adr[b] + 1];
        pt_vec3 v = ptu_v3_load(&d->body_vel[3 * b]), w = ptu_v3_load(&d->body_angvel[3 * b]);
        pt_vec3 g = ptu_v3_scale(ptu_v3_load(m->gravity), m->body_mass[b]);
        /* gyroscopic torque -w x (I w), with I in world axes */
        pt_quat q = ptu_q_load(&d->body_quat[4 * b]);
        pt_vec3 wl = ptu_q_unrotate(q, w);
        const double *I = &m->body_inertia[3 * b];
        pt_vec3 Iw = ptu_q_rotate(q, ptu_v3(I[0] * wl.x, I[1] * wl.y, I[2] * wl.z));
        pt_vec3 gyro = ptu_v3_neg(ptu_v3_cross(w, Iw));
        /* the thesis's large body damping, integrated implicitly through D */
        rigid_system_wrench(s, b, ptu_v3_madd(g, v, -c_lin), ptu_v3_madd(gyro, w, -c_rot));
        rigid_system_point_coupling(s, -1, ptu_v3(0, 0, 0), b, ptu_v3(0, 0, 0), ptu_m3_diag(0, 0, 0),
                                    ptu_m3_diag(c_lin, c_lin, c_lin));
        rigid_system_angular_coupling(s, -1, b, ptu_m3_diag(0, 0, 0), ptu_m3_diag(c_rot, c_rot, c_rot));
    }
}

static void scenario_loads(rigid_system *s)
{
    const pt_model *m = s->m;
    pt_data *d = s->d;
    for (int i = 0; i < m->nload; i++) {
        const pt_load *l = &m->load[i];
        if (d->time < l->start || d->time >= l->end) continue;
        pt_vec3 f = ptu_v3_load(l->force), t = ptu_v3_load(l->torque);
        if (l->frame_bushing >= 0) {
            int p = m->bushing_parent[l->frame_bushing];
            pt_quat qa = ptu_q_mul(ptu_q_load(&d->body_quat[4 * p]),
                                   ptu_q_load(&m->bushing_parent_quat[4 * l->frame_bushing]));
            f = ptu_q_rotate(qa, f);
            t = ptu_q_rotate(qa, t);
        }
        rigid_system_wrench(s, l->body, f, t);
    }
}

static void applied_forces(rigid_system *s)
{
    pt_data *d = s->d;
    for (int i = 0; i < PT_MAX_APPLIED; i++) {
        if (d->applied_body[i] < 0) continue;
        rigid_system_force_at(s, d->applied_body[i], ptu_v3_load(&d->applied_point[3 * i]),
                              ptu_v3_load(&d->applied_force[3 * i]));
    }
}

static void age_applied_forces(pt_data *d, double h)
{
    for (int i = 0; i < PT_MAX_APPLIED; i++) {
        if (d->applied_body[i] < 0) continue;
        d->applied_left[i] -= h;
        if (d->applied_left[i] <= 1e-12) d->applied_body[i] = -1;
    }
}

static int state_is_finite(const pt_model *m, const pt_data *d)
{
    for (int i = 0; i < 3 * m->nbody; i++)
        if (!isfinite(d->body_pos[i]) || !isfinite(d->body_vel[i]) || !isfinite(d->body_angvel[i])) return 0;
    for (int i = 0; i < 4 * m->nbody; i++)
        if (!isfinite(d->body_quat[i])) return 0;
    return 1;
}

void pt_step(const pt_model *m, pt_data *d)
{
    size_t mark = arena_mark(d);
    unsigned char *backup = arena_take(d, pt_state_bytes(m));
    pt_state_save(m, d, backup);

    memset(d->body_force, 0, sizeof(double) * 3 * (size_t)m->nbody);
    memset(d->body_torque, 0, sizeof(double) * 3 * (size_t)m->nbody);
    rigid_system s;
    rigid_system_begin(&s, m, d, m->dt);
    body_forces(&s);
    scenario_loads(&s);
    applied_forces(&s);
    labour_apply(&s);
    for (int b = 0; b < m->nbushing; b++) bushing_apply(&s, b);
    if (m->contact) contact_apply(&s);
    tissue_couple(&s);
    double *pose0 = tissue_poses_before(m, d);
    int ok = rigid_system_solve(&s) == 0 && state_is_finite(m, d);
    /* A crush that comes back within a few steps of being refused, after the bodies were stopped
     * and the tissue relaxed against them, is a push the tissue cannot hold off: pinched against
     * bone, it yields. Refused at every step, it stood the scene still for good. A push that
     * crushes tissue free of bone is still refused, so that a blow into a block stops the body. */
    int yielding = d->crush_refused > 0 && d->nstep - d->crush_refused < TISSUE_YIELD_STEPS;
    int tissue_rc = ok ? tissue_advance(m, d, pose0, yielding ? TISSUE_CONTACT_YIELDING : TISSUE_CONTACT) : 0;
    int tissue_ok = tissue_rc == 0;

    if (!ok || !tissue_ok) {
        /* numerical blow-up or a crush: keep the last good state and count it */
        pt_state_load(m, d, backup);
        d->warnings++;
        if (tissue_rc == TISSUE_CRUSHED) d->crush_refused = d->nstep + 1;
    }
    if (!tissue_ok) {
        /* The same motion would invert the tissue again: it and the bodies pressing on it stop,
         * and for this step the tissue relaxes against the stopped bodies, so that its push
         * drives them back out at the next step. Relaxed on its own, the tissue flowed into a
         * body it had pressed on, and the next step's projection crushed it again, at every
         * step. This relaxation is not checked for crushed elements: the bodies are still, so a
         * crush is the tissue's own, squeezed to the edge under them, and the same state would
         * crush it again at every step. Refused, it stood the scene still for good after a 1 kN
         * push on a block; let through, its push carries the bodies on and the flattened
         * elements recover. Should the relaxation blow up, the tissue relaxes alone. */
        tissue_stop(m, d);
        tissue_estimate_now(m, d);
        pt_state_save(m, d, backup);
        if (tissue_advance(m, d, NULL, TISSUE_CONTACT_UNCHECKED) != 0) {
            pt_state_load(m, d, backup);
            if (tissue_advance(m, d, NULL, TISSUE_NO_CONTACT) != 0) pt_state_load(m, d, backup);
        }
    }
    age_applied_forces(d, m->dt);
    d->nstep++;
    d->time = (double)d->nstep * m->dt;
    labour_update(m, d);
    arena_release(d, mark);
}

int pt_apply_force(const pt_model *m, pt_data *d, int body, const double point[3],
                   const double force[3], double duration_s)
{
    if (body < 0 || body >= m->nbody) return PT_ENOENT;
    for (int i = 0; i < 3; i++)
        if (!isfinite(point[i]) || !isfinite(force[i])) return PT_ERANGE;
    if (!isfinite(duration_s) || duration_s <= 0) return PT_ERANGE;
    for (int i = 0; i < PT_MAX_APPLIED; i++) {
        if (d->applied_body[i] >= 0) continue;
        d->applied_body[i] = body;
        memcpy(&d->applied_point[3 * i], point, 3 * sizeof(double));
        memcpy(&d->applied_force[3 * i], force, 3 * sizeof(double));
        d->applied_left[i] = duration_s;
        return PT_OK;
    }
    return PT_EFULL;
}
