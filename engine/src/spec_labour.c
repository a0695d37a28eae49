/* The scenario's labour section: which bodies are head and trunk, the fetal position and
 * pelvis tilt, the obstetric planes, and the expulsion force. */
#include "spec_internal.h"
#include "partus/labour.h"

#include <stdio.h>
#include <string.h>

static const char *const labour_keys[] = {"head", "trunk", "fetal_position", "head_position_m", "pelvis_tilt_deg",
                                          "interspinous_y_m", "outlet_y_m", "expulsion_axis", "expulsion_point_m",
                                          "expulsion", "stall_s", NULL};

static int body_index(const pt_spec *s, const char *name)
{
    for (int i = 0; i < s->nbody; i++)
        if (strcmp(s->body[i].name, name) == 0) return i;
    return -1;
}

void spec_read_labour(json_t *o, pt_spec *s, spec_errors *e)
{
    spec_labour *l = &s->labour;
    memset(l, 0, sizeof *l);
    l->position = -1;
    for (int i = 0; i < PT_LABOUR_NPARAM; i++) l->p[i] = pt_labour_fields[i].def;
    if (!spec_expect_object(o, "labour", e)) return;
    spec_unknown_keys(o, "labour", labour_keys, e);
    spec_string(o, "head", "labour", "head", 0, l->head, sizeof l->head, e);
    spec_string(o, "trunk", "labour", "trunk", 0, l->trunk, sizeof l->trunk, e);
    if (body_index(s, l->head) < 0) spec_errorf(e, "labour.head", "'%s' is not a body of this scenario", l->head);
    if (body_index(s, l->trunk) < 0) spec_errorf(e, "labour.trunk", "'%s' is not a body of this scenario", l->trunk);
    int h = body_index(s, l->head);
    if (h >= 0 && s->body[h].shape != PT_SHAPE_ELLIPSOID && s->body[h].shape != PT_SHAPE_SPHERE)
        spec_errorf(e, "labour.head", "the head needs an ellipsoid or sphere shape (its leading point and size)");
    char pos[8];
    if (spec_string(o, "fetal_position", "labour", "", 0, pos, sizeof pos, e) == 1) {
        for (int p = 0; p < PT_NPOSITION; p++)
            if (strcmp(pos, pt_position_name(p)) == 0) l->position = p;
        if (l->position < 0)
            spec_errorf(e, "labour.fetal_position", "'%s' is not a position; use LOA, LOT, LOP, ROA, ROT, ROP, OA or OP", pos);
    }
    static const double zero[3] = {0, 0, 0}, down[3] = {0, -1, 0};
    spec_vec3(o, "head_position_m", "labour", "m", -1, 1, zero, l->position >= 0, l->head_position, e);
    double tilt;
    spec_number(o, "pelvis_tilt_deg", "labour", "deg", -45, 45, 0, 0, &tilt, e);
    l->tilt = tilt * PT_DEG;
    spec_number(o, "interspinous_y_m", "labour", "m", -0.3, 0.1, -0.04, 0, &l->spines_y, e);
    spec_number(o, "outlet_y_m", "labour", "m", -0.4, 0.1, -0.09, 0, &l->outlet_y, e);
    if (l->outlet_y >= l->spines_y) spec_errorf(e, "labour.outlet_y_m", "the outlet (%g m) must lie below the interspinous plane (%g m)", l->outlet_y, l->spines_y);
    if (spec_vec3(o, "expulsion_axis", "labour", "(direction)", -1, 1, down, 0, l->axis, e) == 1) {
        pt_vec3 a = ptu_v3_load(l->axis);
        if (ptu_v3_norm(a) < 1e-9) spec_errorf(e, "labour.expulsion_axis", "is the zero vector; a direction is required");
        else ptu_v3_store(l->axis, ptu_v3_normalize(a));
    }
    spec_vec3(o, "expulsion_point_m", "labour", "m", -1, 1, zero, 0, l->point, e);
    json_t *x = json_object_get(o, "expulsion");
    if (x && spec_expect_object(x, "labour.expulsion", e)) {
        const char *known[PT_LABOUR_NPARAM + 1];
        int n = 0;
        for (int i = 0; i < PT_LABOUR_NPARAM; i++)
            if (strcmp(pt_labour_fields[i].section, "expulsion") == 0) known[n++] = pt_labour_fields[i].key;
        known[n] = NULL;
        spec_unknown_keys(x, "labour.expulsion", known, e);
    }
    for (int i = 0; i < PT_LABOUR_NPARAM; i++) {
        const labour_field *f = &pt_labour_fields[i];
        json_t *from = strcmp(f->section, "expulsion") == 0 ? x : o;
        const char *path = strcmp(f->section, "expulsion") == 0 ? "labour.expulsion" : "labour";
        spec_number(from, f->key, path, f->unit, f->min, f->max, f->def, 0, &l->p[f->param], e);
    }
    if (l->p[PT_LP_FETAL_TO] < l->p[PT_LP_FETAL_FROM])
        spec_errorf(e, "labour.expulsion.fetal_axis_to_station_cm",
                    "(%g cm) must not lie above fetal_axis_from_station_cm (%g cm): the push turns as the head descends",
                    l->p[PT_LP_FETAL_TO], l->p[PT_LP_FETAL_FROM]);
}

/* Fetal frame to pelvis frame for a position: the vertex down (-y), the occiput (-z of the
 * fetus) at the position's angle in the transverse plane, then the pelvis tilt. */
static pt_quat fetal_rotation(const spec_labour *l)
{
    /* LOT: fetal x -> -z, y -> -y, z (face) -> -x, so the occiput points to maternal left */
    pt_mat3 lot = {{0, 0, -1, 0, -1, 0, -1, 0, 0}};
    pt_quat q = ptu_q_from_m3(lot);
    double angle = pt_position_angle_deg(l->position) * PT_DEG;
    q = ptu_q_mul(ptu_q_axis_angle(ptu_v3(0, 1, 0), -angle), q);
    return ptu_q_mul(ptu_q_axis_angle(ptu_v3(1, 0, 0), -l->tilt), q);
}

/* Marks the fetus: the head, the trunk and every body a bushing joins to them that is not fixed
 * (a shoulder girdle on the trunk; not the pelvis that holds the trunk upright). */
static void mark_fetus(const pt_spec *s, int h, int t, int *fetal)
{
    for (int i = 0; i < s->nbody; i++) fetal[i] = i == h || i == t;
    for (int grew = 1; grew;) {
        grew = 0;
        for (int k = 0; k < s->nbushing; k++) {
            int p = body_index(s, s->bushing[k].parent), c = body_index(s, s->bushing[k].child);
            if (p < 0 || c < 0 || fetal[p] == fetal[c]) continue;
            int other = fetal[p] ? c : p;
            if (!s->body[other].fixed) fetal[other] = 1, grew = 1;
        }
    }
}

void spec_place_fetus(const pt_spec *s, spec_body *out)
{
    memcpy(out, s->body, sizeof(spec_body) * (size_t)s->nbody);
    if (!s->has_labour || s->labour.position < 0) return;
    const spec_labour *l = &s->labour;
    int h = body_index(s, l->head), t = body_index(s, l->trunk);
    pt_quat r = fetal_rotation(l);
    pt_vec3 pivot = ptu_v3_load(s->body[h].pos);
    int fetal[PT_SPEC_MAX_BODY];
    mark_fetus(s, h, t, fetal);
    for (int k = 0; k < s->nbody; k++) {
        if (!fetal[k]) continue;
        spec_body *b = &out[k];
        pt_vec3 rel = ptu_v3_sub(ptu_v3_load(b->pos), pivot);
        ptu_v3_store(b->pos, ptu_v3_add(ptu_v3_load(l->head_position), ptu_q_rotate(r, rel)));
        ptu_q_store(b->quat, ptu_q_mul(r, ptu_q_load(b->quat)));
        ptu_v3_store(b->vel, ptu_q_rotate(r, ptu_v3_load(b->vel)));
        ptu_v3_store(b->angvel, ptu_q_rotate(r, ptu_v3_load(b->angvel)));
    }
}
