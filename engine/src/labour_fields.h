/* Runtime parameters of a labour scene (expulsion force and event detection), shared by the
 * scenario reader ("labour" section) and the parameter table ("expulsion.*", "labour.*"). */
#ifndef PARTUS_LABOUR_FIELDS_H
#define PARTUS_LABOUR_FIELDS_H

enum ptt_labour_param {
    PT_LP_BASE,             /* N, force between contractions */
    PT_LP_PEAK_START,       /* N, contraction peak at t = 0 */
    PT_LP_PEAK_MAX,         /* N, the peak rises to this */
    PT_LP_RAMP,             /* s, time for the peak to rise from start to max */
    PT_LP_PERIOD,           /* s, one contraction cycle */
    PT_LP_DUTY,             /* fraction of the cycle the contraction lasts */
    PT_LP_AFTER_HEAD,       /* factor applied once the head is born */
    PT_LP_OVERRIDE,         /* N, a manual force replacing the profile; < 0 = off */
    PT_LP_STALL,            /* s without descent before an arrest is declared */
    PT_LP_FETAL_FROM,       /* cm, station where the push starts to turn to the fetal axis */
    PT_LP_FETAL_TO,         /* cm, station from which it runs along the fetal axis */
    PT_LABOUR_NPARAM
};

typedef struct {
    const char *section;    /* "expulsion" or "labour" */
    const char *key;
    int param;
    const char *unit;
    double min, max, def;
    const char *doc;
} labour_field;

extern const labour_field pt_labour_fields[PT_LABOUR_NPARAM];

#endif
