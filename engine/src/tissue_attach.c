/* Tissue nodes on a moving bone are left free. A fixed node belongs to the bone whose collision
 * mesh is nearest, within the distance at which the anatomy holds a node to bone; nodes fixed
 * by a plane, or far from every mesh, stay held. */
#include "tissue_attach.h"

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

void tissue_attach_resolve(const pt_model *m, pt_tissue *t)
{
    pt_tled_model *tl = &t->tled;
    for (int n = 0; n < tl->nnode; n++) {
        if (tl->dmask[n] != 7 || nearest_moving_bone(m, tl->x0 + 3 * n, PT_TISSUE_FIX_DISTANCE_M + ATTACH_SLACK_M) < 0)
            continue;
        tl->dmask[n] = 0;
        tl->nconstrained--;
    }
}
