/* partus.v1 JSON control: envelopes parse or fail with the documented code, limits hold, replies
 * and events are well-formed JSON, argument validators enforce type and range, the op table never
 * lets a viewer change anything. */
#include "check.h"
#include "partus/proto_cmd.h"

#include <stdlib.h>
#include <string.h>

static ptp_err parse(const char *text, ptp_request *r)
{
    char err[256];
    ptp_err rc = ptp_request_parse(text, strlen(text), r, err, sizeof err);
    return rc;
}

static void valid_envelopes(void)
{
    ptp_request r;
    CHECK_EQ_INT(parse("{\"id\":1,\"op\":\"pause\"}", &r), PTP_OK);
    CHECK(strcmp(r.op, "pause") == 0);
    CHECK(json_is_object(r.args) && json_object_size(r.args) == 0);
    CHECK_EQ_INT(json_integer_value(r.id), 1);
    ptp_request_free(&r);
    CHECK_EQ_INT(parse("{\"id\":\"a-7\",\"op\":\"step\",\"args\":{\"n\":3}}", &r), PTP_OK);
    CHECK(strcmp(json_string_value(r.id), "a-7") == 0);
    CHECK_EQ_INT(json_integer_value(json_object_get(r.args, "n")), 3);
    CHECK(r.info && r.info->mutates);
    ptp_request_free(&r);
    CHECK_EQ_INT(parse("{\"id\":2,\"op\":\"get_state\",\"args\":null}", &r), PTP_OK);
    ptp_request_free(&r);
}

static void each_error_code(void)
{
    static const struct { const char *text; ptp_err code; int has_id; } cases[] = {
        {"", PTP_ERR_BAD_JSON, 0},
        {"{", PTP_ERR_BAD_JSON, 0},
        {"{\"id\":1,\"op\":\"pause\",}", PTP_ERR_BAD_JSON, 0},
        {"{\"id\":1,\"id\":2,\"op\":\"pause\"}", PTP_ERR_BAD_JSON, 0},
        {"[1,2]", PTP_ERR_BAD_REQUEST, 0},
        {"\"pause\"", PTP_ERR_BAD_JSON, 0},
        {"{\"op\":\"pause\"}", PTP_ERR_BAD_REQUEST, 0},
        {"{\"id\":1.5,\"op\":\"pause\"}", PTP_ERR_BAD_REQUEST, 0},
        {"{\"id\":\"\",\"op\":\"pause\"}", PTP_ERR_BAD_REQUEST, 0},
        {"{\"id\":[1],\"op\":\"pause\"}", PTP_ERR_BAD_REQUEST, 0},
        {"{\"id\":3}", PTP_ERR_BAD_REQUEST, 1},
        {"{\"id\":3,\"op\":7}", PTP_ERR_BAD_REQUEST, 1},
        {"{\"id\":3,\"op\":\"fly\"}", PTP_ERR_UNKNOWN_OP, 1},
        {"{\"id\":3,\"op\":\"pause\",\"args\":[1]}", PTP_ERR_BAD_REQUEST, 1},
        {"{\"id\":3,\"op\":\"pause\",\"extra\":1}", PTP_ERR_BAD_REQUEST, 1},
        {"{\"id\":3,\"op\":\"pause\",\"args\":{\"a\":\"\\u0000\"}}", PTP_ERR_BAD_JSON, 0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ptp_request r;
        char err[256] = "";
        ptp_err rc = ptp_request_parse(cases[i].text, strlen(cases[i].text), &r, err, sizeof err);
        CHECK_MSG(rc == cases[i].code, "%s: got %s, expected %s", cases[i].text, ptp_err_name(rc),
                  ptp_err_name(cases[i].code));
        CHECK_MSG(err[0] != 0, "%s: no message", cases[i].text);
        CHECK_EQ_INT(r.id != NULL, cases[i].has_id);
        ptp_request_free(&r);
    }
}

static void size_and_depth_limits(void)
{
    size_t n = PTP_MAX_TEXT + 10;
    char *big = malloc(n + 1);
    memset(big, ' ', n);
    memcpy(big, "{\"id\":1,\"op\":\"ping\"}", 20);
    big[n] = 0;
    ptp_request r;
    char err[256];
    CHECK_EQ_INT(ptp_request_parse(big, n, &r, err, sizeof err), PTP_ERR_TOO_LARGE);
    ptp_request_free(&r);
    CHECK_EQ_INT(ptp_request_parse(big, PTP_MAX_TEXT, &r, err, sizeof err), PTP_OK);
    ptp_request_free(&r);
    free(big);
    char deep[256] = "{\"id\":1,\"op\":\"ping\",\"args\":{\"a\":";
    for (int i = 0; i < 20; i++) strcat(deep, "[");
    for (int i = 0; i < 20; i++) strcat(deep, "]");
    strcat(deep, "}}");
    CHECK_EQ_INT(parse(deep, &r), PTP_ERR_BAD_JSON);
    ptp_request_free(&r);
    /* brackets inside strings do not count as nesting */
    CHECK_EQ_INT(parse("{\"id\":\"[[[[[[[[[[[[[[[[[[[[[[\",\"op\":\"ping\"}", &r), PTP_OK);
    ptp_request_free(&r);
}

static void replies_and_events_are_json(void)
{
    json_t *id = json_integer(42);
    char *ok = ptp_reply_ok(id, json_pack("{s:i}", "n", 3));
    json_t *o = json_loads(ok, 0, NULL);
    CHECK(o && json_is_true(json_object_get(o, "ok")));
    CHECK_EQ_INT(json_integer_value(json_object_get(o, "id")), 42);
    CHECK_EQ_INT(json_integer_value(json_object_get(json_object_get(o, "result"), "n")), 3);
    json_decref(o);
    free(ok);
    char *er = ptp_reply_error(NULL, PTP_ERR_FORBIDDEN, "viewers cannot \"pause\"");
    o = json_loads(er, 0, NULL);
    CHECK(o && json_is_false(json_object_get(o, "ok")) && json_is_null(json_object_get(o, "id")));
    json_t *e = json_object_get(o, "error");
    CHECK(strcmp(json_string_value(json_object_get(e, "code")), "forbidden") == 0);
    CHECK(strcmp(json_string_value(json_object_get(e, "message")), "viewers cannot \"pause\"") == 0);
    json_decref(o);
    free(er);
    char *ev = ptp_event("engagement", 3, 1.5, json_pack("{s:f}", "station_m", -0.01));
    o = json_loads(ev, 0, NULL);
    CHECK(o && strcmp(json_string_value(json_object_get(o, "event")), "engagement") == 0);
    CHECK_EQ_INT(json_integer_value(json_object_get(o, "session")), 3);
    CHECK_NEAR(json_number_value(json_object_get(o, "t")), 1.5, 0);
    json_decref(o);
    free(ev);
    json_decref(id);
}

static void argument_validators(void)
{
    json_t *a = json_loads("{\"x\":2.5,\"n\":4,\"s\":\"abc\",\"b\":true,\"v\":[1,2,3],\"bad\":[1,\"2\",3]}", 0, NULL);
    char err[256];
    double x = 0, v[3] = {0};
    long long n = 0;
    const char *s = NULL;
    int b = 0;
    CHECK_EQ_INT(ptp_arg_number(a, "x", 1, 0, 10, &x, err, sizeof err), PTP_OK);
    CHECK_NEAR(x, 2.5, 0);
    CHECK_EQ_INT(ptp_arg_number(a, "n", 1, 0, 10, &x, err, sizeof err), PTP_OK); /* integers are numbers */
    CHECK_NEAR(x, 4, 0);
    CHECK_EQ_INT(ptp_arg_number(a, "x", 1, 3, 10, &x, err, sizeof err), PTP_ERR_OUT_OF_RANGE);
    CHECK(strstr(err, "\"x\"") && strstr(err, "[3, 10]"));
    CHECK_NEAR(x, 4, 0); /* untouched on error */
    CHECK_EQ_INT(ptp_arg_number(a, "s", 1, 0, 10, &x, err, sizeof err), PTP_ERR_BAD_ARGS);
    CHECK_EQ_INT(ptp_arg_number(a, "missing", 1, 0, 10, &x, err, sizeof err), PTP_ERR_BAD_ARGS);
    CHECK_EQ_INT(ptp_arg_number(a, "missing", 0, 0, 10, &x, err, sizeof err), PTP_OK);
    CHECK_EQ_INT(ptp_arg_int(a, "n", 1, 1, 4, &n, err, sizeof err), PTP_OK);
    CHECK_EQ_INT(n, 4);
    CHECK_EQ_INT(ptp_arg_int(a, "x", 1, 1, 4, &n, err, sizeof err), PTP_ERR_BAD_ARGS);
    CHECK_EQ_INT(ptp_arg_int(a, "n", 1, 5, 9, &n, err, sizeof err), PTP_ERR_OUT_OF_RANGE);
    CHECK_EQ_INT(ptp_arg_string(a, "s", 1, 8, &s, err, sizeof err), PTP_OK);
    CHECK(s && strcmp(s, "abc") == 0);
    CHECK_EQ_INT(ptp_arg_string(a, "s", 1, 2, &s, err, sizeof err), PTP_ERR_BAD_ARGS);
    CHECK_EQ_INT(ptp_arg_bool(a, "b", 1, &b, err, sizeof err), PTP_OK);
    CHECK_EQ_INT(b, 1);
    CHECK_EQ_INT(ptp_arg_bool(a, "n", 1, &b, err, sizeof err), PTP_ERR_BAD_ARGS);
    CHECK_EQ_INT(ptp_arg_vec3(a, "v", 1, 10, v, err, sizeof err), PTP_OK);
    CHECK_NEAR(v[2], 3, 0);
    CHECK_EQ_INT(ptp_arg_vec3(a, "v", 1, 2.5, v, err, sizeof err), PTP_ERR_OUT_OF_RANGE);
    CHECK_EQ_INT(ptp_arg_vec3(a, "bad", 1, 10, v, err, sizeof err), PTP_ERR_BAD_ARGS);
    CHECK_EQ_INT(ptp_arg_vec3(a, "x", 1, 10, v, err, sizeof err), PTP_ERR_BAD_ARGS);
    CHECK_NEAR(v[0], 1, 0);
    static const char *const allowed[] = {"x", "n", "s", "b", "v", NULL};
    CHECK_EQ_INT(ptp_args_only(a, allowed, err, sizeof err), PTP_ERR_BAD_ARGS);
    CHECK(strstr(err, "bad"));
    json_object_del(a, "bad");
    CHECK_EQ_INT(ptp_args_only(a, allowed, err, sizeof err), PTP_OK);
    json_decref(a);
}

static void viewers_can_change_nothing(void)
{
    int n = 0;
    for (const ptp_op_info *op; (op = ptp_op_at(n)); n++) {
        if (op->mutates) CHECK_MSG(!(op->roles & PTP_ROLE_VIEWER), "viewer may call %s", op->name);
        CHECK_MSG(op->roles & PTP_ROLE_INSTRUCTOR || strcmp(op->name, "apply_force") == 0,
                  "instructor may not call %s", op->name);
        CHECK(ptp_op_find(op->name) == op);
    }
    CHECK(n >= 19);
    static const char *const required[] = {"hello", "list_scenarios", "load_scenario", "start", "pause",
        "resume", "step", "reset", "set_param", "get_state", "get_metrics", "subscribe", "apply_force",
        "snapshot", "restore", "record_start", "record_stop", "set_view"};
    for (size_t i = 0; i < sizeof required / sizeof required[0]; i++)
        CHECK_MSG(ptp_op_find(required[i]), "op %s missing", required[i]);
    /* the camera students follow is a person's: no script or bridge may move it */
    CHECK_EQ_INT((int)ptp_op_find("set_view")->roles, PTP_ROLE_INSTRUCTOR);
    CHECK_EQ_INT(ptp_role_parse("viewer"), PTP_ROLE_VIEWER);
    CHECK_EQ_INT(ptp_role_parse("script"), PTP_ROLE_SCRIPT);
    CHECK_EQ_INT(ptp_role_parse("root"), 0);
    CHECK(strcmp(ptp_role_name(PTP_ROLE_BRIDGE), "bridge") == 0);
    CHECK(strcmp(ptp_err_name(PTP_ERR_RATE_LIMITED), "rate_limited") == 0);
    CHECK(strcmp(ptp_err_name((ptp_err)99), "internal") == 0);
}

CHECK_MAIN("proto_cmd", CASE(valid_envelopes), CASE(each_error_code), CASE(size_and_depth_limits),
           CASE(replies_and_events_are_json), CASE(argument_validators), CASE(viewers_can_change_nothing))
