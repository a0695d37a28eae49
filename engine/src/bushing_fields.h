/* The named fields of a bushing element, shared by the scenario reader (neck presets and
 * overrides) and the runtime parameter table. */
#ifndef PARTUS_BUSHING_FIELDS_H
#define PARTUS_BUSHING_FIELDS_H

typedef struct {
    const char *key;    /* JSON field / parameter suffix, unit in the name */
    int param;          /* enum ptt_bushing_param */
    double scale;       /* SI value = value * scale */
    const char *unit;
    double min, max;    /* in unit */
    int runtime;        /* 1: offered as a runtime parameter (one unit per quantity) */
    const char *doc;
} bushing_field;

extern const bushing_field pt_bushing_fields[];
extern const int pt_bushing_nfields;

#endif
