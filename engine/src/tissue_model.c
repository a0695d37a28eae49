/* Compiles the scenario's soft tissues: builds each TLED model, keeps its mesh and boundary,
 * resolves the bodies it touches and lays out its nodes in the concatenated tissue arrays. */
#include "tissue_model.h"
#include "contact_force.h"
#include "tissue_attach.h"
#include "tissue_overlap.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TISSUE_PARALLEL_MIN_ELEMS 8192

/* A moving body with a primitive shape: what a tissue touches when its list is not given. */
static int touchable(const pt_model *m, int b) { return !m->body_fixed[b] && m->body_shape[b] != PT_SHAPE_NONE; }

static int resolve_bodies(const pt_model *m, const spec_tissue *s, pt_tissue *t, char *err, size_t errsz)
{
    t->nbody = 0;
    for (int b = 0; b < m->nbody && s->ncontact < 0; b++) {
        if (!touchable(m, b)) continue;
        if (t->nbody == PT_TISSUE_MAX_BODY) {
            snprintf(err, errsz, "tissue '%s': more than %d bodies could touch it; list them in contact_bodies",
                     s->name, PT_TISSUE_MAX_BODY);
            return -1;
        }
        t->body[t->nbody++] = b;
    }
    for (int i = 0; i < s->ncontact; i++) {
        int b = pt_body_index(m, s->contact[i]);
        if (b < 0 || !touchable(m, b)) {
            snprintf(err, errsz, "tissue '%s': contact body '%s' %s", s->name, s->contact[i],
                     b < 0 ? "is not a body of this scenario" : "must move and have a shape");
            return -1;
        }
        t->body[t->nbody++] = b;
    }
    for (int i = 0; i < t->nbody; i++)
        ptu_convex_from_shape(m->body_shape[t->body[i]], &m->body_size[3 * t->body[i]], &t->convex[i]);
    return 0;
}

int tissue_compile(const pt_model *m, const spec_tissue *s, int ntissue, anat_pelves *pelves, pt_tissue_model **out,
                   char *err, size_t errsz)
{
    *out = NULL;
    if (ntissue == 0) return 0;
    pt_tissue_model *tm = calloc(1, sizeof *tm);
    if (!tm || !(tm->tissue = calloc((size_t)ntissue, sizeof *tm->tissue))) {
        snprintf(err, errsz, "tissues: out of memory");
        free(tm);
        return -1;
    }
    for (int i = 0; i < ntissue; i++) {
        pt_tissue *t = &tm->tissue[i];
        snprintf(t->name, sizeof t->name, "%s", s[i].name);
        if (resolve_bodies(m, &s[i], t, err, errsz) < 0 || tissue_build(&s[i], pelves, &t->mesh, &t->tled, err, errsz) < 0)
            goto fail;
        tm->ntissue++;
        tissue_attach_resolve(m, t);
        if (tissue_check_start(m, t, err, errsz) < 0) goto fail;
        /* In a step each substep is its own advance, so each pays for starting a thread team;
         * below this size that costs more than the second thread saves. */
        if (t->tled.parallel_min_elems < TISSUE_PARALLEL_MIN_ELEMS) t->tled.parallel_min_elems = TISSUE_PARALLEL_MIN_ELEMS;
        char inner[256];
        if (pt_tetmesh_boundary(&t->mesh, &t->surface, inner, sizeof inner) != 0) {
            snprintf(err, errsz, "tissue '%s': %s", t->name, inner);
            goto fail;
        }
        t->node_adr = tm->nnode;
        t->elem_adr = tm->nelem;
        t->contact_adr = tm->ncontact;
        tm->nnode += t->tled.nnode;
        tm->nelem += t->tled.nelem;
        tm->ncontact += t->nbody;
        t->friction = s[i].friction;
        t->wave_sq = t->tled.material.bulk + 4.0 / 3.0 * t->tled.material.shear;
    }
    *out = tm;
    return 0;
fail:
    tissue_model_free(tm);
    return -1;
}

void tissue_model_free(pt_tissue_model *tm)
{
    if (!tm) return;
    for (int i = 0; i < tm->ntissue; i++) {
        pt_tled_model_free(&tm->tissue[i].tled);
        pt_tetmesh_free(&tm->tissue[i].mesh);
        pt_surfmesh_free(&tm->tissue[i].surface);
    }
    free(tm->tissue);
    free(tm);
}

size_t tissue_node_len(const pt_model *m) { return m->tissues ? (size_t)m->tissues->nnode : 0; }
size_t tissue_elem_len(const pt_model *m) { return m->tissues ? (size_t)m->tissues->nelem : 0; }
size_t tissue_contact_len(const pt_model *m)
{
    return m->tissues ? (size_t)m->tissues->ncontact * PT_TISSUE_CONTACT_STRIDE : 0;
}
size_t tissue_clock_len(const pt_model *m)
{
    return m->tissues ? (size_t)m->tissues->ntissue * PT_TISSUE_CLOCK_STRIDE : 0;
}

size_t tissue_arena_bytes(const pt_model *m)
{
    /* per node: world positions now and one substep earlier, the displacement at the start of
     * the step, the index of a node the projection moved, whether it was projected and its push
     * on the body; per element: whether it was checked and its index in the list of those to
     * check; the start-of-step poses; and the frequency estimate's 15 doubles per node, taken
     * and released before the rest */
    if (!m->tissues) return 0;
    return (24 * sizeof(double) + sizeof(int) + 1 + sizeof(pt_wrench)) * tissue_node_len(m) +
           (1 + sizeof(int)) * tissue_elem_len(m) + 7 * sizeof(double) * (size_t)m->nbody + 512;
}
