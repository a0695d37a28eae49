/* Advancing a scene and feeding it inputs. */
#ifndef PARTUS_STEP_H
#define PARTUS_STEP_H

#include "partus/model.h"
#include "partus/data.h"

/* Advances d by one time step m->dt. Allocates nothing, does no I/O, takes no locks.
 * A step that produces a non-finite state is rolled back and counted in d->warnings. */
void pt_step(const pt_model *m, pt_data *d);

/* Queues a force (world frame, N) at a world point (m) on a body for duration_s seconds,
 * starting with the next step. Returns 0, PT_ENOENT for a bad body, PT_ERANGE for a
 * non-finite or negative input, PT_EFULL when PT_MAX_APPLIED forces are already queued. */
int pt_apply_force(const pt_model *m, pt_data *d, int body, const double point[3],
                   const double force[3], double duration_s);

#endif
