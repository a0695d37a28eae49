/* partus.v1 error codes (protocol/SPEC.md, "Errors") in plain words, and their exit statuses. */
#include "ctl.h"

#include "partus/proto_cmd.h"

#include <string.h>

static const char *const words[PTP_ERR_COUNT] = {
    [PTP_OK] = "no error",
    [PTP_ERR_BAD_JSON] = "the server could not read the message as JSON",
    [PTP_ERR_BAD_REQUEST] = "the message is not a partus.v1 request",
    [PTP_ERR_UNKNOWN_OP] = "the server does not know this operation",
    [PTP_ERR_BAD_ARGS] = "an argument is missing, extra or of the wrong type",
    [PTP_ERR_OUT_OF_RANGE] = "a value is outside its allowed range",
    [PTP_ERR_NOT_FOUND] = "no such scenario, session, body, parameter or snapshot",
    [PTP_ERR_UNAUTHORIZED] = "the server did not accept the token (give --token, --token-file or PARTUS_TOKEN)",
    [PTP_ERR_FORBIDDEN] = "the token's role may not do this",
    [PTP_ERR_RATE_LIMITED] = "too many commands per second",
    [PTP_ERR_TOO_LARGE] = "the message is larger than the server accepts",
    [PTP_ERR_CONFLICT] = "not possible in the session's current state",
    [PTP_ERR_LIMIT] = "a server limit is reached",
    [PTP_ERR_ENGINE] = "the simulation engine refused",
    [PTP_ERR_INTERNAL] = "the server failed internally",
};

static int code_of(const char *code)
{
    for (int k = 0; code && k < PTP_ERR_COUNT; k++)
        if (strcmp(ptp_err_name((ptp_err)k), code) == 0) return k;
    return -1;
}

const char *ctl_err_words(const char *code)
{
    int k = code_of(code);
    return k < 0 ? "an error this client does not know" : words[k];
}

int ctl_err_exit(const char *code)
{
    int k = code_of(code);
    if (k == PTP_OK) return CTL_EXIT_OK;
    return k == PTP_ERR_UNAUTHORIZED || k == PTP_ERR_FORBIDDEN ? CTL_EXIT_AUTH : CTL_EXIT_REFUSED;
}
