/* Rigid contacts in the step. Each pair's manifold lives packed in pt_data.contact_state, so
 * snapshots and roll-backs carry the friction springs and point ids with the bodies. The normal
 * and (while sticking) tangential springs and dampers also enter the implicit rigid-body system
 * as point couplings, which keeps stiff contacts stable at the model's time step. */
#include "contact_step.h"
#include "arena.h"
#include "contact_model.h"
#include "partus/contact.h"
#include "partus/error.h"

#include <string.h>

static void unpack(const double *s, pt_manifold *mf)
{
    mf->n = (int)s[0];
    for (int i = 0; i < mf->n; i++) {
        const double *q = s + 1 + i * PT_CONTACT_POINT_STRIDE;
        pt_manifold_point *p = &mf->pt[i];
        p->pos = ptu_v3_load(q);
        p->normal = ptu_v3_load(q + 3);
        p->depth = q[6];
        p->local_a = ptu_v3_load(q + 7);
        p->tangent = ptu_v3_load(q + 10);
        p->id = (int)q[13];
    }
}

static void pack(const pt_manifold *mf, double *s)
{
    memset(s, 0, PT_CONTACT_PAIR_STRIDE * sizeof(double));
    s[0] = mf->n;
    for (int i = 0; i < mf->n; i++) {
        double *q = s + 1 + i * PT_CONTACT_POINT_STRIDE;
        const pt_manifold_point *p = &mf->pt[i];
        ptu_v3_store(q, p->pos);
        ptu_v3_store(q + 3, p->normal);
        q[6] = p->depth;
        ptu_v3_store(q + 7, p->local_a);
        ptu_v3_store(q + 10, p->tangent);
        q[13] = p->id;
    }
}

/* Pose of body b's frame origin (the state holds the centre of mass). */
static void frame_pose(const pt_model *m, const pt_data *d, int b, pt_vec3 *pos, pt_quat *q)
{
    *q = ptu_q_load(&d->body_quat[4 * b]);
    *pos = ptu_v3_sub(ptu_v3_load(&d->body_pos[3 * b]), ptu_q_rotate(*q, ptu_v3_load(&m->body_com[3 * b])));
}

static pt_contact_body motion(const pt_data *d, int b)
{
    return (pt_contact_body){ptu_v3_load(&d->body_pos[3 * b]), ptu_v3_load(&d->body_vel[3 * b]),
                             ptu_v3_load(&d->body_angvel[3 * b])};
}

static pt_mat3 outer_split(pt_vec3 n, double kn, double kt)
{
    pt_mat3 r;
    double v[3] = {n.x, n.y, n.z};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) r.m[3 * i + j] = (kn - kt) * v[i] * v[j] + (i == j ? kt : 0);
    return r;
}

/* Pair p's raw contacts at the current state, in the world, into raw (PT_MANIFOLD_RAW_MAX);
 * cand: cand_cap candidate triangles of work space. Reads the state only; returns the count. */
static int collide_pair(const pt_model *m, const pt_data *d, int p, int *cand, pt_contact_raw *raw)
{
    const pt_contact_model *cm = m->contact;
    const pt_contact_mesh *mesh = &cm->mesh[cm->pair_mesh[p]];
    int a = cm->convex_body[cm->pair_convex[p]], b = mesh->body;
    pt_vec3 pa, pb;
    pt_quat qa, qb;
    frame_pose(m, d, a, &pa, &qa);
    frame_pose(m, d, b, &pb, &qb);
    /* The mesh frame in the world, and the convex placed in the mesh frame. */
    pt_quat qm = ptu_q_mul(qb, ptu_q_load(mesh->quat));
    pt_vec3 tm = ptu_v3_add(pb, ptu_q_rotate(qb, ptu_v3_load(mesh->pos)));
    const pt_convex *shape = &cm->convex[cm->pair_convex[p]];
    pt_contact_body ma = motion(d, a), mb = motion(d, b);
    /* Gaps the bodies can close within the step become speculative contacts: no tunnelling. */
    double ra_max = ptu_convex_bound_radius(shape);
    double reach = ptu_v3_norm(ptu_v3_sub(ma.vel, mb.vel)) + ptu_v3_norm(ma.angvel) * ra_max +
                   ptu_v3_norm(mb.angvel) * (ptu_v3_norm(ptu_v3_sub(ma.pos, mb.pos)) + ra_max);
    pt_quat qs = ptu_q_mul(qa, ptu_q_load(&m->body_shape_quat[4 * a]));
    pt_convex_pose cp = {shape, ptu_q_unrotate(qm, ptu_v3_sub(pa, tm)), ptu_q_normalize(ptu_q_mul(ptu_q_conj(qm), qs)),
                         reach * m->dt};
    int n = ptu_collide_convex_mesh(&cp, &mesh->mesh, &mesh->bvh, cand, cm->cand_cap, raw, PT_MANIFOLD_RAW_MAX, NULL);
    for (int i = 0; i < n; i++) {
        raw[i].pos = ptu_v3_add(tm, ptu_q_rotate(qm, raw[i].pos));
        raw[i].normal = ptu_q_rotate(qm, raw[i].normal);
        raw[i].face = ptu_q_rotate(qm, raw[i].face);
    }
    return n;
}

/* Pair p's manifold from its nraw raw contacts, its forces into the rigid-body system and its
 * packed state. */
static void apply_pair(rigid_system *s, int p, const pt_contact_raw *raw, int nraw)
{
    const pt_model *m = s->m;
    pt_data *d = s->d;
    const pt_contact_model *cm = m->contact;
    int a = cm->convex_body[cm->pair_convex[p]], b = cm->mesh[cm->pair_mesh[p]].body;
    pt_vec3 pa;
    pt_quat qa;
    frame_pose(m, d, a, &pa, &qa);
    pt_contact_body ma = motion(d, a), mb = motion(d, b);
    double *state = d->contact_state + 1 + (size_t)p * PT_CONTACT_PAIR_STRIDE;
    pt_manifold prev, mf;
    unpack(state, &prev);
    int next_id = (int)d->contact_state[0];
    ptu_manifold_build(raw, nraw, &cm->pair_merge[p], &prev, pa, qa, &next_id, &mf);
    d->contact_state[0] = next_id;

    pt_wrench wa = {{0, 0, 0}, {0, 0, 0}}, wb = {{0, 0, 0}, {0, 0, 0}};
    pt_vec3 f[PT_MANIFOLD_MAX];
    pt_contact_gain g[PT_MANIFOLD_MAX];
    ptu_contact_forces(&cm->params, &mf, m->dt, &ma, &mb, &wa, &wb, f, g);
    rigid_system_wrench(s, a, wa.force, wa.torque);
    rigid_system_wrench(s, b, wb.force, wb.torque);
    double *fout = d->contact_force + (size_t)p * PT_MANIFOLD_MAX * 3;
    memset(fout, 0, PT_MANIFOLD_MAX * 3 * sizeof(double));
    for (int i = 0; i < mf.n; i++) {
        ptu_v3_store(fout + 3 * i, f[i]);
        if (g[i].kn == 0) continue;
        pt_vec3 nrm = mf.pt[i].normal;
        pt_mat3 K = outer_split(nrm, g[i].kn, g[i].kt);
        pt_mat3 D = outer_split(nrm, g[i].cn, g[i].ct);
        pt_vec3 ra = ptu_v3_sub(mf.pt[i].pos, ma.pos), rb = ptu_v3_sub(mf.pt[i].pos, mb.pos);
        /* The coupling's force acts on its second body: the convex one. */
        rigid_system_point_coupling(s, b, rb, a, ra, K, D);
    }
    pack(&mf, state);
}

/* Triangles, over all pairs' meshes, below which the collisions stay on the calling thread (as a
 * lone pair's does): their queries would take about as long as starting the thread team. */
#define CONTACT_PARALLEL_MIN_TRIS 4096

static int collide_in_parallel(const pt_contact_model *cm)
{
    long ntri = 0;
    for (int p = 0; p < cm->npair; p++) ntri += cm->mesh[cm->pair_mesh[p]].mesh.ntri;
    return cm->npair > 1 && ntri >= CONTACT_PARALLEL_MIN_TRIS;
}

void contact_apply(rigid_system *s)
{
    const pt_model *m = s->m;
    pt_data *d = s->d;
    const pt_contact_model *cm = m->contact;
    const int npair = cm->npair;
    size_t mark = arena_mark(d);
    int *cand = arena_take(d, (size_t)npair * (size_t)cm->cand_cap * sizeof(int));
    pt_contact_raw *raw = arena_take(d, (size_t)npair * PT_MANIFOLD_RAW_MAX * sizeof(pt_contact_raw));
    int *nraw = arena_take(d, (size_t)npair * sizeof(int));
    /* The collisions are independent and share the threads; the manifolds, whose point ids come
     * from one counter, and the sums of forces follow in pair order, the same for any thread count. */
#pragma omp parallel for schedule(dynamic, 1) if (collide_in_parallel(cm))
    for (int p = 0; p < npair; p++)
        nraw[p] = collide_pair(m, d, p, cand + (size_t)p * cm->cand_cap, raw + (size_t)p * PT_MANIFOLD_RAW_MAX);
    for (int p = 0; p < npair; p++) apply_pair(s, p, raw + (size_t)p * PT_MANIFOLD_RAW_MAX, nraw[p]);
    arena_release(d, mark);
}

int pt_contact_count(const pt_model *m, const pt_data *d)
{
    if (!m->contact) return 0;
    int n = 0;
    for (int p = 0; p < m->contact->npair; p++) n += (int)d->contact_state[1 + (size_t)p * PT_CONTACT_PAIR_STRIDE];
    return n;
}

int pt_contact_get(const pt_model *m, const pt_data *d, int i, pt_contact *out)
{
    if (!m->contact || i < 0) return PT_ERANGE;
    const pt_contact_model *cm = m->contact;
    for (int p = 0; p < cm->npair; p++) {
        const double *st = d->contact_state + 1 + (size_t)p * PT_CONTACT_PAIR_STRIDE;
        int n = (int)st[0];
        if (i >= n) {
            i -= n;
            continue;
        }
        const double *q = st + 1 + i * PT_CONTACT_POINT_STRIDE;
        out->body_a = cm->convex_body[cm->pair_convex[p]];
        out->body_b = cm->mesh[cm->pair_mesh[p]].body;
        out->id = (int)q[13];
        memcpy(out->pos, q, 3 * sizeof(double));
        memcpy(out->normal, q + 3, 3 * sizeof(double));
        out->depth = q[6];
        memcpy(out->force, d->contact_force + ((size_t)p * PT_MANIFOLD_MAX + i) * 3, 3 * sizeof(double));
        return PT_OK;
    }
    return PT_ERANGE;
}

int pt_contact_pair_exists(const pt_model *m, int a, int b)
{
    const pt_contact_model *cm = m->contact;
    for (int p = 0; cm && p < cm->npair; p++)
        if (cm->convex_body[cm->pair_convex[p]] == a && cm->mesh[cm->pair_mesh[p]].body == b) return 1;
    return 0;
}

int pt_contact_force_between(const pt_model *m, const pt_data *d, int a, int b, double f[3])
{
    f[0] = f[1] = f[2] = 0;
    const pt_contact_model *cm = m->contact;
    int n = 0;
    for (int p = 0; cm && p < cm->npair; p++) {
        if (cm->convex_body[cm->pair_convex[p]] != a || cm->mesh[cm->pair_mesh[p]].body != b) continue;
        int np = (int)d->contact_state[1 + (size_t)p * PT_CONTACT_PAIR_STRIDE];
        const double *fp = d->contact_force + (size_t)p * PT_MANIFOLD_MAX * 3;
        for (int i = 0; i < np; i++)
            for (int j = 0; j < 3; j++) f[j] += fp[3 * i + j];
        n += np;
    }
    return n;
}
