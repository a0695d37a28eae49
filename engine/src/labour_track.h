/* The labour event detector's history, kept in pt_data.labour_track so that snapshots and
 * hashes carry it. */
#ifndef PARTUS_LABOUR_TRACK_H
#define PARTUS_LABOUR_TRACK_H

enum {
    TR_STARTED,         /* 1 once the first metrics were taken */
    TR_ROT,             /* deg, unwrapped rotation */
    TR_ROT_RAW,         /* deg, last raw rotation in (-180, 180] */
    TR_ROT0,            /* deg, rotation at the start */
    TR_LEAD0,           /* m, leading point at the start */
    TR_PROGRESS_T,      /* s, when the leading point last descended 2 mm */
    TR_PROGRESS_Y,      /* m, and where it was */
    TR_ROT_BORN,        /* deg, rotation when the head was born */
    TR_TRUNK_Y_BORN,    /* m, trunk centre y when the head was born */
    TR_TWIST_BORN,      /* deg, the neck's twist when the head was born */
    TR_ARREST,          /* enum ptt_arrest */
    PT_LABOUR_NTRACK
};

#define PT_LABOUR_NEVENT 10 /* = PT_NEVENT, checked in labour.c */

#endif
