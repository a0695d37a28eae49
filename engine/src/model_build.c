#include "model_build.h"
#include "bushing_fields.h"
#include "state_fields.h"
#include "rigid_system.h"
#include "labour_fields.h"
#include "tissue_model.h"
#include "partus/param.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void describe(pt_param_info *p, const char *owner, const char *key, const char *unit,
                     double min, double max, double scale, int slot, const char *doc)
{
    snprintf(p->path, sizeof p->path, "%s.%s", owner, key);
    snprintf(p->unit, sizeof p->unit, "%s", unit);
    p->min = min;
    p->max = max;
    p->scale = scale;
    p->slot = slot;
    snprintf(p->doc, sizeof p->doc, "%s", doc);
}

int model_build_params(pt_model *m, const double *bushing_p, const double *labour_p)
{
    int runtime_fields = 0;
    for (int i = 0; i < pt_bushing_nfields; i++) runtime_fields += pt_bushing_fields[i].runtime;
    int nlabour = labour_p ? PT_LABOUR_NPARAM : 0;
    int ntissue_p = m->tissues ? m->tissues->ntissue * PT_TISSUE_NPARAM : 0;
    m->nslot = m->nbushing * PT_BUSHING_NPARAM + 2 * m->nbody + nlabour + ntissue_p;
    m->nparam = m->nbushing * runtime_fields + 2 * m->nbody + nlabour + ntissue_p;
    m->param_info = calloc((size_t)m->nparam, sizeof *m->param_info);
    m->param_default = calloc((size_t)m->nslot, sizeof(double));
    if (!m->param_info || !m->param_default) return -1;
    int np = 0;
    for (int b = 0; b < m->nbushing; b++) {
        m->bushing_param_adr[b] = b * PT_BUSHING_NPARAM;
        memcpy(&m->param_default[m->bushing_param_adr[b]], bushing_p + b * PT_BUSHING_NPARAM,
               sizeof(double) * PT_BUSHING_NPARAM);
        for (int i = 0; i < pt_bushing_nfields; i++) {
            const bushing_field *f = &pt_bushing_fields[i];
            if (!f->runtime) continue;
            describe(&m->param_info[np++], m->bushing_name[b], f->key, f->unit, f->min, f->max,
                     f->scale, m->bushing_param_adr[b] + f->param, f->doc);
        }
    }
    for (int i = 0; i < m->nbody; i++) {
        int slot = m->nbushing * PT_BUSHING_NPARAM + 2 * i;
        m->body_param_adr[i] = slot;
        m->param_default[slot] = m->body_lin_damp[i];
        m->param_default[slot + 1] = m->body_rot_damp[i];
        describe(&m->param_info[np++], m->body_name[i], "linear_damping_ns_per_m", "N s/m", 0, 1e6, 1.0,
                 slot, "damping of the body's velocity");
        describe(&m->param_info[np++], m->body_name[i], "rotational_damping_nms_per_deg", "N m s/deg", 0,
                 1e4, 180.0 / PT_PI, slot + 1, "damping of the body's angular velocity");
    }
    m->labour_param_adr = m->nbushing * PT_BUSHING_NPARAM + 2 * m->nbody;
    for (int i = 0; i < nlabour; i++) {
        const labour_field *f = &pt_labour_fields[i];
        int slot = m->labour_param_adr + f->param;
        m->param_default[slot] = labour_p[f->param];
        describe(&m->param_info[np++], f->section, f->key, f->unit, f->min, f->max, 1.0, slot, f->doc);
    }
    for (int i = 0; m->tissues && i < m->tissues->ntissue; i++) {
        pt_tissue *t = &m->tissues->tissue[i];
        t->param_adr = m->labour_param_adr + nlabour + i * PT_TISSUE_NPARAM;
        double *v = &m->param_default[t->param_adr];
        v[PT_TP_BULK] = t->tled.material.bulk;
        v[PT_TP_SHEAR] = t->tled.material.shear;
        v[PT_TP_DAMPING] = t->tled.damping;
        v[PT_TP_FRICTION] = t->friction;
        /* a stiffer material takes more substeps (tissue_step.c), so the step stays stable */
        describe(&m->param_info[np++], t->name, "bulk_pa", "Pa", 1e3, 1e8, 1.0, t->param_adr + PT_TP_BULK,
                 "bulk modulus K of the Neo-Hookean tissue");
        describe(&m->param_info[np++], t->name, "shear_pa", "Pa", 1e2, 1e7, 1.0, t->param_adr + PT_TP_SHEAR,
                 "shear modulus G of the Neo-Hookean tissue");
        describe(&m->param_info[np++], t->name, "damping_per_s", "1/s", 0, 1e4, 1.0, t->param_adr + PT_TP_DAMPING,
                 "mass-proportional damping of the tissue");
        describe(&m->param_info[np++], t->name, "friction", "", 0, 10, 1.0, t->param_adr + PT_TP_FRICTION,
                 "Coulomb friction between the tissue and the fetus");
    }
    return 0;
}

static uint64_t fnv1a(uint64_t h, const void *p, size_t n)
{
    const unsigned char *c = p;
    for (size_t i = 0; i < n; i++) {
        h ^= c[i];
        h *= 1099511628211ULL;
    }
    return h;
}

void model_build_layout(pt_model *m)
{
    uint64_t h = 1469598103934665603ULL;
#define HASH_FIELD(type, name, count)                  \
    {                                                  \
        long long c_ = (long long)(count);             \
        h = fnv1a(h, #name, sizeof #name);             \
        h = fnv1a(h, &c_, sizeof c_);                  \
        h = fnv1a(h, #type, sizeof #type);             \
    }
    PT_STATE_SCALARS(HASH_FIELD)
    PT_STATE_ARRAYS(HASH_FIELD)
#undef HASH_FIELD
    /* A tissue's displacements are indexed by its mesh's nodes: a state saved with another mesh
     * of the same size (other anatomy, another numbering) is another layout, not this one. */
    for (int i = 0; m->tissues && i < m->tissues->ntissue; i++) {
        const pt_tetmesh *t = &m->tissues->tissue[i].mesh;
        h = fnv1a(h, t->node, 3 * sizeof *t->node * (size_t)t->nnode);
        h = fnv1a(h, t->elem, 4 * sizeof *t->elem * (size_t)t->nelem);
    }
    m->layout_hash = h;
    /* rollback copy of the state plus the rigid-body system, each 64-byte aligned */
    m->arena_size = (pt_state_bytes(m) + 64) + rigid_system_bytes(m) + 256 + contact_arena_bytes(m) +
                    tissue_arena_bytes(m);
}
