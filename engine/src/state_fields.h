/* The one field table of pt_data (after MuJoCo's mjxmacro.h). It drives allocation, reset,
 * hashing, snapshots and the layout hash, so a field added here is carried everywhere.
 * X(type, name, count) with count an expression in the model m. */
#ifndef PARTUS_STATE_FIELDS_H
#define PARTUS_STATE_FIELDS_H

#include "partus/data.h"
#include "labour_track.h"
#include "contact_model.h"
#include "tissue_model.h"

/* integration state and inputs: hashed, snapshotted, rolled back */
#define PT_STATE_SCALARS(X) \
    X(double, time, 1)      \
    X(int64_t, nstep, 1)    \
    X(int64_t, warnings, 1)         \
    X(int64_t, crush_refused, 1)

#define PT_STATE_ARRAYS(X)                          \
    X(double, body_pos, 3 * m->nbody)               \
    X(double, body_quat, 4 * m->nbody)              \
    X(double, body_vel, 3 * m->nbody)               \
    X(double, body_angvel, 3 * m->nbody)            \
    X(double, param, m->nslot)                      \
    X(int32_t, applied_body, PT_MAX_APPLIED)        \
    X(double, applied_point, 3 * PT_MAX_APPLIED)    \
    X(double, applied_force, 3 * PT_MAX_APPLIED)    \
    X(double, applied_left, PT_MAX_APPLIED)         \
    X(double, event_time, PT_LABOUR_NEVENT)         \
    X(double, labour_track, PT_LABOUR_NTRACK)       \
    X(double, contact_state, contact_state_len(m))    \
    X(double, tissue_u, 3 * tissue_node_len(m))       \
    X(double, tissue_u_prev, 3 * tissue_node_len(m))  \
    X(double, tissue_clock, tissue_clock_len(m))      \
    X(double, tissue_contact, tissue_contact_len(m))

/* derived by pt_step: recomputable, not part of the state */
#define PT_DERIVED_ARRAYS(X)                        \
    X(double, body_force, 3 * m->nbody)             \
    X(double, body_torque, 3 * m->nbody)            \
    X(double, bushing_angle, 3 * m->nbushing)       \
    X(double, bushing_torque, 3 * m->nbushing)      \
    X(double, bushing_force, 3 * m->nbushing)       \
    X(double, bushing_stretch, 3 * m->nbushing)     \
    X(double, labour_out, 4)                        \
    X(double, contact_force, contact_force_len(m))         \
    X(double, tissue_f_ext, 3 * tissue_node_len(m))        \
    X(double, tissue_p_node, tissue_node_len(m))          \
    X(double, tissue_fe, 12 * tissue_elem_len(m))

/* Bytes of the state (scalars and arrays) of models like m. */
size_t pt_state_bytes(const pt_model *m);

/* Copies the state of d to buf (pt_state_bytes long), and back. */
void pt_state_save(const pt_model *m, const pt_data *d, unsigned char *buf);
void pt_state_load(const pt_model *m, pt_data *d, const unsigned char *buf);

#endif
