/* Quantities a scene reports each frame, in the pelvis frame (DESIGN.md 3, Metrics). */
#ifndef PARTUS_METRICS_H
#define PARTUS_METRICS_H

#include "partus/model.h"
#include "partus/data.h"

typedef struct {
    double time;             /* s */
    double neck_flexion;     /* rad, + flexion, - extension (head relative to trunk) */
    double neck_axial;       /* rad, axial rotation */
    double neck_lateral;     /* rad, lateral bending */
    double neck_torque[3];   /* N m on the head: [bend, twist, lateral] */
    double neck_force[3];    /* N on the head, trunk anchor axes */
    double neck_stretch;     /* m, change of neck length from rest */
    double kinetic_energy;   /* J, all bodies */
} pt_metrics_t;

/* Pose of body b's frame (its origin, not its centre of mass) in the pelvis frame. */
void pt_body_pose(const pt_model *m, const pt_data *d, int b, double pos[3], double quat[4]);

/* Fills out from the state and the quantities derived by the last step. */
void pt_metrics(const pt_model *m, const pt_data *d, pt_metrics_t *out);

#endif
