/* partusd's end of the haptic bridge: the haptic link (server/bridge/link_server.h) and, on the
 * sim thread of the session the devices act on, a virtual coupling from each device's proxy to a
 * grasp point on a body (server/bridge/coupling.h). The servo renders the coupling from its
 * linearisation, sent back at the model rate; each step the body gets the reaction to the force
 * the servo last rendered (reported in the device's state). When the session starts
 * stepping again after a pause (or for the first time) the bridge's latched servos are re-armed:
 * starting the simulation is the instructor's go-ahead. */
#ifndef PARTUSD_HAPTIC_H
#define PARTUSD_HAPTIC_H

#include <stddef.h>

#include "session.h"

/* Opens the link when the configuration names a haptic socket; 0 (also when there is none) or
 * -1 with a message. Call once, before the sessions step. */
int pd_haptic_start(char *err, size_t errsz);

/* Closes the link; after the sessions have stopped. */
void pd_haptic_stop(void);

/* On the sim thread, before each pt_step of session s. Never waits. */
void pd_haptic_step(pd_session *s);

#endif
