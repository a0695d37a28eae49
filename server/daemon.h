/* The daemon's shared state. Sessions and connections are created and destroyed by the network
 * thread only; sim threads read the configuration and the context pointer, nothing else. */
#ifndef PARTUSD_DAEMON_H
#define PARTUSD_DAEMON_H

#include "config.h"
#include "session.h"

#include <libwebsockets.h>

#define PD_MAX_SESSIONS 1024

typedef struct pd_conn pd_conn;

typedef struct {
    pd_config cfg;
    struct lws_context *ctx;
    pd_session *sessions[PD_MAX_SESSIONS];
    int nsessions;
    unsigned next_session_id;
    pd_conn *conns;           /* every open partus.v1 connection */
    uint64_t next_conn_id;
    int nconns;
    double started;           /* monotonic s */
} pd_daemon;

extern pd_daemon pd;

double pd_now(void); /* monotonic seconds */

pd_session *pd_find_session(unsigned id);
/* Adds a new session loading `scenario` (a file name in scenario_dir). NULL with err. */
pd_session *pd_add_session(const char *scenario, unsigned id, char *err, size_t errsz);
/* Stops, removes and frees a session, telling its viewers. */
void pd_remove_session(pd_session *s);

/* Network thread: drains every session's outputs and fans out new frames (ws.c). */
void pd_service_sessions(void);

#endif
