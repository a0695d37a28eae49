/* partus.v1 JSON control messages: request envelope {"id","op","args"}, replies
 * {"id","ok","result"|"error":{"code","message"}}, pushed events, the op table with the roles
 * allowed to call each op, error codes and argument validators. Uses jansson; no I/O. */
#ifndef PARTUS_PROTO_CMD_H
#define PARTUS_PROTO_CMD_H

#include <jansson.h>
#include <stddef.h>

#define PTP_SUBPROTOCOL "partus.v1"
#define PTP_MAX_TEXT 65536   /* bytes of one JSON message */
#define PTP_MAX_DEPTH 16     /* nesting of arrays and objects */
#define PTP_MAX_ID 64        /* characters of a string id */

/* Error codes: the wire carries the names (ptp_err_name). */
typedef enum {
    PTP_OK = 0,
    PTP_ERR_BAD_JSON,      /* not JSON, or nested too deep */
    PTP_ERR_BAD_REQUEST,   /* JSON but not an envelope: id / op / args of the wrong type */
    PTP_ERR_UNKNOWN_OP,
    PTP_ERR_BAD_ARGS,      /* missing, extra or mistyped argument */
    PTP_ERR_OUT_OF_RANGE,  /* argument outside its documented range */
    PTP_ERR_NOT_FOUND,     /* no such scenario, session, body, parameter or snapshot */
    PTP_ERR_UNAUTHORIZED,  /* no valid token yet */
    PTP_ERR_FORBIDDEN,     /* the role may not call this op */
    PTP_ERR_RATE_LIMITED,
    PTP_ERR_TOO_LARGE,
    PTP_ERR_CONFLICT,      /* not possible in the session's state (e.g. step while running) */
    PTP_ERR_LIMIT,         /* a server limit (sessions, recordings) is reached */
    PTP_ERR_ENGINE,        /* the engine refused (scenario does not compile, restore rejected) */
    PTP_ERR_INTERNAL,
    PTP_ERR_COUNT
} ptp_err;
const char *ptp_err_name(ptp_err code);

/* Roles, as a bit mask. */
enum { PTP_ROLE_VIEWER = 1, PTP_ROLE_INSTRUCTOR = 2, PTP_ROLE_BRIDGE = 4, PTP_ROLE_SCRIPT = 8 };
int ptp_role_parse(const char *name); /* bit, or 0 if unknown */
const char *ptp_role_name(int role);

typedef struct {
    const char *name;
    unsigned roles;  /* roles allowed to call it */
    int mutates;     /* changes a simulation or stored server state */
} ptp_op_info;
const ptp_op_info *ptp_op_find(const char *name); /* NULL if unknown */
const ptp_op_info *ptp_op_at(int i);              /* NULL past the end */

typedef struct {
    json_t *root;
    json_t *id;        /* borrowed from root: string, integer, or NULL when absent/invalid */
    const char *op;
    const ptp_op_info *info;
    json_t *args;      /* borrowed from root: always an object (empty when absent) */
} ptp_request;

/* Parses and validates one request of len bytes. Returns PTP_OK or an error code with a
 * message in err; on error req->id is still set when the id itself was valid. Free with
 * ptp_request_free in both cases. */
ptp_err ptp_request_parse(const char *buf, size_t len, ptp_request *req, char *err, size_t errsz);
void ptp_request_free(ptp_request *req);

/* Replies and events as compact JSON text (malloc'd, caller frees). `result`/`data` are stolen. */
char *ptp_reply_ok(json_t *id, json_t *result);
char *ptp_reply_error(json_t *id, ptp_err code, const char *message);
char *ptp_event(const char *name, unsigned session, double sim_time, json_t *data);

/* Argument validators: fetch args[key] into *out. A missing optional argument leaves *out
 * unchanged and returns PTP_OK. Errors name the key, the expected type and the range. */
ptp_err ptp_arg_number(json_t *args, const char *key, int required, double min, double max,
                       double *out, char *err, size_t errsz);
ptp_err ptp_arg_int(json_t *args, const char *key, int required, long long min, long long max,
                    long long *out, char *err, size_t errsz);
ptp_err ptp_arg_string(json_t *args, const char *key, int required, size_t maxlen,
                       const char **out, char *err, size_t errsz);
ptp_err ptp_arg_bool(json_t *args, const char *key, int required, int *out, char *err, size_t errsz);
/* A 3-vector of finite numbers, each within [-bound, bound]. */
ptp_err ptp_arg_vec3(json_t *args, const char *key, int required, double bound, double out[3],
                     char *err, size_t errsz);
/* Every key of args must be one of the NULL-terminated list. */
ptp_err ptp_args_only(json_t *args, const char *const *allowed, char *err, size_t errsz);

#endif
