/* The scenario's "bushings" section: bushing elements between any two bodies (the sacrum and
 * coccyx on the pelvis, thesis Table 4.1; a trunk upright spring that lets go when the head is
 * born, 4.3.3). */
#include "spec_internal.h"
#include "bushing_fields.h"
#include "partus/labour.h"

#include <stdio.h>
#include <string.h>

static int is_known(const char *key)
{
    static const char *const keys[] = {"name", "parent", "child", "parent_anchor_m", "child_anchor_m", "length_m",
                                       "translation", "release_on", "source", NULL};
    for (const char *const *k = keys; *k; k++)
        if (strcmp(*k, key) == 0) return 1;
    for (int i = 0; i < pt_bushing_nfields; i++)
        if (strcmp(pt_bushing_fields[i].key, key) == 0) return 1;
    return 0;
}

static int has_body(const pt_spec *s, const char *name)
{
    for (int i = 0; i < s->nbody; i++)
        if (strcmp(s->body[i].name, name) == 0) return 1;
    return 0;
}

static void read_one(json_t *o, const char *path, pt_spec *s, spec_bushing *b, spec_errors *e)
{
    memset(b, 0, sizeof *b);
    b->release_event = -1;
    spec_bushing_defaults(b->p);
    if (!spec_expect_object(o, path, e)) return;
    const char *key;
    json_t *v;
    json_object_foreach(o, key, v) if (!is_known(key)) {
        char p[256];
        spec_path_key(p, sizeof p, path, key);
        spec_errorf(e, p, "unknown field");
    }
    char p[256];
    spec_string(o, "name", path, "", 1, b->name, sizeof b->name, e);
    spec_string(o, "parent", path, "", 1, b->parent, sizeof b->parent, e);
    spec_string(o, "child", path, "", 1, b->child, sizeof b->child, e);
    spec_path_key(p, sizeof p, path, "parent");
    if (b->parent[0] && !has_body(s, b->parent)) spec_errorf(e, p, "'%s' is not a body of this scenario", b->parent);
    spec_path_key(p, sizeof p, path, "child");
    if (b->child[0] && !has_body(s, b->child)) spec_errorf(e, p, "'%s' is not a body of this scenario", b->child);
    if (b->child[0] && strcmp(b->parent, b->child) == 0) spec_errorf(e, p, "a bushing joins two different bodies");
    static const double zero[3] = {0, 0, 0};
    spec_vec3(o, "parent_anchor_m", path, "m", -1, 1, zero, 0, b->parent_anchor, e);
    spec_vec3(o, "child_anchor_m", path, "m", -1, 1, zero, 0, b->child_anchor, e);
    spec_number(o, "length_m", path, "m", 0, 0.5, 0, 0, &b->length, e);
    char mode[16];
    if (spec_string(o, "translation", path, "bushing", 0, mode, sizeof mode, e) == 1) {
        spec_path_key(p, sizeof p, path, "translation");
        if (strcmp(mode, "distance") == 0) b->distance = 1;
        else if (strcmp(mode, "bushing") != 0) spec_errorf(e, p, "'%s' is not a translation model; use distance or bushing", mode);
    }
    char ev[32];
    if (spec_string(o, "release_on", path, "", 0, ev, sizeof ev, e) == 1) {
        for (int i = 0; i < PT_NEVENT; i++)
            if (strcmp(ev, pt_event_name(i)) == 0) b->release_event = i;
        spec_path_key(p, sizeof p, path, "release_on");
        if (b->release_event < 0) spec_errorf(e, p, "'%s' is not an event (e.g. \"head born\")", ev);
    }
    spec_read_bushing_fields(o, path, b->p, e);
}

void spec_read_bushings(json_t *list, pt_spec *s, spec_errors *e)
{
    if (!json_is_array(list) || json_array_size(list) > PT_SPEC_MAX_BUSHING) {
        spec_errorf(e, "bushings", "expected a list of at most %d bushings", PT_SPEC_MAX_BUSHING);
        return;
    }
    size_t i;
    json_t *o;
    json_array_foreach(list, i, o) {
        char p[64];
        spec_path_index(p, sizeof p, "bushings", (int)i);
        spec_bushing *b = &s->bushing[s->nbushing++];
        read_one(o, p, s, b, e);
        int taken = strcmp(b->name, "neck") == 0 || strncmp(b->name, "neck_", 5) == 0;
        for (int k = 0; k < s->nbushing - 1; k++) taken |= strcmp(s->bushing[k].name, b->name) == 0;
        if (taken) {
            char pn[80];
            spec_path_key(pn, sizeof pn, p, "name");
            spec_errorf(e, pn, "'%s' is taken; bushing names are unique and 'neck' names the neck's", b->name);
        }
    }
}
