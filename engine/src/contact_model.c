/* Compiles the contact section: loads or generates each mesh (building the pelvis a mesh entry
 * names), scales and builds its tree, turns body shapes into convex shapes, and pairs every
 * colliding body with every mesh on another body (unless both are fixed). */
#include "contact_model.h"
#include "anatomy_source.h"
#include "partus/model.h"
#include "partus/contact.h"
#include "partus/error.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* One bone of the pelvis a mesh entry names, or all four as one mesh, in the pelvis frame. */
static int pelvis_mesh(const spec_contact_mesh *s, anat_pelves *pelves, pt_trimesh *out, char *err, size_t errsz)
{
    const pt_pelvis *pv = anat_pelves_get(pelves, s->pelvis_source, s->pelvis_decimated, err, errsz);
    if (!pv) return -1;
    int lo = s->pelvis_bone == PT_CMESH_ALL_BONES ? 0 : s->pelvis_bone;
    int hi = s->pelvis_bone == PT_CMESH_ALL_BONES ? PTT_PELVIS_NBONE : s->pelvis_bone + 1;
    int nv = 0, nt = 0;
    for (int b = lo; b < hi; b++) nv += pv->bone[b]->nvert, nt += pv->bone[b]->ntri;
    double *v = malloc(sizeof(double) * 3 * (size_t)nv);
    int *t = malloc(sizeof(int) * 3 * (size_t)nt), rc = -1;
    if (v && t) {
        nv = nt = 0;
        for (int b = lo; b < hi; b++) {
            const pt_trimesh *m = pv->bone[b];
            memcpy(v + 3 * nv, m->vert, sizeof(double) * 3 * (size_t)m->nvert);
            for (int i = 0; i < 3 * m->ntri; i++) t[3 * nt + i] = m->tri[i] + nv;
            nv += m->nvert;
            nt += m->ntri;
        }
        rc = ptu_trimesh_init(out, v, nv, t, nt, PT_TRIMESH_ACTIVE_EDGE_ANGLE, err, errsz);
    } else {
        snprintf(err, errsz, "out of memory");
    }
    free(v);
    free(t);
    return rc < 0 ? -1 : 0;
}

static int build_mesh(const spec_contact_mesh *s, anat_pelves *pelves, pt_contact_mesh *cm, char *err, size_t errsz)
{
    char inner[256] = "";
    int rc;
    switch (s->kind) {
    case PT_CMESH_FUNNEL:
        rc = ptu_trimesh_funnel(&cm->mesh, s->funnel[0], s->funnel[1], s->funnel[2], s->funnel[3], s->funnel_n[0],
                                s->funnel_n[1]);
        break;
    case PT_CMESH_GRID: rc = ptu_trimesh_grid(&cm->mesh, s->grid_n[0], s->grid_n[1], s->grid[0], s->grid[1]); break;
    case PT_CMESH_PELVIS: rc = pelvis_mesh(s, pelves, &cm->mesh, inner, sizeof inner); break;
    default: rc = ptu_trimesh_load_obj(&cm->mesh, s->path, inner, sizeof inner); break;
    }
    if (rc < 0) {
        snprintf(err, errsz, "contact mesh on '%s': %s", s->body, inner[0] ? inner : "cannot build the mesh");
        return -1;
    }
    for (int i = 0; i < cm->mesh.nvert; i++)
        for (int k = 0; k < 3; k++) cm->mesh.vert[3 * i + k] *= s->scale[k];
    /* Normals and pseudonormals were derived before scaling; rebuild them from the scaled mesh. */
    pt_trimesh scaled;
    rc = ptu_trimesh_init(&scaled, cm->mesh.vert, cm->mesh.nvert, cm->mesh.tri, cm->mesh.ntri,
                          PT_TRIMESH_ACTIVE_EDGE_ANGLE, inner, sizeof inner);
    ptu_trimesh_free(&cm->mesh);
    if (rc < 0 || ptu_bvh_build(&cm->bvh, &scaled, inner, sizeof inner) < 0) {
        snprintf(err, errsz, "contact mesh on '%s': %s", s->body, inner);
        ptu_trimesh_free(&scaled);
        return -1;
    }
    cm->mesh = scaled;
    memcpy(cm->pos, s->pos, sizeof cm->pos);
    memcpy(cm->quat, s->quat, sizeof cm->quat);
    return 0;
}

static int wants_convex(const pt_model *m, const spec_contact *c, int b)
{
    if (c->nbody == 0) {
        for (int j = 0; j < c->nmesh; j++)
            if (strcmp(c->mesh[j].body, m->body_name[b]) == 0) return 0;
        return m->body_shape[b] != PT_SHAPE_NONE;
    }
    for (int j = 0; j < c->nbody; j++)
        if (strcmp(c->body[j], m->body_name[b]) == 0) return 1;
    return 0;
}

int contact_compile(const pt_model *m, const spec_contact *c, anat_pelves *pelves, pt_contact_model **out, char *err,
                    size_t errsz)
{
    *out = NULL;
    if (!c->enabled) return 0;
    pt_contact_model *cm = calloc(1, sizeof *cm);
    if (!cm) goto oom;
    cm->params = (pt_contact_params){c->stiffness, c->damping, c->friction, c->tangent_stiffness, c->tangent_damping};
    cm->mesh = calloc((size_t)c->nmesh, sizeof *cm->mesh);
    cm->convex_body = calloc((size_t)m->nbody, sizeof(int));
    cm->convex = calloc((size_t)m->nbody, sizeof(pt_convex));
    size_t maxpair = (size_t)m->nbody * (size_t)c->nmesh + 1;
    cm->pair_convex = calloc(maxpair, sizeof(int));
    cm->pair_mesh = calloc(maxpair, sizeof(int));
    cm->pair_merge = calloc(maxpair, sizeof(pt_manifold_params));
    if (!cm->mesh || !cm->convex_body || !cm->convex || !cm->pair_convex || !cm->pair_mesh || !cm->pair_merge) goto oom;
    for (int i = 0; i < c->nmesh; i++) {
        cm->mesh[i].body = pt_body_index(m, c->mesh[i].body);
        if (build_mesh(&c->mesh[i], pelves, &cm->mesh[i], err, errsz) < 0) goto fail;
        cm->nmesh++;
    }
    for (int b = 0; b < m->nbody; b++) {
        if (!wants_convex(m, c, b)) continue;
        pt_convex *cv = &cm->convex[cm->nconvex];
        if (ptu_convex_from_shape(m->body_shape[b], &m->body_size[3 * b], cv) < 0) {
            snprintf(err, errsz, "contact.bodies: '%s' has no shape to collide with", m->body_name[b]);
            goto fail;
        }
        char inner[128];
        if (ptu_convex_check(cv, inner, sizeof inner) < 0) {
            snprintf(err, errsz, "contact: body '%s': %s", m->body_name[b], inner);
            goto fail;
        }
        cm->convex_body[cm->nconvex++] = b;
    }
    for (int i = 0; i < cm->nconvex; i++)
        for (int j = 0; j < cm->nmesh; j++) {
            int a = cm->convex_body[i], b = cm->mesh[j].body;
            if (a == b || (m->body_fixed[a] && m->body_fixed[b])) continue;
            int p = cm->npair++;
            cm->pair_convex[p] = i;
            cm->pair_mesh[p] = j;
            /* Triangle contacts closer than a quarter of the body's smallest half-size are one point. */
            cm->pair_merge[p] = (pt_manifold_params){0.25 * ptu_convex_min_radius(&cm->convex[i]), cos(20 * PT_DEG)};
        }
    if (cm->npair == 0) {
        snprintf(err, errsz, "contact: no body can touch a mesh (meshes need a moving body with a shape on another body)");
        goto fail;
    }
    cm->cand_cap = 16384;
    *out = cm;
    return 0;
oom:
    snprintf(err, errsz, "contact: out of memory");
fail:
    contact_model_free(cm);
    return -1;
}

void contact_model_free(pt_contact_model *c)
{
    if (!c) return;
    for (int i = 0; i < c->nmesh; i++) {
        ptu_bvh_free(&c->mesh[i].bvh);
        ptu_trimesh_free(&c->mesh[i].mesh);
    }
    free(c->mesh);
    free(c->convex_body);
    free(c->convex);
    free(c->pair_convex);
    free(c->pair_mesh);
    free(c->pair_merge);
    free(c);
}

size_t contact_state_len(const pt_model *m)
{
    return m->contact ? 1 + (size_t)m->contact->npair * PT_CONTACT_PAIR_STRIDE : 0;
}

size_t contact_force_len(const pt_model *m)
{
    return m->contact ? (size_t)m->contact->npair * PT_MANIFOLD_MAX * 3 : 0;
}

size_t contact_arena_bytes(const pt_model *m)
{
    if (!m->contact) return 0;
    /* contact_apply collides the pairs at once: each has its candidate triangles, raw contacts and count */
    size_t per_pair = (size_t)m->contact->cand_cap * sizeof(int) + PT_MANIFOLD_RAW_MAX * sizeof(pt_contact_raw) +
                      sizeof(int);
    return (size_t)m->contact->npair * per_pair + 3 * 64;
}

int pt_contact_mesh_count(const pt_model *m) { return m->contact ? m->contact->nmesh : 0; }

int pt_contact_mesh_get(const pt_model *m, int i, pt_contact_mesh_info *out)
{
    if (i < 0 || i >= pt_contact_mesh_count(m)) return PT_ERANGE;
    const pt_contact_mesh *cm = &m->contact->mesh[i];
    out->body = cm->body;
    memcpy(out->pos, cm->pos, sizeof out->pos);
    memcpy(out->quat, cm->quat, sizeof out->quat);
    out->nvert = cm->mesh.nvert;
    out->ntri = cm->mesh.ntri;
    out->vert = cm->mesh.vert;
    out->tri = cm->mesh.tri;
    return PT_OK;
}
