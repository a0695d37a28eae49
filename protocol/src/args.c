/* Argument validators: type, presence and range, with messages that name the key. */
#include "partus/proto_cmd.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static json_t *get(json_t *args, const char *key, int required, ptp_err *rc, char *err, size_t errsz)
{
    json_t *v = json_object_get(args, key);
    *rc = PTP_OK;
    if (!v && required) {
        snprintf(err, errsz, "missing argument \"%s\"", key);
        *rc = PTP_ERR_BAD_ARGS;
    }
    return v;
}

ptp_err ptp_arg_number(json_t *args, const char *key, int required, double min, double max,
                       double *out, char *err, size_t errsz)
{
    ptp_err rc;
    json_t *v = get(args, key, required, &rc, err, errsz);
    if (!v) return rc;
    if (!json_is_number(v)) {
        snprintf(err, errsz, "argument \"%s\" must be a number", key);
        return PTP_ERR_BAD_ARGS;
    }
    double x = json_number_value(v);
    if (!(x >= min && x <= max)) {
        snprintf(err, errsz, "argument \"%s\" = %g is outside [%g, %g]", key, x, min, max);
        return PTP_ERR_OUT_OF_RANGE;
    }
    *out = x;
    return PTP_OK;
}

ptp_err ptp_arg_int(json_t *args, const char *key, int required, long long min, long long max,
                    long long *out, char *err, size_t errsz)
{
    ptp_err rc;
    json_t *v = get(args, key, required, &rc, err, errsz);
    if (!v) return rc;
    if (!json_is_integer(v)) {
        snprintf(err, errsz, "argument \"%s\" must be an integer", key);
        return PTP_ERR_BAD_ARGS;
    }
    long long x = json_integer_value(v);
    if (x < min || x > max) {
        snprintf(err, errsz, "argument \"%s\" = %lld is outside [%lld, %lld]", key, x, min, max);
        return PTP_ERR_OUT_OF_RANGE;
    }
    *out = x;
    return PTP_OK;
}

ptp_err ptp_arg_string(json_t *args, const char *key, int required, size_t maxlen,
                       const char **out, char *err, size_t errsz)
{
    ptp_err rc;
    json_t *v = get(args, key, required, &rc, err, errsz);
    if (!v) return rc;
    if (!json_is_string(v)) {
        snprintf(err, errsz, "argument \"%s\" must be a string", key);
        return PTP_ERR_BAD_ARGS;
    }
    size_t n = json_string_length(v);
    if (n == 0 || n > maxlen || strlen(json_string_value(v)) != n) {
        snprintf(err, errsz, "argument \"%s\" must be 1 to %zu characters without NUL", key, maxlen);
        return PTP_ERR_BAD_ARGS;
    }
    *out = json_string_value(v);
    return PTP_OK;
}

ptp_err ptp_arg_bool(json_t *args, const char *key, int required, int *out, char *err, size_t errsz)
{
    ptp_err rc;
    json_t *v = get(args, key, required, &rc, err, errsz);
    if (!v) return rc;
    if (!json_is_boolean(v)) {
        snprintf(err, errsz, "argument \"%s\" must be true or false", key);
        return PTP_ERR_BAD_ARGS;
    }
    *out = json_is_true(v);
    return PTP_OK;
}

ptp_err ptp_arg_vec3(json_t *args, const char *key, int required, double bound, double out[3],
                     char *err, size_t errsz)
{
    ptp_err rc;
    json_t *v = get(args, key, required, &rc, err, errsz);
    if (!v) return rc;
    if (!json_is_array(v) || json_array_size(v) != 3) {
        snprintf(err, errsz, "argument \"%s\" must be an array of 3 numbers", key);
        return PTP_ERR_BAD_ARGS;
    }
    double tmp[3];
    for (int i = 0; i < 3; i++) {
        json_t *e = json_array_get(v, (size_t)i);
        if (!json_is_number(e)) {
            snprintf(err, errsz, "argument \"%s\"[%d] must be a number", key, i);
            return PTP_ERR_BAD_ARGS;
        }
        tmp[i] = json_number_value(e);
        if (!(fabs(tmp[i]) <= bound)) {
            snprintf(err, errsz, "argument \"%s\"[%d] = %g is outside [%g, %g]", key, i, tmp[i], -bound, bound);
            return PTP_ERR_OUT_OF_RANGE;
        }
    }
    memcpy(out, tmp, sizeof tmp);
    return PTP_OK;
}

ptp_err ptp_args_only(json_t *args, const char *const *allowed, char *err, size_t errsz)
{
    const char *key;
    json_t *v;
    json_object_foreach(args, key, v) {
        int ok = 0;
        for (const char *const *a = allowed; *a && !ok; a++) ok = strcmp(*a, key) == 0;
        if (!ok) {
            snprintf(err, errsz, "unknown argument \"%.32s\"", key);
            return PTP_ERR_BAD_ARGS;
        }
    }
    return PTP_OK;
}
