/* The op table: every op of partus.v1 and the roles allowed to call it (SPEC.md, "Ops"). */
#include "partus/proto_cmd.h"

#include <string.h>

#define ALL (PTP_ROLE_VIEWER | PTP_ROLE_INSTRUCTOR | PTP_ROLE_BRIDGE | PTP_ROLE_SCRIPT)
#define CONTROL (PTP_ROLE_INSTRUCTOR | PTP_ROLE_SCRIPT)

static const ptp_op_info ops[] = {
    {"hello", ALL, 0},
    {"ping", ALL, 0},
    {"list_scenarios", ALL, 0},
    {"list_sessions", ALL, 0},
    {"get_state", ALL, 0},
    {"get_params", ALL, 0},
    {"get_metrics", ALL, 0},
    {"subscribe", ALL, 0},
    {"load_scenario", CONTROL, 1},
    {"close_session", CONTROL, 1},
    {"start", CONTROL, 1},
    {"pause", CONTROL, 1},
    {"resume", CONTROL, 1},
    {"step", CONTROL, 1},
    {"reset", CONTROL, 1},
    {"set_param", CONTROL, 1},
    {"apply_force", CONTROL | PTP_ROLE_BRIDGE, 1},
    {"snapshot", CONTROL, 1},
    {"restore", CONTROL, 1},
    {"record_start", CONTROL, 1},
    {"record_stop", CONTROL, 1},
    {"assessment_record", CONTROL, 1},
    {"set_view", PTP_ROLE_INSTRUCTOR, 1},
};

const ptp_op_info *ptp_op_find(const char *name)
{
    for (size_t i = 0; i < sizeof ops / sizeof ops[0]; i++)
        if (strcmp(ops[i].name, name) == 0) return &ops[i];
    return NULL;
}

const ptp_op_info *ptp_op_at(int i)
{
    return i >= 0 && (size_t)i < sizeof ops / sizeof ops[0] ? &ops[i] : NULL;
}

static const char *const role_names[] = {"viewer", "instructor", "bridge", "script"};

int ptp_role_parse(const char *name)
{
    for (int i = 0; i < 4; i++)
        if (strcmp(role_names[i], name) == 0) return 1 << i;
    return 0;
}

const char *ptp_role_name(int role)
{
    for (int i = 0; i < 4; i++)
        if (role == 1 << i) return role_names[i];
    return "none";
}

static const char *const err_names[PTP_ERR_COUNT] = {
    [PTP_OK] = "ok",
    [PTP_ERR_BAD_JSON] = "bad_json",
    [PTP_ERR_BAD_REQUEST] = "bad_request",
    [PTP_ERR_UNKNOWN_OP] = "unknown_op",
    [PTP_ERR_BAD_ARGS] = "bad_args",
    [PTP_ERR_OUT_OF_RANGE] = "out_of_range",
    [PTP_ERR_NOT_FOUND] = "not_found",
    [PTP_ERR_UNAUTHORIZED] = "unauthorized",
    [PTP_ERR_FORBIDDEN] = "forbidden",
    [PTP_ERR_RATE_LIMITED] = "rate_limited",
    [PTP_ERR_TOO_LARGE] = "too_large",
    [PTP_ERR_CONFLICT] = "conflict",
    [PTP_ERR_LIMIT] = "limit",
    [PTP_ERR_ENGINE] = "engine",
    [PTP_ERR_INTERNAL] = "internal",
};

const char *ptp_err_name(ptp_err code)
{
    return code >= 0 && code < PTP_ERR_COUNT ? err_names[code] : "internal";
}
