/* Scenario specification: what a scenario JSON file says, validated field by field.
 * Every error names the JSON path, the unit and the allowed range; the loader collects all
 * errors of a file, not only the first. */
#ifndef PARTUS_SPEC_H
#define PARTUS_SPEC_H

#include <stddef.h>

typedef struct pt_spec pt_spec;

/* Loads and validates a scenario file. Relative data references (neck presets) resolve
 * against the file's directory and PARTUS_DATA_DIR. Returns NULL on error, with every
 * problem on its own line in err. */
pt_spec *pt_spec_load(const char *path, char *err, size_t errsz);

/* Same for JSON text in memory; data references resolve against PARTUS_DATA_DIR or
 * "assets/data". */
pt_spec *pt_spec_parse(const char *json, size_t len, char *err, size_t errsz);

void pt_spec_free(pt_spec *spec);

/* The scenario's declared run length in seconds (0 when the file gives none). */
double pt_spec_duration(const pt_spec *spec);

#endif
