/* The contact stage of pt_step: rigid contacts between the colliding bodies and the meshes. */
#ifndef PARTUS_CONTACT_STEP_H
#define PARTUS_CONTACT_STEP_H

#include "rigid_system.h"

/* Detects contacts at the current state, advances their manifolds and friction springs, and adds
 * the contact wrenches and their stiffness and damping to the rigid-body system. Takes its scratch
 * from the data's arena; allocates nothing. */
void contact_apply(rigid_system *s);

#endif
