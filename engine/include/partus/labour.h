/* Labour: the expulsion force, the obstetric metrics (descent, station, rotation) and the
 * cardinal-movement events of a scene with a "labour" section (DESIGN.md 3, Metrics). */
#ifndef PARTUS_LABOUR_H
#define PARTUS_LABOUR_H

#include "partus/model.h"
#include "partus/data.h"

enum ptt_event {
    PT_EV_ENGAGEMENT = 0,   /* the biparietal plane (head centre) passes the inlet plane */
    PT_EV_DESCENT,          /* the leading point has descended 1 cm */
    PT_EV_FLEXION,          /* the head flexes 10 degrees on the trunk */
    PT_EV_INTERNAL_ROTATION,/* the occiput turns 45 degrees nearer OA, or to within 15 of it */
    PT_EV_EXTENSION,        /* after flexion, the head extends below station +2 */
    PT_EV_HEAD_BORN,        /* the whole head is past the outlet plane */
    PT_EV_RESTITUTION,      /* after internal rotation, the born head untwists 15 degrees on its neck */
    PT_EV_EXTERNAL_ROTATION,/* after internal rotation, the shoulders turn front-to-back, the head 15 degrees with them */
    PT_EV_EXPULSION,        /* after the head, the trunk is past the outlet plane: delivered */
    PT_EV_ARREST,           /* no descent for labour.stall_s; see pt_arrest_reason */
    PT_NEVENT
};

enum ptt_arrest {
    PT_ARREST_NONE = 0,
    PT_ARREST_DESCENT,          /* descent stopped, no more specific cause */
    PT_ARREST_TRANSVERSE,       /* occiput still transverse at or below the spines */
    PT_ARREST_PERSISTENT_OP,    /* occiput posterior */
    PT_ARREST_SHOULDER_DYSTOCIA,/* head born, trunk does not follow */
};

enum ptt_fetal_position {
    PT_POS_LOT = 0, PT_POS_LOA, PT_POS_OA, PT_POS_ROA, PT_POS_ROT, PT_POS_ROP, PT_POS_OP, PT_POS_LOP,
    PT_NPOSITION
};

/* "engagement", "descent", ... */
const char *pt_event_name(int event);
/* "transverse arrest", ... */
const char *pt_arrest_name(int reason);
/* "LOT", ...; and the occiput's angle in the transverse plane (deg, 0 = LOT, 90 = OA). */
const char *pt_position_name(int position);
double pt_position_angle_deg(int position);
/* Position nearest to a rotation angle (deg). */
int pt_position_nearest(double rotation_deg);

typedef struct {
    double leading_y;       /* m, pelvis frame y of the head's lowest point */
    double station_cm;      /* cm below the interspinous plane (negative above) */
    double rotation_deg;    /* occiput direction in the x-z plane, unwrapped: 0 LOT, 90 OA, 180 ROT, -90 OP */
    double expulsion_n;     /* N, force applied this step */
} pt_labour_metrics;

/* Metrics of the current state; zeros when the scene has no labour section. */
void pt_labour_metrics_of(const pt_model *m, const pt_data *d, pt_labour_metrics *out);

/* Time (s) the event happened, or -1. */
double pt_event_time(const pt_model *m, const pt_data *d, int event);
int pt_arrest_reason(const pt_model *m, const pt_data *d);

#endif
