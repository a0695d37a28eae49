/* Incoming requests on the network thread: rate limit, envelope, authentication, role check,
 * then either a daemon-level op here or a session op queued for its sim thread. */
#include "conn.h"
#include "record.h"
#include "stats.h"
#include "view.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static void reply(pd_conn *c, json_t *id, ptp_err code, const char *message, json_t *result)
{
    atomic_fetch_add(&pd_stat.commands[code], 1);
    pd_conn_send_text(c, code == PTP_OK ? ptp_reply_ok(id, result) : ptp_reply_error(id, code, message));
}

static const char *state_name(int state)
{
    switch (state) {
    case PD_LOADING: return "loading";
    case PD_READY: return "ready";
    case PD_REPLAY: return "replay";
    default: return "failed";
    }
}

json_t *pd_session_status(pd_session *s)
{
    pthread_mutex_lock(&s->lock);
    json_t *o = json_pack("{s:I,s:s,s:s,s:b,s:f,s:f,s:f,s:f,s:I,s:i,s:b}", "session", (json_int_t)s->id,
                          "scenario", s->scenario, "state", state_name(s->state), "running", s->running, "time_s",
                          s->sim_time, "time_scale", s->time_scale, "rtf", s->rtf, "step_time_s", s->step_time_s,
                          "nstep", (json_int_t)s->nstep, "viewers", s->nviewers, "recording", s->rec != NULL);
    if (s->state == PD_FAILED || s->state == PD_REPLAY) json_object_set_new(o, "message", json_string(s->error));
    pthread_mutex_unlock(&s->lock);
    return o;
}

static json_t *sessions_json(void)
{
    json_t *a = json_array();
    for (int i = 0; i < pd.nsessions; i++) json_array_append_new(a, pd_session_status(pd.sessions[i]));
    return a;
}

static int json_name_cmp(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

static json_t *scenarios_json(void)
{
    json_t *a = json_array();
    DIR *dir = opendir(pd.cfg.scenario_dir);
    char *names[512];
    int n = 0;
    for (struct dirent *e; dir && (e = readdir(dir)) && n < 512;) {
        size_t l = strlen(e->d_name);
        if (l > 5 && strcmp(e->d_name + l - 5, ".json") == 0 && e->d_name[0] != '.') names[n++] = strdup(e->d_name);
    }
    if (dir) closedir(dir);
    qsort(names, (size_t)n, sizeof *names, json_name_cmp);
    for (int i = 0; i < n; i++) {
        json_array_append_new(a, json_pack("{s:s}", "name", names[i]));
        free(names[i]);
    }
    return a;
}

/* A scenario is a plain file name ending in .json inside scenario_dir. */
static ptp_err scenario_path(const char *name, char *path, size_t n, char *err, size_t errsz)
{
    size_t l = strlen(name);
    struct stat st;
    if (strchr(name, '/') || name[0] == '.' || l < 6 || strcmp(name + l - 5, ".json") != 0) {
        snprintf(err, errsz, "scenario \"%.64s\" must be a file name like neck-bench.json", name);
        return PTP_ERR_BAD_ARGS;
    }
    snprintf(path, n, "%s/%s", pd.cfg.scenario_dir, name);
    if (stat(path, &st) != 0 || !S_ISREG(st.st_mode)) {
        snprintf(err, errsz, "no scenario \"%.64s\" in %s (see list_scenarios)", name, pd.cfg.scenario_dir);
        return PTP_ERR_NOT_FOUND;
    }
    return PTP_OK;
}

/* The session a request addresses: args.session, else the subscribed one, else the first. */
static pd_session *target(pd_conn *c, json_t *args, ptp_err *rc, char *err, size_t errsz)
{
    long long id = c->session ? c->session : (pd.nsessions ? pd.sessions[0]->id : 0);
    *rc = ptp_arg_int(args, "session", 0, 1, 0xffffffffll, &id, err, errsz);
    if (*rc != PTP_OK) return NULL;
    pd_session *s = pd_find_session((unsigned)id);
    if (!s) {
        *rc = PTP_ERR_NOT_FOUND;
        snprintf(err, errsz, "no session %lld (see list_sessions)", id);
    } else if (s->net_state == PD_FAILED) {
        /* a loading session queues commands; its thread runs them once the model is ready */
        *rc = PTP_ERR_CONFLICT;
        pthread_mutex_lock(&s->lock);
        snprintf(err, errsz, "session %u failed: %.900s", s->id, s->error);
        pthread_mutex_unlock(&s->lock);
        s = NULL;
    }
    return s;
}

static ptp_err op_subscribe(pd_conn *c, ptp_request *r, char *err, size_t errsz)
{
    static const char *const allowed[] = {"session", "rate_hz", "fields", NULL};
    ptp_err rc = ptp_args_only(r->args, allowed, err, errsz);
    double rate = pd.cfg.frame_rate_hz;
    if (rc == PTP_OK) rc = ptp_arg_number(r->args, "rate_hz", 0, 0.1, pd.cfg.frame_rate_hz, &rate, err, errsz);
    if (rc != PTP_OK) return rc;
    int fields = PD_FIELD_ALL;
    json_t *f = json_object_get(r->args, "fields");
    if (f) {
        size_t i;
        json_t *v;
        fields = 0;
        if (!json_is_array(f)) goto bad_fields;
        json_array_foreach(f, i, v) {
            const char *name = json_string_value(v);
            if (name && strcmp(name, "poses") == 0) fields |= PD_FIELD_POSES;
            else if (name && strcmp(name, "metrics") == 0) fields |= PD_FIELD_METRICS;
            else if (name && strcmp(name, "tissues") == 0) fields |= PD_FIELD_TISSUES;
            else if (name && strcmp(name, "contacts") == 0) fields |= PD_FIELD_CONTACTS;
            else goto bad_fields;
        }
        if (!fields) goto bad_fields;
    }
    pd_session *s = target(c, r->args, &rc, err, errsz);
    if (!s) return rc;
    json_t *fl = json_array();
    if (fields & PD_FIELD_POSES) json_array_append_new(fl, json_string("poses"));
    if (fields & PD_FIELD_METRICS) json_array_append_new(fl, json_string("metrics"));
    if (fields & PD_FIELD_TISSUES) json_array_append_new(fl, json_string("tissues"));
    if (fields & PD_FIELD_CONTACTS) json_array_append_new(fl, json_string("contacts"));
    reply(c, r->id, PTP_OK, NULL, json_pack("{s:I,s:f,s:o}", "session", (json_int_t)s->id, "rate_hz", rate, "fields", fl));
    pd_conn_subscribe(c, s, fields, rate);
    return PTP_OK;
bad_fields:
    snprintf(err, errsz, "argument \"fields\" must be a non-empty array of \"poses\", \"metrics\", \"tissues\", \"contacts\"");
    return PTP_ERR_BAD_ARGS;
}

static ptp_err op_load(pd_conn *c, ptp_request *r, char *err, size_t errsz)
{
    static const char *const allowed[] = {"session", "scenario", NULL};
    const char *name = NULL;
    char path[1024];
    ptp_err rc = ptp_args_only(r->args, allowed, err, errsz);
    if (rc == PTP_OK) rc = ptp_arg_string(r->args, "scenario", 1, 200, &name, err, errsz);
    if (rc == PTP_OK) rc = scenario_path(name, path, sizeof path, err, errsz);
    if (rc != PTP_OK) return rc;
    if (json_object_get(r->args, "session")) {
        pd_session *s = target(c, r->args, &rc, err, errsz);
        if (!s) return rc;
        if (s->net_state == PD_REPLAY) {
            snprintf(err, errsz, "session %u replays a recording and cannot load a scenario", s->id);
            return PTP_ERR_CONFLICT;
        }
        pd_cmd *cmd = calloc(1, sizeof *cmd);
        if (!cmd) return PTP_ERR_INTERNAL;
        snprintf(cmd->path, sizeof cmd->path, "%s", path);
        snprintf(cmd->scenario, sizeof cmd->scenario, "%s", name);
        cmd->conn = c->id;
        cmd->role = c->role;
        cmd->req = *r;
        memset(r, 0, sizeof *r);
        rc = pd_session_post(s, cmd);
        if (rc != PTP_OK) {
            *r = cmd->req;
            free(cmd);
            snprintf(err, errsz, "session %u has too many commands queued", s->id);
        }
        return rc;
    }
    pd_session *s = pd_add_session(name, 0, err, errsz);
    if (!s) return PTP_ERR_LIMIT;
    if (pd_session_start(s) < 0) {
        snprintf(err, errsz, "cannot start a thread for a new session");
        pd_remove_session(s);
        return PTP_ERR_INTERNAL;
    }
    s->load_conn = c->id;
    s->load_id = json_incref(r->id);
    return PTP_OK;
}

static ptp_err op_record(pd_conn *c, ptp_request *r, int start, char *err, size_t errsz)
{
    static const char *const allowed[] = {"session", NULL};
    ptp_err rc = ptp_args_only(r->args, allowed, err, errsz);
    if (rc != PTP_OK) return rc;
    pd_session *s = target(c, r->args, &rc, err, errsz);
    if (!s) return rc;
    if (start) {
        if (s->rec) {
            snprintf(err, errsz, "session %u is already recording to %s", s->id, s->rec->path);
            return PTP_ERR_CONFLICT;
        }
        s->rec = pd_record_open(pd.cfg.record_dir, s->id, pd_now(), err, errsz);
        if (!s->rec) return PTP_ERR_INTERNAL;
        /* a recording starts with a tissue keyframe so that its replay can be decoded from the start */
        s->tissue.force_key = 1;
        char *ev = s->net_scene ? ptp_event("scene", s->id, s->net_time, json_loads(s->net_scene, 0, NULL)) : NULL;
        if (ev) pd_record_put(s->rec, PD_REC_PUSH, pd_now(), ev, strlen(ev));
        free(ev);
        if (s->view) pd_record_put(s->rec, PD_REC_PUSH, pd_now(), s->view, strlen(s->view));
        reply(c, r->id, PTP_OK, NULL, json_pack("{s:I,s:s}", "session", (json_int_t)s->id, "file", s->rec->path));
        return PTP_OK;
    }
    if (!s->rec) {
        snprintf(err, errsz, "session %u is not recording", s->id);
        return PTP_ERR_CONFLICT;
    }
    json_t *res = json_pack("{s:I,s:s,s:I,s:I}", "session", (json_int_t)s->id, "file", s->rec->path, "records",
                            (json_int_t)s->rec->records, "bytes", (json_int_t)s->rec->bytes);
    pd_record_close(s->rec);
    s->rec = NULL;
    reply(c, r->id, PTP_OK, NULL, res);
    return PTP_OK;
}

static ptp_err op_set_view(pd_conn *c, ptp_request *r, char *err, size_t errsz)
{
    ptp_err rc;
    json_t *view = NULL;
    pd_session *s = target(c, r->args, &rc, err, errsz);
    if (!s) return rc;
    if (s->net_state == PD_REPLAY) {
        snprintf(err, errsz, "session %u replays a recording and is read-only", s->id);
        return PTP_ERR_CONFLICT;
    }
    if ((rc = pd_view_set(s, r->args, &view, err, errsz)) != PTP_OK) return rc;
    reply(c, r->id, PTP_OK, NULL, view);
    return PTP_OK;
}

static ptp_err op_hello(pd_conn *c, ptp_request *r, char *err, size_t errsz)
{
    static const char *const allowed[] = {"token", "client", NULL};
    const char *token = NULL, *client = NULL;
    ptp_err rc = ptp_args_only(r->args, allowed, err, errsz);
    if (rc == PTP_OK) rc = ptp_arg_string(r->args, "token", 0, 127, &token, err, errsz);
    if (rc == PTP_OK) rc = ptp_arg_string(r->args, "client", 0, 64, &client, err, errsz);
    if (rc != PTP_OK) return rc;
    if (token) {
        int role = pd_config_role(&pd.cfg, token);
        if (!role) {
            snprintf(err, errsz, "unknown token");
            return PTP_ERR_UNAUTHORIZED;
        }
        c->role = role;
    }
    if (!c->role) {
        snprintf(err, errsz, "this server needs a token: hello {\"token\": ...} or ?token= in the URL");
        return PTP_ERR_UNAUTHORIZED;
    }
    json_t *limits = json_pack("{s:I,s:f,s:f,s:i}", "max_message_bytes", (json_int_t)pd.cfg.max_message_bytes,
                               "commands_per_s", pd.cfg.commands_per_s, "commands_burst", pd.cfg.commands_burst,
                               "max_connections", pd.cfg.max_connections);
    json_t *ops = json_array();
    for (int i = 0; ptp_op_at(i); i++)
        if (ptp_op_at(i)->roles & (unsigned)c->role) json_array_append_new(ops, json_string(ptp_op_at(i)->name));
    reply(c, r->id, PTP_OK, NULL,
          json_pack("{s:s,s:i,s:s,s:s,s:o,s:o,s:o,s:f}", "protocol", PTP_SUBPROTOCOL, "version", PTP_VERSION, "server",
                    pt_version(), "role", ptp_role_name(c->role), "ops", ops, "sessions", sessions_json(), "limits",
                    limits, "frame_rate_hz", pd.cfg.frame_rate_hz));
    return PTP_OK;
}

static ptp_err dispatch(pd_conn *c, ptp_request *r, char *err, size_t errsz)
{
    const char *op = r->op;
    static const char *const none[] = {NULL};
    ptp_err rc;
    if (strcmp(op, "hello") == 0) return op_hello(c, r, err, errsz);
    if (strcmp(op, "ping") == 0) {
        reply(c, r->id, PTP_OK, NULL, json_pack("{s:f}", "uptime_s", pd_now() - pd.started));
        return PTP_OK;
    }
    if (strcmp(op, "list_scenarios") == 0 || strcmp(op, "list_sessions") == 0) {
        if ((rc = ptp_args_only(r->args, none, err, errsz)) != PTP_OK) return rc;
        int scen = op[5] == 's' && op[6] == 'c';
        reply(c, r->id, PTP_OK, NULL,
              scen ? json_pack("{s:o,s:s}", "scenarios", scenarios_json(), "dir", pd.cfg.scenario_dir)
                   : json_pack("{s:o}", "sessions", sessions_json()));
        return PTP_OK;
    }
    if (strcmp(op, "subscribe") == 0) return op_subscribe(c, r, err, errsz);
    if (strcmp(op, "load_scenario") == 0) return op_load(c, r, err, errsz);
    if (strcmp(op, "record_start") == 0) return op_record(c, r, 1, err, errsz);
    if (strcmp(op, "record_stop") == 0) return op_record(c, r, 0, err, errsz);
    if (strcmp(op, "set_view") == 0) return op_set_view(c, r, err, errsz);
    if (strcmp(op, "close_session") == 0) {
        static const char *const allowed[] = {"session", NULL};
        if ((rc = ptp_args_only(r->args, allowed, err, errsz)) != PTP_OK) return rc;
        if (!json_object_get(r->args, "session")) {
            snprintf(err, errsz, "missing argument \"session\"");
            return PTP_ERR_BAD_ARGS;
        }
        long long id = 0;
        ptp_arg_int(r->args, "session", 1, 1, 0xffffffffll, &id, err, errsz);
        pd_session *s = pd_find_session((unsigned)id);
        if (!s) {
            snprintf(err, errsz, "no session %lld", id);
            return PTP_ERR_NOT_FOUND;
        }
        reply(c, r->id, PTP_OK, NULL, json_pack("{s:I}", "session", (json_int_t)s->id));
        pd_remove_session(s);
        return PTP_OK;
    }
    /* everything else runs on the session's sim thread */
    pd_session *s = target(c, r->args, &rc, err, errsz);
    if (!s) return rc;
    if (s->net_state == PD_REPLAY) {
        if (!r->info->mutates) {
            reply(c, r->id, PTP_OK, NULL, pd_session_status(s));
            return PTP_OK;
        }
        snprintf(err, errsz, "session %u replays a recording and is read-only", s->id);
        return PTP_ERR_CONFLICT;
    }
    pd_cmd *cmd = calloc(1, sizeof *cmd);
    if (!cmd) return PTP_ERR_INTERNAL;
    cmd->conn = c->id;
    cmd->role = c->role;
    cmd->req = *r;
    memset(r, 0, sizeof *r);
    rc = pd_session_post(s, cmd);
    if (rc != PTP_OK) {
        *r = cmd->req;
        free(cmd);
        snprintf(err, errsz, "session %u has too many commands queued", s->id);
    }
    return rc;
}

void pd_handle_text(pd_conn *c, const char *text, size_t len)
{
    char err[1200] = "";
    ptp_request r;
    ptp_err rc = ptp_request_parse(text, len, &r, err, sizeof err);
    /* token bucket: refill at commands_per_s up to commands_burst, one token per message */
    double now = pd_now();
    c->bucket += (now - c->bucket_t) * pd.cfg.commands_per_s;
    if (c->bucket > pd.cfg.commands_burst) c->bucket = pd.cfg.commands_burst;
    c->bucket_t = now;
    if (c->bucket < 1) {
        snprintf(err, sizeof err, "more than %g commands per second", pd.cfg.commands_per_s);
        reply(c, r.id, PTP_ERR_RATE_LIMITED, err, NULL);
        ptp_request_free(&r);
        return;
    }
    c->bucket -= 1;
    if (rc != PTP_OK) {
        reply(c, r.id, rc, err, NULL);
        ptp_request_free(&r);
        return;
    }
    if (!c->role && strcmp(r.op, "hello") != 0) {
        reply(c, r.id, PTP_ERR_UNAUTHORIZED, "authenticate first: hello {\"token\": ...}", NULL);
        pd_conn_close(c, LWS_CLOSE_STATUS_POLICY_VIOLATION, "unauthorized");
        ptp_request_free(&r);
        return;
    }
    if (c->role && !(r.info->roles & (unsigned)c->role)) {
        snprintf(err, sizeof err, "role %s may not call %s", ptp_role_name(c->role), r.op);
        reply(c, r.id, PTP_ERR_FORBIDDEN, err, NULL);
        ptp_request_free(&r);
        return;
    }
    pd_session *recorded = NULL;
    if (strcmp(r.op, "hello") != 0) { /* hello carries the token: never recorded */
        ptp_err trc;
        char terr[64];
        recorded = target(c, r.args, &trc, terr, sizeof terr);
        if (recorded && recorded->rec) pd_record_put(recorded->rec, PD_REC_COMMAND, now, text, len);
    }
    int was_unauth = !c->role;
    json_t *id = json_incref(r.id);
    rc = dispatch(c, &r, err, sizeof err);
    if (rc != PTP_OK) {
        reply(c, id, rc, err, NULL);
        if (was_unauth && rc == PTP_ERR_UNAUTHORIZED) pd_conn_close(c, LWS_CLOSE_STATUS_POLICY_VIOLATION, "unauthorized");
    }
    json_decref(id);
    ptp_request_free(&r);
}
