#include "partus/param.h"
#include "partus/error.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int pt_param_count(const pt_model *m) { return m->nparam; }

int pt_param_find(const pt_model *m, const char *path)
{
    for (int i = 0; i < m->nparam; i++)
        if (strcmp(m->param_info[i].path, path) == 0) return i;
    return -1;
}

const pt_param_info *pt_param_info_at(const pt_model *m, int i)
{
    return i >= 0 && i < m->nparam ? &m->param_info[i] : NULL;
}

int pt_param_set(const pt_model *m, pt_data *d, const char *path, double value, char *err, size_t errsz)
{
    int i = pt_param_find(m, path);
    if (i < 0) {
        if (err && errsz) snprintf(err, errsz, "'%s' is not a parameter of this scenario", path);
        return PT_ENOENT;
    }
    const pt_param_info *p = &m->param_info[i];
    if (!isfinite(value) || value < p->min || value > p->max) {
        if (err && errsz)
            snprintf(err, errsz, "%s: %g%s%s is outside the allowed range %g to %g%s%s", path, value,
                     p->unit[0] ? " " : "", p->unit, p->min, p->max, p->unit[0] ? " " : "", p->unit);
        return PT_ERANGE;
    }
    d->param[p->slot] = value * p->scale;
    return PT_OK;
}

double pt_param_get(const pt_model *m, const pt_data *d, int i)
{
    const pt_param_info *p = &m->param_info[i];
    return d->param[p->slot] / p->scale;
}
