/* Helpers for tests that build scenes from JSON text. Tests run from the repository root,
 * so neck presets resolve against assets/data. */
#ifndef PARTUS_TEST_SCENE_H
#define PARTUS_TEST_SCENE_H

#include "check.h"
#include "partus/partus.h"

#include <stdio.h>
#include <string.h>

/* Compiles a scenario from JSON text; a failure is recorded with the loader's message. */
static inline pt_model *scene_compile(const char *json)
{
    char err[4096];
    pt_spec *s = pt_spec_parse(json, strlen(json), err, sizeof err);
    pt_model *m = s ? pt_compile(s, err, sizeof err) : NULL;
    pt_spec_free(s);
    CHECK_MSG(m != NULL, "scenario did not compile: %s", err);
    return m;
}

/* Loads and compiles a scenario file (paths relative to the repository root). */
static inline pt_model *scene_file(const char *path)
{
    char err[4096];
    pt_spec *s = pt_spec_load(path, err, sizeof err);
    pt_model *m = s ? pt_compile(s, err, sizeof err) : NULL;
    pt_spec_free(s);
    CHECK_MSG(m != NULL, "%s: %s", path, err);
    return m;
}

/* The text of a scenario file (paths relative to the repository root), in a buffer of the
 * caller's file that the next call overwrites; NULL, with a failure recorded, when unreadable. */
static inline char *scene_text(const char *path)
{
    static char buf[1 << 16];
    FILE *f = fopen(path, "rb");
    CHECK_MSG(f != NULL, "cannot open %s", path);
    if (!f) return NULL;
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    return buf;
}

static inline void scene_run(const pt_model *m, pt_data *d, double seconds)
{
    long n = (long)(seconds / m->dt + 0.5);
    for (long i = 0; i < n; i++) pt_step(m, d);
}

#endif
