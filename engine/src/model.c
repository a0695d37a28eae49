/* pt_compile: a validated spec becomes an immutable model with flat arrays. */
#include "spec_internal.h"
#include "model_build.h"
#include "bushing_fields.h"
#include "state_fields.h"
#include "partus/param.h"
#include "contact_model.h"
#include "tissue_model.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void *zalloc(size_t n, size_t size, int *fail)
{
    void *p = calloc(n ? n : 1, size);
    if (!p) *fail = 1;
    return p;
}

static int alloc_arrays(pt_model *m, int nbody, int nbushing, int nload)
{
    int fail = 0;
    m->body_name = zalloc((size_t)nbody, sizeof *m->body_name, &fail);
    m->body_mass = zalloc((size_t)nbody, sizeof(double), &fail);
    m->body_inertia = zalloc((size_t)nbody * 3, sizeof(double), &fail);
    m->body_lin_damp = zalloc((size_t)nbody, sizeof(double), &fail);
    m->body_rot_damp = zalloc((size_t)nbody, sizeof(double), &fail);
    m->body_fixed = zalloc((size_t)nbody, sizeof(int), &fail);
    m->body_com = zalloc((size_t)nbody * 3, sizeof(double), &fail);
    m->body_pos0 = zalloc((size_t)nbody * 3, sizeof(double), &fail);
    m->body_quat0 = zalloc((size_t)nbody * 4, sizeof(double), &fail);
    m->body_vel0 = zalloc((size_t)nbody * 3, sizeof(double), &fail);
    m->body_angvel0 = zalloc((size_t)nbody * 3, sizeof(double), &fail);
    m->body_shape = zalloc((size_t)nbody, sizeof(int), &fail);
    m->body_size = zalloc((size_t)nbody * 3, sizeof(double), &fail);
    m->body_shape_quat = zalloc((size_t)nbody * 4, sizeof(double), &fail);
    m->body_free_index = zalloc((size_t)nbody, sizeof(int), &fail);
    m->body_param_adr = zalloc((size_t)nbody, sizeof(int), &fail);
    m->bushing_name = zalloc((size_t)nbushing, sizeof *m->bushing_name, &fail);
    m->bushing_parent = zalloc((size_t)nbushing, sizeof(int), &fail);
    m->bushing_child = zalloc((size_t)nbushing, sizeof(int), &fail);
    m->bushing_parent_pos = zalloc((size_t)nbushing * 3, sizeof(double), &fail);
    m->bushing_parent_quat = zalloc((size_t)nbushing * 4, sizeof(double), &fail);
    m->bushing_child_pos = zalloc((size_t)nbushing * 3, sizeof(double), &fail);
    m->bushing_child_quat = zalloc((size_t)nbushing * 4, sizeof(double), &fail);
    m->bushing_rest_length = zalloc((size_t)nbushing, sizeof(double), &fail);
    m->bushing_distance = zalloc((size_t)nbushing, sizeof(int), &fail);
    m->bushing_release = zalloc((size_t)nbushing, sizeof(int), &fail);
    m->bushing_param_adr = zalloc((size_t)nbushing, sizeof(int), &fail);
    m->load = zalloc((size_t)nload, sizeof *m->load, &fail);
    return fail ? -1 : 0;
}

static void copy_body(pt_model *m, int i, const spec_body *b)
{
    snprintf(m->body_name[i], PT_NAME_LEN, "%s", b->name);
    m->body_mass[i] = b->mass;
    memcpy(&m->body_inertia[3 * i], b->inertia, sizeof b->inertia);
    m->body_lin_damp[i] = b->lin_damp;
    m->body_rot_damp[i] = b->rot_damp;
    m->body_fixed[i] = b->fixed;
    memcpy(&m->body_com[3 * i], b->com, sizeof b->com);
    pt_quat q = ptu_q_load(b->quat);
    /* the state integrates the centre of mass; the scenario places the body frame origin */
    ptu_v3_store(&m->body_pos0[3 * i], ptu_v3_add(ptu_v3_load(b->pos), ptu_q_rotate(q, ptu_v3_load(b->com))));
    ptu_q_store(&m->body_quat0[4 * i], q);
    memcpy(&m->body_vel0[3 * i], b->vel, sizeof b->vel);
    memcpy(&m->body_angvel0[3 * i], b->angvel, sizeof b->angvel);
    m->body_shape[i] = b->shape;
    memcpy(&m->body_size[3 * i], b->size, sizeof b->size);
    memcpy(&m->body_shape_quat[4 * i], b->shape_quat, sizeof b->shape_quat);
}

/* Anchor given in the body frame, stored relative to the centre of mass. */
static void set_bushing(pt_model *m, int k, const char *name, int parent, const double pa[3],
                        int child, const double ca[3], double rest, int distance)
{
    snprintf(m->bushing_name[k], PT_NAME_LEN, "%s", name);
    m->bushing_parent[k] = parent;
    m->bushing_child[k] = child;
    for (int j = 0; j < 3; j++) {
        m->bushing_parent_pos[3 * k + j] = pa[j] - m->body_com[3 * parent + j];
        m->bushing_child_pos[3 * k + j] = ca[j] - m->body_com[3 * child + j];
    }
    ptu_q_store(&m->bushing_parent_quat[4 * k], ptu_q_identity());
    ptu_q_store(&m->bushing_child_quat[4 * k], ptu_q_identity());
    m->bushing_rest_length[k] = rest;
    m->bushing_distance[k] = distance;
}

/* NM04's middle body: a cylinder spanning the neck, placed along the trunk's neck axis. */
static void add_middle_body(pt_model *m, int i, const spec_neck *n, int trunk)
{
    spec_body b;
    memset(&b, 0, sizeof b);
    snprintf(b.name, sizeof b.name, "neck");
    b.mass = n->middle_mass;
    b.shape = PT_SHAPE_CYLINDER;
    b.shape_quat[3] = 1.0;
    b.size[0] = n->middle_radius;
    b.size[1] = 0.5 * n->length;
    double r = b.size[0], h = n->length;
    b.inertia[1] = 0.5 * b.mass * r * r;
    b.inertia[0] = b.inertia[2] = b.mass * (3 * r * r + h * h) / 12.0;
    pt_quat qt = ptu_q_load(&m->body_quat0[4 * trunk]);
    pt_vec3 trunk_origin = ptu_v3_sub(ptu_v3_load(&m->body_pos0[3 * trunk]),
                                      ptu_q_rotate(qt, ptu_v3_load(&m->body_com[3 * trunk])));
    pt_vec3 base = ptu_v3_add(trunk_origin, ptu_q_rotate(qt, ptu_v3_load(n->parent_anchor)));
    ptu_v3_store(b.pos, ptu_v3_add(base, ptu_q_rotate(qt, ptu_v3(0, 0.5 * h, 0))));
    ptu_q_store(b.quat, qt);
    copy_body(m, i, &b);
}

static void compile_neck(pt_model *m, const pt_spec *s, int *nbody, double *bushing_p)
{
    const spec_neck *n = &s->neck;
    int trunk = pt_body_index(m, n->parent), head = pt_body_index(m, n->child);
    m->neck_model = n->model;
    m->neck_bushing_lower = -1;
    if (n->model == PT_NECK_NM04) {
        int mid = (*nbody)++;
        add_middle_body(m, mid, n, trunk);
        const double bottom[3] = {0, -0.5 * n->length, 0}, top[3] = {0, 0.5 * n->length, 0};
        set_bushing(m, 0, "neck_lower", trunk, n->parent_anchor, mid, bottom, 0.0, 0);
        set_bushing(m, 1, "neck_upper", mid, top, head, n->child_anchor, 0.0, 0);
        memcpy(bushing_p, n->p_lower, sizeof n->p_lower);
        memcpy(bushing_p + PT_BUSHING_NPARAM, n->p, sizeof n->p);
        m->neck_bushing_lower = 0;
        m->neck_bushing = 1;
        m->nbushing = 2;
    } else {
        set_bushing(m, 0, "neck", trunk, n->parent_anchor, head, n->child_anchor, n->length, n->distance);
        memcpy(bushing_p, n->p, sizeof n->p);
        m->neck_bushing = 0;
        m->nbushing = 1;
    }
}

static void compile_labour(pt_model *m, const pt_spec *s)
{
    m->has_labour = s->has_labour;
    m->head_body = m->trunk_body = -1;
    if (!s->has_labour) return;
    const spec_labour *l = &s->labour;
    m->head_body = pt_body_index(m, l->head);
    m->trunk_body = pt_body_index(m, l->trunk);
    m->spines_y = l->spines_y;
    m->outlet_y = l->outlet_y;
    m->fetal_position = l->position;
    pt_quat tilt = ptu_q_axis_angle(ptu_v3(1, 0, 0), -l->tilt);
    ptu_v3_store(m->expulsion_axis, ptu_q_rotate(tilt, ptu_v3_load(l->axis)));
    for (int j = 0; j < 3; j++) m->expulsion_point[j] = l->point[j] - m->body_com[3 * m->trunk_body + j];
}

pt_model *pt_compile(const pt_spec *s, char *err, size_t errsz)
{
    if (err && errsz) err[0] = 0;
    pt_model *m = calloc(1, sizeof *m);
    int nbody = s->nbody + (s->has_neck && s->neck.model == PT_NECK_NM04);
    int nbushing = (s->has_neck ? (s->neck.model == PT_NECK_NM04 ? 2 : 1) : 0) + s->nbushing;
    double bushing_p[(2 + PT_SPEC_MAX_BUSHING) * PT_BUSHING_NPARAM];
    if (!m || alloc_arrays(m, nbody, nbushing, s->nload) < 0) goto oom;
    snprintf(m->name, sizeof m->name, "%s", s->name);
    m->dt = s->dt;
    memcpy(m->gravity, s->gravity, sizeof m->gravity);
    m->nbody = s->nbody;
    spec_body placed[PT_SPEC_MAX_BODY];
    spec_place_fetus(s, placed);
    for (int i = 0; i < s->nbody; i++) copy_body(m, i, &placed[i]);
    m->neck_bushing = m->neck_bushing_lower = -1;
    if (s->has_neck) compile_neck(m, s, &m->nbody, bushing_p);
    for (int k = 0; k < m->nbushing; k++) m->bushing_release[k] = -1;
    for (int i = 0; i < s->nbushing; i++) {
        const spec_bushing *b = &s->bushing[i];
        int k = m->nbushing++;
        set_bushing(m, k, b->name, pt_body_index(m, b->parent), b->parent_anchor, pt_body_index(m, b->child),
                    b->child_anchor, b->length, b->distance);
        m->bushing_release[k] = b->release_event;
        memcpy(bushing_p + k * PT_BUSHING_NPARAM, b->p, sizeof b->p);
        /* at rest in the starting poses: the child anchor's frame is the parent's there */
        int p = m->bushing_parent[k], c = m->bushing_child[k];
        ptu_q_store(&m->bushing_child_quat[4 * k],
                    ptu_q_mul(ptu_q_conj(ptu_q_load(&m->body_quat0[4 * c])), ptu_q_load(&m->body_quat0[4 * p])));
    }

    m->nfree = 0;
    for (int i = 0; i < m->nbody; i++) m->body_free_index[i] = m->body_fixed[i] ? -1 : m->nfree++;

    m->nload = s->nload;
    for (int i = 0; i < s->nload; i++) {
        pt_load *l = &m->load[i];
        l->body = pt_body_index(m, s->load[i].body);
        l->frame_bushing = s->load[i].frame_neck ? (m->neck_bushing_lower >= 0 ? m->neck_bushing_lower : m->neck_bushing) : -1;
        memcpy(l->force, s->load[i].force, sizeof l->force);
        memcpy(l->torque, s->load[i].torque, sizeof l->torque);
        l->start = s->load[i].start;
        l->end = s->load[i].end;
    }

    anat_pelves pelves = {.data_dir = s->data_dir};
    int built = contact_compile(m, &s->contact, &pelves, &m->contact, err, errsz) == 0 &&
                tissue_compile(m, s->tissue, s->ntissue, &pelves, &m->tissues, err, errsz) == 0;
    if (pelves.built[ANAT_SOURCE_VHF] || pelves.built[ANAT_SOURCE_VHF + 1]) m->credit = PT_VHF_CREDIT;
    anat_pelves_free(&pelves);
    if (!built) {
        pt_model_free(m);
        return NULL;
    }
    compile_labour(m, s);
    if (model_build_params(m, bushing_p, s->has_labour ? s->labour.p : NULL) < 0) goto oom;
    model_build_layout(m);
    return m;

oom:
    if (err && errsz) snprintf(err, errsz, "out of memory compiling the model");
    pt_model_free(m);
    return NULL;
}

void pt_model_free(pt_model *m)
{
    if (!m) return;
    void *arrays[] = {m->body_name, m->body_mass, m->body_inertia, m->body_lin_damp, m->body_rot_damp,
                      m->body_fixed, m->body_com, m->body_pos0, m->body_quat0, m->body_vel0,
                      m->body_angvel0, m->body_shape, m->body_size, m->body_shape_quat, m->body_free_index,
                      m->body_param_adr, m->bushing_name, m->bushing_parent, m->bushing_child,
                      m->bushing_parent_pos, m->bushing_parent_quat, m->bushing_child_pos,
                      m->bushing_child_quat, m->bushing_rest_length, m->bushing_distance, m->bushing_release,
                      m->bushing_param_adr, m->load, m->param_info, m->param_default};
    for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++) free(arrays[i]);
    contact_model_free(m->contact);
    tissue_model_free(m->tissues);
    free(m);
}

int pt_body_index(const pt_model *m, const char *name)
{
    for (int i = 0; i < m->nbody; i++)
        if (strcmp(m->body_name[i], name) == 0) return i;
    return -1;
}
