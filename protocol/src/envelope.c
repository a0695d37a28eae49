/* Request envelope parsing with hard limits, and reply / event serialisation. */
#include "partus/proto_cmd.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static ptp_err fail(char *err, size_t errsz, ptp_err code, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static ptp_err fail(char *err, size_t errsz, ptp_err code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (err && errsz) vsnprintf(err, errsz, fmt, ap);
    va_end(ap);
    return code;
}

/* Rejects deep nesting before jansson builds a tree for it (jansson's own bound is 2048). */
static int depth_ok(const char *s, size_t len)
{
    int depth = 0, in_str = 0;
    for (size_t i = 0; i < len; i++) {
        char c = s[i];
        if (in_str) {
            if (c == '\\') i++;
            else if (c == '"') in_str = 0;
        } else if (c == '"') {
            in_str = 1;
        } else if (c == '{' || c == '[') {
            if (++depth > PTP_MAX_DEPTH) return 0;
        } else if (c == '}' || c == ']') {
            depth--;
        }
    }
    return 1;
}

ptp_err ptp_request_parse(const char *buf, size_t len, ptp_request *req, char *err, size_t errsz)
{
    memset(req, 0, sizeof *req);
    if (len > PTP_MAX_TEXT)
        return fail(err, errsz, PTP_ERR_TOO_LARGE, "message of %zu bytes exceeds %d", len, PTP_MAX_TEXT);
    if (!depth_ok(buf, len))
        return fail(err, errsz, PTP_ERR_BAD_JSON, "nested deeper than %d levels", PTP_MAX_DEPTH);
    json_error_t je;
    req->root = json_loadb(buf, len, JSON_REJECT_DUPLICATES, &je);
    if (!req->root)
        return fail(err, errsz, PTP_ERR_BAD_JSON, "invalid JSON at line %d column %d: %s", je.line,
                    je.column, je.text);
    if (!json_is_object(req->root))
        return fail(err, errsz, PTP_ERR_BAD_REQUEST, "a request is a JSON object {\"id\",\"op\",\"args\"}");
    json_t *id = json_object_get(req->root, "id");
    if (json_is_string(id) ? json_string_length(id) > PTP_MAX_ID || json_string_length(id) == 0
                           : !json_is_integer(id))
        return fail(err, errsz, PTP_ERR_BAD_REQUEST,
                    "\"id\" must be an integer or a string of 1 to %d characters", PTP_MAX_ID);
    req->id = id;
    const char *key;
    json_t *v;
    json_object_foreach(req->root, key, v) {
        if (strcmp(key, "id") && strcmp(key, "op") && strcmp(key, "args"))
            return fail(err, errsz, PTP_ERR_BAD_REQUEST, "unknown field \"%.32s\" in request", key);
    }
    json_t *op = json_object_get(req->root, "op");
    if (!json_is_string(op))
        return fail(err, errsz, PTP_ERR_BAD_REQUEST, "\"op\" must be a string");
    req->op = json_string_value(op);
    req->info = ptp_op_find(req->op);
    if (!req->info) return fail(err, errsz, PTP_ERR_UNKNOWN_OP, "unknown op \"%.32s\"", req->op);
    json_t *args = json_object_get(req->root, "args");
    if (args && !json_is_object(args) && !json_is_null(args))
        return fail(err, errsz, PTP_ERR_BAD_REQUEST, "\"args\" must be an object");
    if (!json_is_object(args)) {
        args = json_object();
        json_object_set_new(req->root, "args", args);
    }
    req->args = args;
    return PTP_OK;
}

void ptp_request_free(ptp_request *req)
{
    json_decref(req->root);
    memset(req, 0, sizeof *req);
}

static char *dump(json_t *o)
{
    char *s = json_dumps(o, JSON_COMPACT);
    json_decref(o);
    return s;
}

char *ptp_reply_ok(json_t *id, json_t *result)
{
    json_t *o = json_object();
    json_object_set(o, "id", id ? id : json_null());
    json_object_set_new(o, "ok", json_true());
    json_object_set_new(o, "result", result ? result : json_object());
    return dump(o);
}

char *ptp_reply_error(json_t *id, ptp_err code, const char *message)
{
    json_t *o = json_object();
    json_object_set(o, "id", id ? id : json_null());
    json_object_set_new(o, "ok", json_false());
    json_object_set_new(o, "error", json_pack("{s:s,s:s}", "code", ptp_err_name(code), "message",
                                              message ? message : ptp_err_name(code)));
    return dump(o);
}

char *ptp_event(const char *name, unsigned session, double sim_time, json_t *data)
{
    json_t *o = json_pack("{s:s,s:I,s:f}", "event", name, "session", (json_int_t)session, "t", sim_time);
    json_object_set_new(o, "data", data ? data : json_object());
    return dump(o);
}
