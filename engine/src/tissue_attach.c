/* Tissue nodes held to a moving bone follow it. A fixed node belongs to the bone whose collision
 * mesh is nearest, within the distance at which the anatomy holds a node to bone; nodes fixed
 * by a plane, or far from every mesh, stay where they are. */
#include "tissue_attach.h"

#include <stdio.h>
#include <stdlib.h>

#include "bvh.h"
#include "contact_model.h"
#include "partus/anatomy_tissue.h"

#define ATTACH_SLACK_M 0.001

/* The body frame's pose at the model's start: where the node's local position is measured. */
static void start_pose(const pt_model *m, int b, pt_vec3 *com, pt_quat *q)
{
    *com = ptu_v3_load(&m->body_pos0[3 * b]);
    *q = ptu_q_load(&m->body_quat0[4 * b]);
}

/* The moving body whose mesh lies nearest x0 (within reach), or -1. */
static int nearest_moving_bone(const pt_model *m, const double x0[3], double reach)
{
    const pt_contact_model *cm = m->contact;
    int best = -1;
    double best_d = reach;
    for (int i = 0; cm && i < cm->nmesh; i++) {
        const pt_contact_mesh *mesh = &cm->mesh[i];
        pt_vec3 com;
        pt_quat qb;
        start_pose(m, mesh->body, &com, &qb);
        pt_vec3 origin = ptu_v3_sub(com, ptu_q_rotate(qb, ptu_v3_load(&m->body_com[3 * mesh->body])));
        pt_quat qm = ptu_q_mul(qb, ptu_q_load(mesh->quat));
        pt_vec3 tm = ptu_v3_add(origin, ptu_q_rotate(qb, ptu_v3_load(mesh->pos)));
        pt_vec3 local = ptu_q_unrotate(qm, ptu_v3_sub(ptu_v3_load(x0), tm));
        double p[3] = {local.x, local.y, local.z};
        pt_closest c;
        if (ptu_bvh_closest(&mesh->bvh, &mesh->mesh, p, best_d, &c) < 0 || !(c.dist < best_d)) continue;
        best_d = c.dist;
        best = m->body_fixed[mesh->body] ? -2 - i : mesh->body;
    }
    return best < -1 ? -1 : best;
}

int tissue_attach_resolve(const pt_model *m, pt_tissue *t, char *err, size_t errsz)
{
    const pt_tled_model *tl = &t->tled;
    t->nattach = 0;
    t->nattach_body = 0;
    int *body = malloc(sizeof(int) * (size_t)tl->nnode);
    if (!body) goto oom;
    for (int n = 0; n < tl->nnode; n++) {
        body[n] = tl->dmask[n] == 7 ? nearest_moving_bone(m, tl->x0 + 3 * n, PT_TISSUE_FIX_DISTANCE_M + ATTACH_SLACK_M) : -1;
        if (body[n] >= 0) t->nattach++;
    }
    if (t->nattach == 0) {
        free(body);
        return 0;
    }
    t->attach_node = malloc(sizeof(int) * (size_t)t->nattach);
    t->attach_k = malloc(sizeof(int) * (size_t)t->nattach);
    t->attach_local = malloc(3 * sizeof(double) * (size_t)t->nattach);
    if (!t->attach_node || !t->attach_k || !t->attach_local) goto oom;
    int a = 0;
    for (int n = 0; n < tl->nnode; n++) {
        if (body[n] < 0) continue;
        int k = 0;
        while (k < t->nattach_body && t->attach_body[k] != body[n]) k++;
        if (k == t->nattach_body) {
            if (k == PT_TISSUE_MAX_BODY) {
                snprintf(err, errsz, "tissue '%s': attached to more than %d moving bones", t->name, PT_TISSUE_MAX_BODY);
                free(body);
                return -1;
            }
            t->attach_body[t->nattach_body++] = body[n];
        }
        pt_vec3 com;
        pt_quat q;
        start_pose(m, body[n], &com, &q);
        ptu_v3_store(t->attach_local + 3 * a, ptu_q_unrotate(q, ptu_v3_sub(ptu_v3_load(tl->x0 + 3 * n), com)));
        t->attach_node[a] = n;
        t->attach_k[a++] = k;
    }
    free(body);
    return 0;
oom:
    free(body);
    snprintf(err, errsz, "tissue '%s': out of memory", t->name);
    return -1;
}

void tissue_attach_place(const pt_tissue *t, int k, pt_vec3 com, pt_quat q, double *dvalue)
{
    for (int a = 0; a < t->nattach; a++) {
        if (t->attach_k[a] != k) continue;
        int n = t->attach_node[a];
        pt_vec3 x = ptu_v3_add(com, ptu_q_rotate(q, ptu_v3_load(t->attach_local + 3 * a)));
        ptu_v3_store(dvalue + 3 * n, ptu_v3_sub(x, ptu_v3_load(t->tled.x0 + 3 * n)));
    }
}
