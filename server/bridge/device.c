#include "device.h"

#include <stdio.h>
#include <string.h>

static const ptb_device_ops *const table[] = {&ptb_device_openhaptics, &ptb_device_sim, &ptb_device_replay};

const ptb_device_ops *ptb_device_find(const char *name)
{
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (strcmp(table[i]->name, name) == 0) return table[i];
    return NULL;
}

int ptb_device_open_spec(ptb_device *d, const char *spec, char *err, size_t errsz)
{
    char name[32];
    const char *colon = strchr(spec, ':');
    size_t n = colon ? (size_t)(colon - spec) : strlen(spec);
    if (n == 0 || n >= sizeof name) {
        snprintf(err, errsz, "device \"%s\": expected backend[:argument] (openhaptics, sim, replay)", spec);
        return -1;
    }
    memcpy(name, spec, n);
    name[n] = 0;
    const ptb_device_ops *ops = ptb_device_find(name);
    if (!ops) {
        snprintf(err, errsz, "device \"%s\": unknown backend \"%s\" (openhaptics, sim, replay)", spec, name);
        return -1;
    }
    d->ops = ops;
    d->impl = NULL;
    return ops->open(d, colon ? colon + 1 : "", err, errsz);
}
