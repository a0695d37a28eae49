/* pt_data: the integration state of one running scene, the inputs queued for it, quantities
 * derived from them, and one preallocated scratch arena. Everything that is not integration
 * state or input can be recomputed from them. */
#ifndef PARTUS_DATA_H
#define PARTUS_DATA_H

#include <stddef.h>
#include <stdint.h>
#include "partus/model.h"

#define PT_MAX_APPLIED 16   /* forces queued with pt_apply_force at once */

typedef struct pt_data {
    /* ---- integration state and inputs (snapshot, hash; see engine/src/state_fields.h) ---- */
    double time;            /* s */
    int64_t nstep;
    double *body_pos;       /* nbody x 3, centre of mass, m */
    double *body_quat;      /* nbody x 4, x y z w */
    double *body_vel;       /* nbody x 3, m/s */
    double *body_angvel;    /* nbody x 3, rad/s, world frame */
    double *param;          /* nparam, runtime parameters (pt_param_*) */
    int32_t *applied_body;  /* PT_MAX_APPLIED, -1 = empty slot */
    double *applied_point;  /* PT_MAX_APPLIED x 3, world, m */
    double *applied_force;  /* PT_MAX_APPLIED x 3, world, N */
    double *applied_left;   /* PT_MAX_APPLIED, s remaining */
    int64_t warnings;       /* numerical trouble seen (rolled-back steps) */
    int64_t crush_refused;  /* 1 + the step last refused for crushing a tissue, 0 for none */
    double *event_time;     /* PT_NEVENT (partus/labour.h): s, -1 = not yet */
    double *labour_track;   /* history the event detector keeps (labour_track.h) */
    double *contact_state;  /* contact manifolds and friction springs (engine/src/contact_step.c);
                               read them with pt_contact_get (partus/contact.h) */
    double *tissue_u;       /* tissue nodes x 3, displacement from the reference mesh, m
                               (every tissue's nodes in turn; partus/tissue.h) */
    double *tissue_u_prev;  /* the same one TLED substep earlier */
    double *tissue_clock;   /* per tissue: substep (s), time (s), substeps, rollbacks */
    double *tissue_contact; /* per tissue and body it touches: its mean force and torque over the
                               last step, the nodal mass in contact and its centroid */

    /* ---- derived by the last pt_step ---- */
    double *body_force;     /* nbody x 3, total force of the last step, N */
    double *body_torque;    /* nbody x 3, total torque about the centre of mass, N m */
    double *bushing_angle;  /* nbushing x 3, rad: [bend (+flexion), twist, lateral] */
    double *bushing_torque; /* nbushing x 3, N m on the child, in [bend, twist, lateral] axes */
    double *bushing_force;  /* nbushing x 3, N on the child, parent anchor axes */
    double *bushing_stretch;/* nbushing x 3, m, child anchor offset from rest, parent anchor axes */
    double *labour_out;     /* 4: leading y (m), station (cm), rotation (deg), expulsion force (N) */
    double *contact_force;  /* contact forces of the last step (pt_contact_get) */
    double *tissue_f_ext;   /* tissue nodes x 3, N: external nodal forces (zero) */
    double *tissue_p_node;  /* tissue nodes, Pa: nodal pressures of average nodal pressure elements */
    double *tissue_fe;      /* tissue elements x 12: element nodal forces (work space) */

    /* ---- storage ---- */
    void *storage;          /* the one allocation behind every array above (owned) */

    /* ---- scratch ---- */
    unsigned char *arena;
    size_t arena_size;
    size_t arena_top;
} pt_data;

/* Allocates data for m and resets it. NULL when out of memory. */
pt_data *pt_data_create(const pt_model *m);

void pt_data_free(pt_data *d);

/* Back to the initial state of the scenario (parameters to their defaults, queue empty). */
void pt_reset(const pt_model *m, pt_data *d);

#endif
