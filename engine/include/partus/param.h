/* Runtime parameters: values a running scene may change between steps (stiffness, damping,
 * loads). Each has a path, a unit, a range and a short description; values live in
 * pt_data.param so that snapshots carry them. */
#ifndef PARTUS_PARAM_H
#define PARTUS_PARAM_H

#include <stddef.h>
#include "partus/model.h"
#include "partus/data.h"

struct pt_param_info {
    char path[64];      /* e.g. "neck.k_flexion_nm_per_deg" */
    char unit[16];      /* unit of the value as set and read through this API */
    double min, max;    /* allowed range, in that unit */
    double scale;       /* SI value = value * scale (e.g. deg -> rad) */
    int slot;           /* index of the SI value in pt_data.param */
    char doc[96];
};

int pt_param_count(const pt_model *m);

/* Index of the parameter with this path, or -1. */
int pt_param_find(const pt_model *m, const char *path);

/* Description of parameter i (0 <= i < nparam), or NULL. */
const pt_param_info *pt_param_info_at(const pt_model *m, int i);

/* Sets a parameter in its own unit. Returns 0, PT_ENOENT (unknown path) or PT_ERANGE
 * (outside [min, max] or not finite); on error d is unchanged and err says why. */
int pt_param_set(const pt_model *m, pt_data *d, const char *path, double value,
                 char *err, size_t errsz);

/* Value of parameter i in its own unit. */
double pt_param_get(const pt_model *m, const pt_data *d, int i);

#endif
