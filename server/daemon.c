/* The daemon's session table and clock. */
#include "conn.h"
#include "record.h"

#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

pd_daemon pd;

double pd_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

pd_session *pd_find_session(unsigned id)
{
    for (int i = 0; i < pd.nsessions; i++)
        if (pd.sessions[i]->id == id) return pd.sessions[i];
    return NULL;
}

pd_session *pd_add_session(const char *scenario, unsigned id, char *err, size_t errsz)
{
    if (pd.nsessions >= pd.cfg.max_sessions || pd.nsessions >= PD_MAX_SESSIONS) {
        snprintf(err, errsz, "the server already runs %d sessions (limits.max_sessions)", pd.nsessions);
        return NULL;
    }
    if (!id) id = ++pd.next_session_id;
    else if (id > pd.next_session_id) pd.next_session_id = id;
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", pd.cfg.scenario_dir, scenario);
    pd_session *s = pd_session_new(id, scenario, path);
    if (!s) {
        snprintf(err, errsz, "out of memory");
        return NULL;
    }
    pd.sessions[pd.nsessions++] = s;
    if (pd.cfg.record_all) s->rec = pd_record_open(pd.cfg.record_dir, s->id, pd_now(), err, errsz);
    return s;
}

void pd_remove_session(pd_session *s)
{
    pd_session_stop(s);
    for (pd_conn *c = pd.conns; c; c = c->next)
        if (c->session == s->id) {
            c->session = 0;
            pd_conn_send_text(c, ptp_event("session_closed", s->id, s->net_time, NULL));
        }
    int k = 0;
    for (int i = 0; i < pd.nsessions; i++)
        if (pd.sessions[i] != s) pd.sessions[k++] = pd.sessions[i];
    pd.nsessions = k;
    pd_record_close(s->rec);
    s->rec = NULL;
    /* a closed session must not come back on --resume */
    if (pd.cfg.state_dir[0]) {
        char path[1100];
        snprintf(path, sizeof path, "%s/session-%u.ckpt", pd.cfg.state_dir, s->id);
        unlink(path);
    }
    pd_session_free(s);
}
