/* pt_data: one allocation holds every field of the table in state_fields.h plus the arena. */
#include "state_fields.h"
#include "partus/data.h"

#include <stdlib.h>
#include <string.h>

#define ALIGN64(n) (((n) + 63) & ~(size_t)63)

static size_t field_bytes(const pt_model *m)
{
    size_t total = 0;
#define SIZE_FIELD(type, name, count) total += ALIGN64(sizeof(type) * (size_t)(count));
    PT_STATE_ARRAYS(SIZE_FIELD)
    PT_DERIVED_ARRAYS(SIZE_FIELD)
#undef SIZE_FIELD
    return total;
}

pt_data *pt_data_create(const pt_model *m)
{
    pt_data *d = calloc(1, sizeof *d);
    if (!d) return NULL;
    size_t fields = field_bytes(m);
    unsigned char *block = aligned_alloc(64, ALIGN64(fields + m->arena_size));
    if (!block) {
        free(d);
        return NULL;
    }
    memset(block, 0, ALIGN64(fields + m->arena_size));
    d->storage = block;
    size_t at = 0;
#define PLACE_FIELD(type, name, count)                   \
    d->name = (type *)(block + at);                      \
    at += ALIGN64(sizeof(type) * (size_t)(count));
    PT_STATE_ARRAYS(PLACE_FIELD)
    PT_DERIVED_ARRAYS(PLACE_FIELD)
#undef PLACE_FIELD
    d->arena = block + at;
    d->arena_size = m->arena_size;
    pt_reset(m, d);
    return d;
}

void pt_data_free(pt_data *d)
{
    if (!d) return;
    free(d->storage);
    free(d);
}

void pt_reset(const pt_model *m, pt_data *d)
{
    d->time = 0;
    d->nstep = 0;
    d->warnings = 0;
    memcpy(d->body_pos, m->body_pos0, sizeof(double) * 3 * (size_t)m->nbody);
    memcpy(d->body_quat, m->body_quat0, sizeof(double) * 4 * (size_t)m->nbody);
    memcpy(d->body_vel, m->body_vel0, sizeof(double) * 3 * (size_t)m->nbody);
    memcpy(d->body_angvel, m->body_angvel0, sizeof(double) * 3 * (size_t)m->nbody);
    memcpy(d->param, m->param_default, sizeof(double) * (size_t)m->nslot);
    for (int i = 0; i < PT_MAX_APPLIED; i++) d->applied_body[i] = -1;
    memset(d->applied_point, 0, sizeof(double) * 3 * PT_MAX_APPLIED);
    memset(d->applied_force, 0, sizeof(double) * 3 * PT_MAX_APPLIED);
    memset(d->applied_left, 0, sizeof(double) * PT_MAX_APPLIED);
    for (int i = 0; i < PT_LABOUR_NEVENT; i++) d->event_time[i] = -1;
    memset(d->labour_track, 0, sizeof(double) * PT_LABOUR_NTRACK);
    memset(d->contact_state, 0, sizeof(double) * contact_state_len(m));
    memset(d->tissue_u, 0, sizeof(double) * 3 * tissue_node_len(m));
    memset(d->tissue_u_prev, 0, sizeof(double) * 3 * tissue_node_len(m));
    memset(d->tissue_clock, 0, sizeof(double) * tissue_clock_len(m));
    memset(d->tissue_contact, 0, sizeof(double) * tissue_contact_len(m));
#define ZERO_FIELD(type, name, count) memset(d->name, 0, sizeof(type) * (size_t)(count));
    PT_DERIVED_ARRAYS(ZERO_FIELD)
#undef ZERO_FIELD
    d->arena_top = 0;
}
