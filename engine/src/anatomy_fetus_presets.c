/* Fetal head and trunk presets from assets/anatomy/fetus-presets.json: each preset overrides the
 * term defaults with the fields it lists (cm and kg in the file, SI here). */
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "partus/anatomy.h"
#include "fail.h"
#include "partus/error.h"

typedef struct { const char *key; double *dst; double scale; } num_field;

/* The preset object kind.name of the file, or NULL with a message. */
static json_t *preset(json_t *root, const char *path, const char *kind, const char *name, char *err, size_t errsz)
{
    json_t *p = json_object_get(json_object_get(root, kind), name);
    if (!json_is_object(p)) ptu_fail(err, errsz, PT_ENOENT, "%s: no preset %s.%s", path, kind, name);
    return json_is_object(p) ? p : NULL;
}

static int read_fields(json_t *p, const char *path, const char *what, const num_field *f, int n, char *err, size_t errsz)
{
    const char *key;
    json_t *v;
    json_object_foreach(p, key, v) {
        int known = !strcmp(key, "variant");
        for (int i = 0; i < n && !known; i++) {
            if (strcmp(key, f[i].key)) continue;
            known = 1;
            if (!json_is_number(v) || !isfinite(json_number_value(v)))
                return ptu_fail(err, errsz, PT_EINVAL, "%s: %s.%s is not a number", path, what, key);
            *f[i].dst = json_number_value(v) * f[i].scale;
        }
        if (!known) return ptu_fail(err, errsz, PT_EINVAL, "%s: %s has an unknown field \"%s\"", path, what, key);
    }
    return 0;
}

int pt_head_params_load(const char *path, const char *name, pt_head_params *out, char *err, size_t errsz)
{
    json_error_t je;
    json_t *root = json_load_file(path, 0, &je);
    if (!root) return ptu_fail(err, errsz, PT_EINVAL, "%s:%d: %s", path, je.line, je.text);
    pt_head_params p;
    pt_head_params_default(&p);
    const num_field f[] = {{"bpd_cm", &p.bpd_m, 0.01}, {"of_cm", &p.of_m, 0.01}, {"sob_cm", &p.sob_m, 0.01},
                           {"mv_cm", &p.mv_m, 0.01}, {"mass_kg", &p.mass_kg, 1}, {"fm_posterior_cm", &p.fm_posterior_m, 0.01}};
    json_t *pr = preset(root, path, "head", name, err, errsz);
    int rc = pr ? read_fields(pr, path, name, f, 6, err, errsz) : PT_ENOENT;
    json_decref(root);
    if (!rc) *out = p;
    return rc;
}

int pt_trunk_params_load(const char *path, const char *name, pt_trunk_params *out, char *err, size_t errsz)
{
    json_error_t je;
    json_t *root = json_load_file(path, 0, &je);
    if (!root) return ptu_fail(err, errsz, PT_EINVAL, "%s:%d: %s", path, je.line, je.text);
    pt_trunk_params p;
    pt_trunk_params_default(&p);
    const num_field f[] = {{"bisacromial_cm", &p.bisacromial_m, 0.01}, {"chest_depth_cm", &p.chest_depth_m, 0.01},
                           {"length_cm", &p.length_m, 0.01}, {"shoulder_drop_cm", &p.shoulder_drop_m, 0.01},
                           {"mass_kg", &p.mass_kg, 1}};
    json_t *pr = preset(root, path, "trunk", name, err, errsz);
    int rc = pr ? read_fields(pr, path, name, f, 5, err, errsz) : PT_ENOENT;
    if (!rc) {
        json_t *v = json_object_get(pr, "variant");
        const char *s = json_string_value(v);
        if (v && !(s && (!strcmp(s, "whole") || !strcmp(s, "half"))))
            rc = ptu_fail(err, errsz, PT_EINVAL, "%s: %s.variant must be \"whole\" or \"half\"", path, name);
        else if (s) p.variant = !strcmp(s, "half") ? PTT_TRUNK_HALF : PTT_TRUNK_WHOLE;
    }
    json_decref(root);
    if (!rc) *out = p;
    return rc;
}
