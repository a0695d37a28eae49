/* The camera view an instructor shares with a session (set_view): checked, kept as the session's
 * latest view and pushed to its subscribers as a "view" event. Network thread only. */
#ifndef PARTUSD_VIEW_H
#define PARTUSD_VIEW_H

#include "session.h"

#include <jansson.h>

/* Checks set_view's arguments; when they are valid, stores the view in s->view, queues the event
 * for every subscriber and sets *result to the view. PTP_OK, or an error with err naming the
 * argument and nothing changed. */
ptp_err pd_view_set(pd_session *s, json_t *args, json_t **result, char *err, size_t errsz);

#endif
