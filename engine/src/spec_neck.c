/* The scenario's neck section: a neck model chosen by name, its parameters from a preset in
 * the data directory (assets/data/neck-presets.json), then the scenario's own overrides. */
#include "spec_internal.h"
#include "bushing_fields.h"
#include "partus/stiffness.h"

#include <stdio.h>
#include <string.h>

static const struct { const char *name; int model; } neck_names[] = {
    {"NM01", PT_NECK_NM01}, {"NM02", PT_NECK_NM02}, {"NM03", PT_NECK_NM03}, {"NM04", PT_NECK_NM04},
};

/* Keys a preset or a scenario neck section may hold besides the bushing fields. */
static const char *const neck_keys[] = {
    "model", "preset", "parent", "child", "parent_anchor_m", "child_anchor_m", "length_m",
    "translation", "lower", "middle_mass_kg", "middle_radius_m",
    /* only in presets: provenance and derived values */
    "source", "unit_note", "limit_note", "mass_note", "segments_group", "lower_segments_group", NULL};

static int is_neck_key(const char *key)
{
    for (const char *const *k = neck_keys; *k; k++)
        if (strcmp(*k, key) == 0) return 1;
    for (int i = 0; i < pt_bushing_nfields; i++)
        if (strcmp(pt_bushing_fields[i].key, key) == 0) return 1;
    return 0;
}

static void unknown_neck_keys(json_t *o, const char *path, int allow_sections, spec_errors *e)
{
    const char *key;
    json_t *v;
    json_object_foreach(o, key, v) {
        if (is_neck_key(key) && (allow_sections || strcmp(key, "lower") != 0)) continue;
        char p[256];
        spec_path_key(p, sizeof p, path, key);
        spec_errorf(e, p, "unknown field");
    }
}

/* Bushing fields present in o overwrite p[]. */
void spec_read_bushing_fields(json_t *o, const char *path, double *p, spec_errors *e)
{
    for (int i = 0; i < pt_bushing_nfields; i++) {
        const bushing_field *f = &pt_bushing_fields[i];
        double v;
        if (spec_number(o, f->key, path, f->unit, f->min, f->max, 0, 0, &v, e) == 1)
            p[f->param] = v * f->scale;
    }
}

void spec_bushing_defaults(double *p)
{
    memset(p, 0, sizeof(double) * PT_BUSHING_NPARAM);
    p[PT_BP_LIMIT_FACTOR] = 1000.0; /* thesis 3.3.5 */
}

/* Combined stiffness of a group of cervical segments (springs in series). */
static void segments_group(json_t *segdata, const char *group, const char *path, double *p,
                           spec_errors *e)
{
    json_t *g = json_object_get(json_object_get(segdata, "groups"), group);
    json_t *segs = json_object_get(segdata, "segments");
    json_t *names = json_object_get(g, "segments");
    if (!json_is_array(names) || !json_is_object(segs)) {
        spec_errorf(e, path, "segment group '%s' is not in cervical-segments.json", group);
        return;
    }
    static const struct { const char *col; int param; double scale; } cols[] = {
        {"flexion", PT_BP_K_FLEXION, 180.0 / PT_PI}, {"extension", PT_BP_K_EXTENSION, 180.0 / PT_PI},
        {"lateral_bending", PT_BP_K_LATERAL, 180.0 / PT_PI}, {"axial_rotation", PT_BP_K_AXIAL, 180.0 / PT_PI},
        {"compression", PT_BP_K_COMPRESSION, 1.0}, {"tension", PT_BP_K_TENSION, 1.0},
    };
    for (size_t c = 0; c < sizeof cols / sizeof cols[0]; c++) {
        double k[16];
        int n = 0;
        size_t i;
        json_t *name;
        json_array_foreach(names, i, name) {
            json_t *v = json_object_get(json_object_get(segs, json_string_value(name)), cols[c].col);
            if (!json_is_number(v) || n == 16) {
                spec_errorf(e, path, "segment '%s' has no %s value", json_string_value(name), cols[c].col);
                return;
            }
            k[n++] = json_number_value(v);
        }
        p[cols[c].param] = ptu_series_stiffness(k, n) * cols[c].scale;
    }
    /* the tables give no shear stiffness; the preset notes say compression stands in */
    p[PT_BP_K_SHEAR] = p[PT_BP_K_COMPRESSION];
}

static json_t *load_data_file(const char *dir, const char *file, const char *path, spec_errors *e)
{
    char fn[768];
    snprintf(fn, sizeof fn, "%s/%s", dir, file);
    json_error_t je;
    json_t *j = json_load_file(fn, 0, &je);
    if (!j) spec_errorf(e, path, "cannot read %s: %s (set PARTUS_DATA_DIR to the assets/data directory)", fn, je.text);
    return j;
}

static void read_model_name(json_t *o, const char *path, int *model, spec_errors *e)
{
    char name[16];
    if (spec_string(o, "model", path, "", 0, name, sizeof name, e) <= 0) return;
    int found = 0;
    for (size_t i = 0; i < sizeof neck_names / sizeof neck_names[0]; i++)
        if (strcmp(name, neck_names[i].name) == 0) { found = neck_names[i].model; break; }
    char p[256];
    spec_path_key(p, sizeof p, path, "model");
    if (!found) spec_errorf(e, p, "'%s' is not a neck model; use NM01, NM02, NM03 or NM04", name);
    else if (*model && *model != found) spec_errorf(e, p, "'%s' differs from the preset's model", name);
    else *model = found;
}

/* Structural fields (anchors, length, translation mode, middle body) of o into n. */
static void read_structure(json_t *o, const char *path, spec_neck *n, spec_errors *e)
{
    spec_string(o, "parent", path, n->parent, 0, n->parent, sizeof n->parent, e);
    spec_string(o, "child", path, n->child, 0, n->child, sizeof n->child, e);
    spec_vec3(o, "parent_anchor_m", path, "m", -1, 1, n->parent_anchor, 0, n->parent_anchor, e);
    spec_vec3(o, "child_anchor_m", path, "m", -1, 1, n->child_anchor, 0, n->child_anchor, e);
    spec_number(o, "length_m", path, "m", 0, 0.2, n->length, 0, &n->length, e);
    spec_number(o, "middle_mass_kg", path, "kg", 1e-3, 10, n->middle_mass, 0, &n->middle_mass, e);
    spec_number(o, "middle_radius_m", path, "m", 1e-3, 0.1, n->middle_radius, 0, &n->middle_radius, e);
    char mode[16];
    if (spec_string(o, "translation", path, "", 0, mode, sizeof mode, e) == 1) {
        char p[256];
        spec_path_key(p, sizeof p, path, "translation");
        if (strcmp(mode, "distance") == 0) n->distance = 1;
        else if (strcmp(mode, "bushing") == 0) n->distance = 0;
        else spec_errorf(e, p, "'%s' is not a translation model; use distance or bushing", mode);
    }
}

static void apply_preset(const char *data_dir, const char *name, const char *path, spec_neck *n,
                         spec_errors *e)
{
    json_t *all = load_data_file(data_dir, "neck-presets.json", path, e);
    if (!all) return;
    json_t *pre = json_object_get(json_object_get(all, "presets"), name);
    char pp[256];
    spec_path_key(pp, sizeof pp, path, "preset");
    if (!json_is_object(pre)) {
        char known[512] = "";
        const char *key;
        json_t *v;
        json_object_foreach(json_object_get(all, "presets"), key, v) {
            size_t l = strlen(known);
            snprintf(known + l, sizeof known - l, "%s%s", l ? ", " : "", key);
        }
        spec_errorf(e, pp, "'%s' is not a neck preset; known: %s", name, known);
        json_decref(all);
        return;
    }
    char where[128];
    snprintf(where, sizeof where, "neck-presets.json:presets.%s", name);
    unknown_neck_keys(pre, where, 0, e);
    read_model_name(pre, where, &n->model, e);
    read_structure(pre, where, n, e);
    char group[32], lower[32];
    int has_group = spec_string(pre, "segments_group", where, "", 0, group, sizeof group, e) == 1;
    int has_lower = spec_string(pre, "lower_segments_group", where, "", 0, lower, sizeof lower, e) == 1;
    if (has_group || has_lower) {
        json_t *seg = load_data_file(data_dir, "cervical-segments.json", where, e);
        if (seg) {
            if (has_group) segments_group(seg, group, where, n->p, e);
            if (has_lower) segments_group(seg, lower, where, n->p_lower, e);
            json_decref(seg);
        }
    }
    spec_read_bushing_fields(pre, where, n->p, e);
    json_decref(all);
}

void spec_read_neck(json_t *o, const char *data_dir, pt_spec *spec, spec_errors *e)
{
    spec_neck *n = &spec->neck;
    memset(n, 0, sizeof *n);
    snprintf(n->parent, sizeof n->parent, "trunk");
    snprintf(n->child, sizeof n->child, "head");
    n->middle_mass = 0.05;
    n->middle_radius = 0.02;
    spec_bushing_defaults(n->p);
    spec_bushing_defaults(n->p_lower);
    if (!spec_expect_object(o, "neck", e)) return;
    unknown_neck_keys(o, "neck", 1, e);
    if (json_object_get(o, "source") || json_object_get(o, "segments_group"))
        spec_errorf(e, "neck", "source and segments_group belong in presets, not scenarios");
    if (spec_string(o, "preset", "neck", "", 0, n->preset, sizeof n->preset, e) == 1)
        apply_preset(data_dir, n->preset, "neck", n, e);
    read_model_name(o, "neck", &n->model, e);
    read_structure(o, "neck", n, e);
    spec_read_bushing_fields(o, "neck", n->p, e);
    json_t *lower = json_object_get(o, "lower");
    if (lower) {
        if (spec_expect_object(lower, "neck.lower", e)) {
            unknown_neck_keys(lower, "neck.lower", 0, e);
            spec_read_bushing_fields(lower, "neck.lower", n->p_lower, e);
        }
        if (n->model != PT_NECK_NM04) spec_errorf(e, "neck.lower", "only the two-pivot model NM04 has a lower bushing");
    }
    if (!n->model) spec_errorf(e, "neck.model", "missing; name a neck model (NM01..NM04) or a preset");
    if (n->model == PT_NECK_NM04 && n->distance)
        spec_errorf(e, "neck.translation", "NM04 uses bushings; 'distance' applies to NM01 and NM02");
    for (int which = 0; which < 2; which++) {
        const double *p = which ? n->p_lower : n->p;
        if (which && n->model != PT_NECK_NM04) break;
        static const int pairs[][2] = {{PT_BP_DEAD_FLEXION, PT_BP_MAX_FLEXION}, {PT_BP_DEAD_EXTENSION, PT_BP_MAX_EXTENSION},
                                       {PT_BP_DEAD_LATERAL, PT_BP_MAX_LATERAL}, {PT_BP_DEAD_AXIAL, PT_BP_MAX_AXIAL}};
        for (int i = 0; i < 4; i++)
            if (p[pairs[i][1]] > 0 && p[pairs[i][1]] <= p[pairs[i][0]])
                spec_errorf(e, which ? "neck.lower" : "neck",
                            "a range limit (max_*_deg %.4g) must exceed its dead zone (dead_*_deg %.4g)",
                            p[pairs[i][1]] / PT_DEG, p[pairs[i][0]] / PT_DEG);
    }
    int parent = -1, child = -1;
    for (int i = 0; i < spec->nbody; i++) {
        if (strcmp(spec->body[i].name, n->parent) == 0) parent = i;
        if (strcmp(spec->body[i].name, n->child) == 0) child = i;
    }
    if (parent < 0) spec_errorf(e, "neck.parent", "'%s' is not a body of this scenario", n->parent);
    if (child < 0) spec_errorf(e, "neck.child", "'%s' is not a body of this scenario", n->child);
    if (parent >= 0 && parent == child) spec_errorf(e, "neck.child", "the neck must join two different bodies");
}
