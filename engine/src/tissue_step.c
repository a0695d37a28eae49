/* Soft tissues in the step: TLED substeps with projection contact against the moving bodies. */
#include "tissue_step.h"
#include "arena.h"
#include "contact_tissue.h"
#include "tissue_model.h"
#include "tled_internal.h"

#include <math.h>
#include <string.h>

void tissue_couple(rigid_system *s)
{
    const pt_tissue_model *tm = s->m->tissues;
    if (!tm) return;
    const pt_data *d = s->d;
    for (int i = 0; i < tm->ntissue; i++) {
        const pt_tissue *t = &tm->tissue[i];
        for (int j = 0; j < t->nbody; j++) {
            const double *c = &d->tissue_contact[(size_t)(t->contact_adr + j) * PT_TISSUE_CONTACT_STRIDE];
            int b = t->body[j];
            rigid_system_wrench(s, b, ptu_v3_load(c), ptu_v3_load(c + 3));
            if (!(c[6] > 0)) continue;
            pt_vec3 r = ptu_v3_sub(ptu_v3_load(c + 7), ptu_v3_load(&d->body_pos[3 * b]));
            rigid_system_carried_mass(s, b, r, c[6]);
        }
    }
}

double *tissue_poses_before(const pt_model *m, pt_data *d)
{
    if (!m->tissues) return NULL;
    double *p = arena_take(d, 7 * sizeof(double) * (size_t)m->nbody);
    for (int b = 0; b < m->nbody; b++) {
        memcpy(p + 7 * b, &d->body_pos[3 * b], 3 * sizeof(double));
        memcpy(p + 7 * b + 3, &d->body_quat[4 * b], 4 * sizeof(double));
    }
    return p;
}

/* The TLED model with the runtime material and damping; its stable substep follows the
 * dilatational wave speed, sqrt(K + 4G/3). */
static pt_tled_model runtime_tled(const pt_tissue *t, const double *param)
{
    pt_tled_model tl = t->tled;
    const double *p = param + t->param_adr;
    tl.material.bulk = p[PT_TP_BULK];
    tl.material.shear = p[PT_TP_SHEAR];
    tl.damping = p[PT_TP_DAMPING];
    tl.dt_stable = t->tled.dt_stable * sqrt(t->wave_sq / (p[PT_TP_BULK] + 4.0 / 3.0 * p[PT_TP_SHEAR]));
    return tl;
}

/* Equal substeps of the step dt, none longer than stable (pt_tled_advance's own rule). */
static int substep_count(double dt, double stable)
{
    double ratio = dt / stable;
    return ratio > 1 ? (int)ceil(ratio * (1.0 - 1e-12)) : 1;
}

/* The compiled substep bounds the frequencies of the mesh at rest. A tissue stretched several
 * times over (the levator by the ischial spine, late in the second stage) stiffens past it and
 * the central difference step grows without bound. So the tissue's largest frequency is
 * estimated again from the state (Lanczos, pt_tled_max_frequency) and the substep kept within
 * FREQUENCY_SAFETY of 2 / omega. The estimate costs FREQUENCY_STEPS + 1 force evaluations; it is
 * repeated every FREQUENCY_EVERY_S of the tissue's time while the substep has room to spare, and
 * up to ten times as often as the room runs out. The clock keeps omega over sqrt(K + 4G/3), so
 * that a stiffness changed at run time scales it until the next estimate, and the time the next
 * one is due: both are state, so a run replays. */
#define FREQUENCY_EVERY_S 0.5
#define FREQUENCY_SAFETY 0.9
#define FREQUENCY_STEPS 8

static int follow_stiffening(const pt_model *m, pt_data *d, const pt_tissue *t, pt_tled_model *tl, double *clock)
{
    const double modulus = tl->material.bulk + 4.0 / 3.0 * tl->material.shear, compiled = tl->dt_stable;
    const int due = clock[1] >= clock[5];
    if (due) {
        size_t mark = arena_mark(d);
        double *work = arena_take(d, 15 * sizeof(double) * (size_t)tl->nnode);
        double omega = pt_tled_max_frequency(tl, d->tissue_u + 3 * (size_t)t->node_adr,
                                             d->tissue_fe + 12 * (size_t)t->elem_adr, work, FREQUENCY_STEPS);
        arena_release(d, mark);
        if (omega < 0) return -1;
        clock[4] = omega / sqrt(modulus);
    }
    double omega = clock[4] * sqrt(modulus);
    if (omega > 0) tl->dt_stable = fmin(compiled, FREQUENCY_SAFETY * 2.0 / omega);
    if (due) {
        double h = m->dt / substep_count(m->dt, tl->dt_stable);
        double room = 1.0 - omega * h / (2.0 * FREQUENCY_SAFETY);
        clock[5] = clock[1] + FREQUENCY_EVERY_S * fmin(1.0, fmax(0.1, room / 0.2));
    }
    return 0;
}

void tissue_estimate_now(const pt_model *m, pt_data *d)
{
    for (int i = 0; m->tissues && i < m->tissues->ntissue; i++)
        d->tissue_clock[(size_t)i * PT_TISSUE_CLOCK_STRIDE + 5] = d->tissue_clock[(size_t)i * PT_TISSUE_CLOCK_STRIDE + 1];
}

/* Body b's centre of mass and orientation a fraction frac through the step that started at
 * pose0 (NULL: where it is now). */
static void pose_at(const pt_model *m, const pt_data *d, int b, const double *pose0, double frac, pt_vec3 *com,
                    pt_quat *q)
{
    pt_vec3 c1 = ptu_v3_load(&d->body_pos[3 * b]);
    if (!pose0) {
        *com = c1;
        *q = ptu_q_load(&d->body_quat[4 * b]);
        return;
    }
    const double *p0 = pose0 + 7 * b;
    pt_vec3 c0 = ptu_v3_load(p0);
    *com = ptu_v3_add(c0, ptu_v3_scale(ptu_v3_sub(c1, c0), frac));
    *q = ptu_q_integrate(ptu_q_load(p0 + 3), ptu_v3_load(&d->body_angvel[3 * b]), frac * m->dt);
}

pt_tissue_body tissue_body_posed(const pt_model *m, const pt_tissue *t, int j, pt_vec3 com, pt_quat q)
{
    int b = t->body[j];
    pt_tissue_body tb;
    memset(&tb, 0, sizeof tb);
    tb.convex = &t->convex[j];
    tb.quat = ptu_q_mul(q, ptu_q_load(&m->body_shape_quat[4 * b]));
    tb.pos = ptu_v3_sub(com, ptu_q_rotate(q, ptu_v3_load(&m->body_com[3 * b])));
    tb.motion.pos = com;
    return tb;
}

/* Body b as the tissue sees it a fraction frac through the step. */
static pt_tissue_body body_at(const pt_model *m, const pt_data *d, const pt_tissue *t, int j, const double *pose0,
                              double frac)
{
    int b = t->body[j];
    pt_vec3 com;
    pt_quat q;
    pose_at(m, d, b, pose0, frac, &com, &q);
    pt_tissue_body tb = tissue_body_posed(m, t, j, com, q);
    tb.motion.vel = ptu_v3_load(&d->body_vel[3 * b]);
    tb.motion.angvel = ptu_v3_load(&d->body_angvel[3 * b]);
    return tb;
}

/* Below this many elements to check, the inversion test stays on the calling thread. */
#define TISSUE_PARALLEL_MIN_CHECKS 512

/* Whether an element around the moved nodes (flagged in moved) has inverted (J <= min_jacobian)
 * at displacements u. Each element is tested once, though it may have several moved corners;
 * the list of them (in around) is built in order and tested on all threads. An element with
 * three corners held to bone is left out: a body that lies on the bone there presses its free
 * corner onto the other three, and stopping the body cannot undo that, since the push that
 * brought it there brings it back at the next step. Refused, such a step stalled a scene for
 * good (the trunk on the levator's attachment to the Visible Human Female's pubis); let
 * through, the flattened element pushes its corner back with the bounded force of its energy
 * below a volume ratio of 0.2 (PTU_TLED_J_ISO). An element already flattened at u0, the start
 * of the step, is not counted: this step did not crush it. With yield (a crush was refused a
 * moment ago and has come back: step.c) elements with any corner held to bone are left out
 * too, since the same holds for tissue pinched between a body and the bone. */
static int around_inverted(const pt_tled_model *tl, const double *u, const double *u0, int yield,
                           const unsigned char *moved, unsigned char *checked, int *around)
{
    memset(checked, 0, (size_t)tl->nelem);
    int n = 0;
    for (int i = 0; i < tl->nnode; i++) {
        if (!moved[i]) continue;
        for (int s = tl->slot_ptr[i]; s < tl->slot_ptr[i + 1]; s++) {
            int e = (tl->slot[s] / 3) % tl->nelem;
            if (checked[e]) continue;
            checked[e] = 1;
            int held = 0;
            for (int c = 0; c < 4; c++) held += tl->dmask[tl->elem[c * tl->nelem + e]] == 7;
            if (held < 3 && !(yield && held > 0)) around[n++] = e;
        }
    }
    int bad = 0;
#pragma omp parallel for reduction(| : bad) schedule(static) if (n >= TISSUE_PARALLEL_MIN_CHECKS)
    for (int k = 0; k < n; k++)
        bad |= !(ptu_tled_element_J(tl, around[k], u) > tl->min_jacobian) &&
               ptu_tled_element_J(tl, around[k], u0) > tl->min_jacobian;
    return bad;
}

/* Work space of the projection, from the arena: the elements checked around the nodes it moved
 * and their list, and the nodes' flags and pushes on the body. */
typedef struct {
    int *around;
    unsigned char *checked;
    double *u0; /* the displacements at the start of the step */
    int check;  /* a crushed element fails the advance */
    int yield;  /* elements held to bone may be crushed */
    pt_tissue_project_work nodes;
} projection_work;

static projection_work take_projection_work(pt_data *d, const pt_tled_model *tl)
{
    projection_work w;
    w.checked = arena_take(d, (size_t)tl->nelem);
    w.around = arena_take(d, sizeof(int) * (size_t)tl->nelem);
    w.nodes.projected = arena_take(d, (size_t)tl->nnode);
    w.nodes.reaction = arena_take(d, sizeof(pt_wrench) * (size_t)tl->nnode);
    w.u0 = arena_take(d, 3 * sizeof(double) * (size_t)tl->nnode);
    w.check = 1;
    w.yield = 0;
    return w;
}

/* Projects the tissue's nodes out of each body it touches; adds each body's wrench (scaled by
 * weight) to its contact block and, when last, records the mass and centroid of the nodes in
 * contact. Returns 1 when a projection inverted an element next to a node it moved: a body is
 * crushing the tissue, and the step is refused so that the bodies pressing on it stop (step.c);
 * else 0. */
static int project(const pt_model *m, pt_data *d, const pt_tissue *t, const pt_tled_model *tl, double friction,
                    const double *pose0, double frac, double hs, double weight, int last, const projection_work *work)
{
    int bad = 0;
    double *u = d->tissue_u + 3 * (size_t)t->node_adr;
    const pt_tissue_nodes nodes = {tl->nnode, tl->x0, u, d->tissue_u_prev + 3 * (size_t)t->node_adr, tl->mass,
                                   tl->dmask};
    const unsigned char *projected = work->nodes.projected;
    pt_tissue_contact_params cp = {friction};
    for (int j = 0; j < t->nbody; j++) {
        pt_tissue_body tb = body_at(m, d, t, j, pose0, frac);
        pt_wrench w = {{0, 0, 0}, {0, 0, 0}};
        double *c = &d->tissue_contact[(size_t)(t->contact_adr + j) * PT_TISSUE_CONTACT_STRIDE];
        if (ptu_tissue_project_nodes(&cp, &tb, &nodes, hs, &work->nodes, &w) == 0) continue;
        ptu_v3_store(c, ptu_v3_madd(ptu_v3_load(c), w.force, weight));
        ptu_v3_store(c + 3, ptu_v3_madd(ptu_v3_load(c + 3), w.torque, weight));
        double mass = 0;
        pt_vec3 moment = {0, 0, 0};
        for (int i = 0; i < tl->nnode; i++) {
            if (!projected[i]) continue;
            mass += tl->mass[i];
            moment = ptu_v3_madd(moment, ptu_v3_add(ptu_v3_load(tl->x0 + 3 * i), ptu_v3_load(u + 3 * i)), tl->mass[i]);
        }
        /* once every moved node is in place */
        if (!bad && work->check) bad = around_inverted(tl, u, work->u0, work->yield, projected, work->checked, work->around);
        if (last && mass > 0) {
            c[6] = mass;
            ptu_v3_store(c + 7, ptu_v3_scale(moment, 1.0 / mass));
        }
    }
    return bad;
}

void tissue_stop(const pt_model *m, pt_data *d)
{
    memcpy(d->tissue_u_prev, d->tissue_u, 3 * sizeof(double) * tissue_node_len(m));
    memset(d->tissue_contact, 0, sizeof(double) * tissue_contact_len(m));
    for (int i = 0; i < m->tissues->ntissue; i++) {
        const pt_tissue *t = &m->tissues->tissue[i];
        for (int j = 0; j < t->nbody; j++) {
            memset(&d->body_vel[3 * t->body[j]], 0, 3 * sizeof(double));
            memset(&d->body_angvel[3 * t->body[j]], 0, 3 * sizeof(double));
        }
    }
}

int tissue_advance(const pt_model *m, pt_data *d, const double *pose0, int contact)
{
    const pt_tissue_model *tm = m->tissues;
    if (!tm) return 0;
    size_t mark = arena_mark(d);
    int bad = 0;
    for (int i = 0; i < tm->ntissue && !bad; i++) {
        const pt_tissue *t = &tm->tissue[i];
        pt_tled_model tl = runtime_tled(t, d->param);
        size_t n3 = 3 * (size_t)t->node_adr;
        double *clock = d->tissue_clock + (size_t)i * PT_TISSUE_CLOCK_STRIDE;
        if (follow_stiffening(m, d, t, &tl, clock) != 0) {
            bad = -1;
            break;
        }
        pt_tled_state st = {d->tissue_u + n3, d->tissue_u_prev + n3, d->tissue_f_ext + n3, clock[0], clock[1], 1.0,
                            (long)clock[2], (int)clock[3]};
        /* No rollback copy: pt_step restores its backup of the whole state when this fails. */
        pt_tled_scratch w = {.fe = d->tissue_fe + 12 * (size_t)t->elem_adr, .p_node = d->tissue_p_node + t->node_adr};
        int nsub = substep_count(m->dt, tl.dt_stable);
        double hs = m->dt / nsub;
        memset(&d->tissue_contact[(size_t)t->contact_adr * PT_TISSUE_CONTACT_STRIDE], 0,
               sizeof(double) * PT_TISSUE_CONTACT_STRIDE * (size_t)t->nbody);
        projection_work work = {0};
        if (t->nbody) {
            work = take_projection_work(d, &tl);
            memcpy(work.u0, d->tissue_u + n3, 3 * sizeof(double) * (size_t)tl.nnode);
            work.check = contact != TISSUE_CONTACT_UNCHECKED;
            work.yield = contact == TISSUE_CONTACT_YIELDING;
        }
        for (int k = 1; k <= nsub && !bad; k++) {
            bad = pt_tled_advance(&tl, &st, &w, hs) != 0 ? -1 : 0;
            if (!bad && t->nbody && contact)
                bad = project(m, d, t, &tl, d->param[t->param_adr + PT_TP_FRICTION], pose0, (double)k / nsub, hs,
                        1.0 / nsub, k == nsub, &work);
        }
        clock[0] = st.h;
        clock[1] = st.time;
        clock[2] = (double)st.steps;
        clock[3] = st.warnings;
        arena_release(d, mark);
    }
    arena_release(d, mark);
    return bad;
}
