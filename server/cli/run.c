/* One command against partusd: connect, hello with the token, the request, its reply printed;
 * for watch and metrics --follow, the stream of events or frames that follows a subscribe. */
#include "ctl.h"

#include "partus/proto_cmd.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

#define RATE_RETRIES 200

static long long next_id;
static double retry_s = 0.02; /* wait after a rate_limited reply: 1 / commands_per_s */

int ctl_report(const char *what, json_t *reply)
{
    json_t *e = json_object_get(reply, "error");
    const char *code = json_string_value(json_object_get(e, "code"));
    const char *msg = json_string_value(json_object_get(e, "message"));
    fprintf(stderr, "partusctl: %s refused: %s (%s)%s%s\n", what, ctl_err_words(code), code ? code : "no code",
            msg ? ": " : "", msg ? msg : "");
    return ctl_err_exit(code);
}

static void pause_s(double s)
{
    struct timespec ts = {(time_t)s, (long)((s - (double)(time_t)s) * 1e9)};
    nanosleep(&ts, NULL);
}

int ctl_check(json_t *request, char *err, size_t errsz)
{
    char *text = json_dumps(request, JSON_COMPACT);
    if (!text) {
        snprintf(err, errsz, "cannot encode the request");
        return PTP_ERR_BAD_REQUEST;
    }
    ptp_request r;
    ptp_err rc = ptp_request_parse(text, strlen(text), &r, err, errsz);
    ptp_request_free(&r);
    free(text);
    return rc;
}

json_t *ctl_call_request(const ctl_opts *o, json_t *request, FILE *events, char *err, size_t errsz)
{
    if (ctl_check(request, err, errsz) != PTP_OK) return NULL;
    char *text = json_dumps(request, JSON_COMPACT);
    if (!text) return NULL;
    json_t *id = json_object_get(request, "id");
    for (int attempt = 0; attempt < RATE_RETRIES; attempt++) {
        if (ctl_send(text, strlen(text)) < 0) {
            snprintf(err, errsz, "the connection is closed");
            break;
        }
        double deadline = ctl_now() + o->timeout_s;
        json_t *reply = NULL;
        while (!reply) {
            ctl_msg m;
            double left = deadline - ctl_now();
            int k = left > 0 ? ctl_wait(&m, left, err, errsz) : CTL_MSG_TIMEOUT;
            if (k == CTL_MSG_TIMEOUT && left <= 0) snprintf(err, errsz, "no reply within %g s", o->timeout_s);
            if (k == CTL_MSG_CLOSED || k == CTL_MSG_TIMEOUT) {
                free(text);
                return NULL;
            }
            if (k != CTL_MSG_TEXT) continue;
            json_t *v = json_loads(m.text, 0, NULL);
            free(m.text);
            if (json_object_get(v, "event")) {
                if (events) ctl_show_event(o, v, events);
                json_decref(v);
                continue;
            }
            json_t *rid = json_object_get(v, "id");
            /* one request is in flight at a time, so a reply without a usable id is ours too */
            if (v && (json_is_null(rid) || json_equal(rid, id))) reply = v;
            else json_decref(v);
        }
        const char *code = json_string_value(json_object_get(json_object_get(reply, "error"), "code"));
        if (!code || strcmp(code, "rate_limited") != 0) {
            free(text);
            return reply;
        }
        json_decref(reply);
        pause_s(retry_s);
    }
    snprintf(err, errsz, "still rate limited after %d attempts", RATE_RETRIES);
    free(text);
    return NULL;
}

json_t *ctl_call(const ctl_opts *o, const char *op, json_t *args, char *err, size_t errsz)
{
    json_t *req = json_pack("{s:I,s:s,s:O}", "id", (json_int_t)++next_id, "op", op, "args", args);
    json_t *reply = ctl_call_request(o, req, NULL, err, errsz);
    json_decref(req);
    return reply;
}

int ctl_open(const ctl_opts *o, json_t **hello)
{
    char err[600];
    ctl_conn_opts co = {o->url, o->ca_file, o->insecure, o->timeout_s};
    if (ctl_connect(&co, err, sizeof err) < 0) {
        fprintf(stderr, "partusctl: %s\n", err);
        return CTL_EXIT_CONN;
    }
    json_t *args = json_pack("{s:s}", "client", "partusctl");
    if (o->token) json_object_set_new(args, "token", json_string(o->token));
    json_t *reply = ctl_call(o, "hello", args, err, sizeof err);
    json_decref(args);
    if (!reply) {
        fprintf(stderr, "partusctl: hello: %s\n", err);
        return CTL_EXIT_CONN;
    }
    if (!json_is_true(json_object_get(reply, "ok"))) {
        int rc = ctl_report("hello", reply);
        json_decref(reply);
        return rc;
    }
    double per_s = json_number_value(json_object_get(json_object_get(json_object_get(reply, "result"), "limits"),
                                                     "commands_per_s"));
    if (per_s > 0) retry_s = 1.0 / per_s;
    if (hello) *hello = json_incref(json_object_get(reply, "result"));
    json_decref(reply);
    return CTL_EXIT_OK;
}

/* Events or frames after a subscribe, until --count, --for, an interrupt or the session's end. */
static int stream(const ctl_opts *o, const ctl_cmd *c)
{
    json_t *names = NULL;
    long long n = 0;
    double end = c->for_s > 0 ? ctl_now() + c->for_s : -1;
    int rc = CTL_EXIT_OK;
    while (!c->count || n < c->count) {
        double left = end < 0 ? -1 : end - ctl_now();
        if (end >= 0 && left <= 0) break;
        ctl_msg m;
        char err[400];
        int k = ctl_wait(&m, left, err, sizeof err);
        if (k == CTL_MSG_TIMEOUT) break;
        if (k == CTL_MSG_CLOSED) {
            fprintf(stderr, "partusctl: %s\n", err);
            rc = CTL_EXIT_CONN;
            break;
        }
        if (k == CTL_MSG_FRAME) {
            if (c->view != CTL_VIEW_WATCH_EVENTS) ctl_show_frame(c, o, &m, names, n++, stdout);
            continue;
        }
        json_t *v = json_loads(m.text, 0, NULL);
        free(m.text);
        const char *ev = json_string_value(json_object_get(v, "event"));
        if (ev && !strcmp(ev, "scene")) {
            json_decref(names);
            names = json_incref(json_object_get(json_object_get(v, "data"), "metrics"));
        }
        if (ev && c->view == CTL_VIEW_WATCH_EVENTS) {
            ctl_show_event(o, v, stdout);
            n++;
        }
        int closed = ev && !strcmp(ev, "session_closed");
        json_decref(v);
        if (closed) {
            if (c->view != CTL_VIEW_WATCH_EVENTS) fprintf(stderr, "partusctl: the session was closed\n");
            break;
        }
    }
    json_decref(names);
    return rc;
}

static int pick_param(const ctl_cmd *c, json_t *result)
{
    size_t i;
    json_t *p;
    json_array_foreach(json_object_get(result, "params"), i, p)
        if (!strcmp(json_string_value(json_object_get(p, "path")), c->param)) return 0;
    fprintf(stderr, "partusctl: get refused: %s (not_found): \"%s\" is not a parameter of this session (see get params)\n",
            ctl_err_words("not_found"), c->param);
    return CTL_EXIT_REFUSED;
}

int ctl_run_command(const ctl_opts *o, ctl_cmd *c)
{
    json_t *hello = NULL;
    int rc = ctl_open(o, &hello);
    if (rc != CTL_EXIT_OK) return rc;
    if (c->view == CTL_VIEW_HELLO) {
        ctl_show(c, o, hello, stdout);
        json_decref(hello);
        return CTL_EXIT_OK;
    }
    json_decref(hello);
    char err[600];
    json_t *reply = ctl_call(o, c->op, c->args, err, sizeof err);
    if (!reply) {
        fprintf(stderr, "partusctl: %s: %s\n", c->op, err);
        return CTL_EXIT_CONN;
    }
    json_t *result = json_object_get(reply, "result");
    if (!json_is_true(json_object_get(reply, "ok"))) rc = ctl_report(c->op, reply);
    else if (c->view == CTL_VIEW_PARAM) {
        if ((rc = pick_param(c, result)) == CTL_EXIT_OK) ctl_show(c, o, result, stdout);
    } else if (c->view == CTL_VIEW_WATCH_EVENTS || c->view == CTL_VIEW_WATCH_FRAMES ||
               c->view == CTL_VIEW_WATCH_METRICS) {
        fflush(stdout);
        rc = stream(o, c);
    } else {
        ctl_show(c, o, result, stdout);
    }
    json_decref(reply);
    return rc;
}
