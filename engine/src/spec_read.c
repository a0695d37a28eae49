#include "spec_read.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void spec_errorf(spec_errors *e, const char *path, const char *fmt, ...)
{
    e->count++;
    if (!e->buf || e->size == 0 || e->len + 1 >= e->size) return;
    int n = snprintf(e->buf + e->len, e->size - e->len, "%s%s: ", e->len ? "\n" : "", path);
    if (n < 0) return;
    e->len = e->len + (size_t)n < e->size ? e->len + (size_t)n : e->size - 1;
    va_list ap;
    va_start(ap, fmt);
    n = vsnprintf(e->buf + e->len, e->size - e->len, fmt, ap);
    va_end(ap);
    if (n < 0) return;
    e->len = e->len + (size_t)n < e->size ? e->len + (size_t)n : e->size - 1;
}

void spec_path_key(char *out, size_t outsz, const char *path, const char *key)
{
    snprintf(out, outsz, "%s%s%s", path, path[0] ? "." : "", key);
}

void spec_path_index(char *out, size_t outsz, const char *path, int index)
{
    snprintf(out, outsz, "%s[%d]", path, index);
}

static const char *json_kind(const json_t *v)
{
    switch (json_typeof(v)) {
    case JSON_OBJECT: return "an object";
    case JSON_ARRAY: return "an array";
    case JSON_STRING: return "a string";
    case JSON_INTEGER:
    case JSON_REAL: return "a number";
    case JSON_TRUE:
    case JSON_FALSE: return "a boolean";
    default: return "null";
    }
}

static int check_range(double v, const char *path, const char *unit, double min, double max,
                       spec_errors *e)
{
    if (!isfinite(v) || v < min || v > max) {
        spec_errorf(e, path, "%g%s%s is outside the allowed range %g to %g%s%s", v, unit[0] ? " " : "", unit, min, max,
                    unit[0] ? " " : "", unit);
        return -1;
    }
    return 0;
}

int spec_number(json_t *obj, const char *key, const char *path, const char *unit, double min,
                double max, double def, int required, double *out, spec_errors *e)
{
    char p[256];
    spec_path_key(p, sizeof p, path, key);
    json_t *v = obj ? json_object_get(obj, key) : NULL;
    *out = def;
    if (!v) {
        if (!required) return 0;
        spec_errorf(e, p, "missing; a number in %s from %g to %g is required", unit, min, max);
        return -1;
    }
    if (!json_is_number(v)) {
        spec_errorf(e, p, "is %s; expected a number in %s from %g to %g", json_kind(v), unit, min, max);
        return -1;
    }
    double x = json_number_value(v);
    if (check_range(x, p, unit, min, max, e) < 0) return -1;
    *out = x;
    return 1;
}

int spec_vec3(json_t *obj, const char *key, const char *path, const char *unit, double min,
              double max, const double def[3], int required, double out[3], spec_errors *e)
{
    char p[256];
    spec_path_key(p, sizeof p, path, key);
    json_t *v = obj ? json_object_get(obj, key) : NULL;
    for (int i = 0; i < 3; i++) out[i] = def ? def[i] : 0.0;
    if (!v) {
        if (!required) return 0;
        spec_errorf(e, p, "missing; three numbers [x, y, z] in %s are required", unit);
        return -1;
    }
    if (!json_is_array(v) || json_array_size(v) != 3) {
        spec_errorf(e, p, "is %s; expected three numbers [x, y, z] in %s", json_kind(v), unit);
        return -1;
    }
    int bad = 0;
    for (int i = 0; i < 3; i++) {
        json_t *c = json_array_get(v, (size_t)i);
        char pi[272];
        spec_path_index(pi, sizeof pi, p, i);
        if (!json_is_number(c)) {
            spec_errorf(e, pi, "is %s; expected a number in %s", json_kind(c), unit);
            bad = 1;
            continue;
        }
        if (check_range(json_number_value(c), pi, unit, min, max, e) < 0) bad = 1;
        else out[i] = json_number_value(c);
    }
    return bad ? -1 : 1;
}

int spec_bool(json_t *obj, const char *key, const char *path, int def, int *out, spec_errors *e)
{
    char p[256];
    spec_path_key(p, sizeof p, path, key);
    json_t *v = obj ? json_object_get(obj, key) : NULL;
    *out = def;
    if (!v) return 0;
    if (!json_is_boolean(v)) {
        spec_errorf(e, p, "is %s; expected true or false", json_kind(v));
        return -1;
    }
    *out = json_is_true(v);
    return 1;
}

int spec_string(json_t *obj, const char *key, const char *path, const char *def, int required,
                char *out, size_t outsz, spec_errors *e)
{
    char p[256];
    spec_path_key(p, sizeof p, path, key);
    json_t *v = obj ? json_object_get(obj, key) : NULL;
    if (out != def) snprintf(out, outsz, "%s", def ? def : "");
    if (!v) {
        if (!required) return 0;
        spec_errorf(e, p, "missing; a string is required");
        return -1;
    }
    if (!json_is_string(v)) {
        spec_errorf(e, p, "is %s; expected a string", json_kind(v));
        return -1;
    }
    if (json_string_length(v) >= outsz) {
        spec_errorf(e, p, "is %zu characters long; at most %zu are allowed", json_string_length(v), outsz - 1);
        return -1;
    }
    snprintf(out, outsz, "%s", json_string_value(v));
    return 1;
}

int spec_choice(json_t *obj, const char *key, const char *path, const char *const *names, int def, const char *what,
                const char *choices, spec_errors *e)
{
    char s[64];
    if (spec_string(obj, key, path, names[def], 0, s, sizeof s, e) < 0) return def;
    for (int i = 0; names[i]; i++)
        if (strcmp(s, names[i]) == 0) return i;
    char p[256];
    spec_path_key(p, sizeof p, path, key);
    spec_errorf(e, p, "'%s' is not %s; use %s", s, what, choices);
    return def;
}

void spec_unknown_keys(json_t *obj, const char *path, const char *const *known, spec_errors *e)
{
    const char *key;
    json_t *v;
    json_object_foreach(obj, key, v) {
        int found = 0;
        for (const char *const *k = known; *k; k++)
            if (strcmp(*k, key) == 0) { found = 1; break; }
        if (!found) {
            char p[256];
            spec_path_key(p, sizeof p, path, key);
            spec_errorf(e, p, "unknown field");
        }
    }
}

int spec_expect_object(json_t *obj, const char *path, spec_errors *e)
{
    if (json_is_object(obj)) return 1;
    spec_errorf(e, path[0] ? path : "(top level)", "is %s; expected an object", obj ? json_kind(obj) : "missing");
    return 0;
}
