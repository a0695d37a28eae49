/* Field readers for scenario JSON: each reads one field, checks type and range, and on a
 * problem appends a line naming the JSON path, the unit and the allowed range to the error
 * list, so that a file's errors are reported all at once. */
#ifndef PARTUS_SPEC_READ_H
#define PARTUS_SPEC_READ_H

#include <jansson.h>
#include <stddef.h>

typedef struct {
    char *buf;      /* caller's buffer, may be NULL */
    size_t size;
    size_t len;
    int count;
} spec_errors;

void spec_errorf(spec_errors *e, const char *path, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* path + "." + key (or path + "[i]") into out, truncated to outsz. */
void spec_path_key(char *out, size_t outsz, const char *path, const char *key);
void spec_path_index(char *out, size_t outsz, const char *path, int index);

/* Each reader: if the key is absent, *out = def and it returns 0 unless required (then an
 * error). Returns 1 when a value was read, 0 when defaulted, -1 on error. */
int spec_number(json_t *obj, const char *key, const char *path, const char *unit, double min,
                double max, double def, int required, double *out, spec_errors *e);
int spec_vec3(json_t *obj, const char *key, const char *path, const char *unit, double min,
              double max, const double def[3], int required, double out[3], spec_errors *e);
int spec_bool(json_t *obj, const char *key, const char *path, int def, int *out, spec_errors *e);
int spec_string(json_t *obj, const char *key, const char *path, const char *def, int required,
                char *out, size_t outsz, spec_errors *e);
/* A string that must be one of the NULL-terminated names: its index, names[def] when absent;
 * otherwise "'x' is not <what>; use <choices>" and def. */
int spec_choice(json_t *obj, const char *key, const char *path, const char *const *names, int def, const char *what,
                const char *choices, spec_errors *e);

/* Reports every key of obj not in the NULL-terminated list known (a typo would otherwise
 * silently fall back to a default). */
void spec_unknown_keys(json_t *obj, const char *path, const char *const *known, spec_errors *e);

/* Reports an error unless obj is a JSON object; returns 1 when it is. */
int spec_expect_object(json_t *obj, const char *path, spec_errors *e);

#endif
