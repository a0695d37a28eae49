/* A model's published parts (pd_model_out): built on the sim thread when a scenario loads, so
 * that publishing a frame afterwards allocates nothing, and swapped into the session at once. */
#include "daemon.h"
#include "tissue_mesh.h"
#include "body_mesh.h"

#include <stdio.h>
#include <stdlib.h>

int pd_model_out_build(pd_model_out *o, pd_session *s, const char *scenario, const pt_model *m)
{
    *o = (pd_model_out){0};
    o->pose = calloc((size_t)m->nbody * 7 + 1, sizeof *o->pose);
    if (!o->pose || pd_tissue_frame_init(&o->tissue, m, ++s->model_gen) < 0) goto fail;
    o->scene = pd_scene_json(s->id, scenario, m, pd.cfg.frame_rate_hz);
    if (!o->scene) goto fail;
    if (pt_tissue_count(m) > o->tissue.n)
        fprintf(stderr, "partusd: session %u: %s has %d soft tissues; frames carry the first %d\n", s->id, scenario,
                pt_tissue_count(m), o->tissue.n);
    for (; o->nmesh < o->tissue.n; o->nmesh++)
        if (!(o->mesh[o->nmesh] = pd_tissue_mesh_json(m, o->nmesh, &o->mesh_len[o->nmesh]))) goto fail;
    for (int b = 0; b < m->nbody && PD_BODY_DOC + b < PD_MAX_DOCS; b++) {
        o->mesh[PD_BODY_DOC + b] = pd_body_mesh_obj(m, b, &o->mesh_len[PD_BODY_DOC + b]);
        if (!o->mesh[PD_BODY_DOC + b] && o->mesh_len[PD_BODY_DOC + b]) goto fail;
    }
    return 0;
fail:
    pd_model_out_free(o);
    return -1;
}

void pd_model_out_install(pd_session *s, pd_model_out *o)
{
    free(s->slot_pose);
    pd_tissue_frame_free(&s->slot_tissue);
    free(s->scene);
    for (int i = 0; i < PD_MAX_DOCS; i++) free(s->mesh[i]);
    s->slot_pose = o->pose;
    s->slot_tissue = o->tissue;
    s->scene = o->scene;
    for (int i = 0; i < PD_MAX_DOCS; i++) {
        s->mesh[i] = o->mesh[i];
        s->mesh_len[i] = o->mesh_len[i];
    }
    s->nmesh = o->nmesh;
    s->scene_version++;
    *o = (pd_model_out){0};
}

void pd_model_out_free(pd_model_out *o)
{
    free(o->pose);
    pd_tissue_frame_free(&o->tissue);
    free(o->scene);
    for (int i = 0; i < PD_MAX_DOCS; i++) free(o->mesh[i]);
    *o = (pd_model_out){0};
}
