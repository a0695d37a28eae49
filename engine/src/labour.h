/* The labour stage of pt_step: the expulsion force on the trunk, and after integration the
 * metrics and cardinal-movement events. */
#ifndef PARTUS_LABOUR_PRIVATE_H
#define PARTUS_LABOUR_PRIVATE_H

#include "rigid_system.h"
#include "partus/labour.h"

/* Adds the expulsion force of the current time to the system. */
void labour_apply(rigid_system *s);

/* Updates metrics, history and events from the state just integrated. */
void labour_update(const pt_model *m, pt_data *d);

/* Expulsion force magnitude (N) at the data's time. */
double labour_expulsion(const pt_model *m, const pt_data *d);

#endif
