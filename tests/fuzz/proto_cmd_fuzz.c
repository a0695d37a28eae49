/* libFuzzer target: the JSON request envelope parser and the argument validators. */
#include "partus/proto_cmd.h"

#include <stdint.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    ptp_request r;
    char err[256];
    if (ptp_request_parse((const char *)data, size, &r, err, sizeof err) == PTP_OK) {
        double x, v[3];
        long long n;
        const char *s;
        int b;
        ptp_arg_number(r.args, "value", 0, -1e9, 1e9, &x, err, sizeof err);
        ptp_arg_int(r.args, "n", 0, 1, 1000000, &n, err, sizeof err);
        ptp_arg_string(r.args, "path", 0, 128, &s, err, sizeof err);
        ptp_arg_bool(r.args, "running", 0, &b, err, sizeof err);
        ptp_arg_vec3(r.args, "force", 0, 1e4, v, err, sizeof err);
        free(ptp_reply_ok(r.id, json_object()));
    }
    free(ptp_reply_error(r.id, PTP_ERR_BAD_ARGS, err));
    ptp_request_free(&r);
    return 0;
}
