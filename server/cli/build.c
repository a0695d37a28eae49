/* Command words to partus.v1 requests: the op, its arguments and how to print the result.
 * Only the shape of the words is checked here; the server validates values and ranges. */
#include "ctl.h"

#include "partus/proto_cmd.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

static int bad(char *err, size_t errsz, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int bad(char *err, size_t errsz, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errsz, fmt, ap);
    va_end(ap);
    return -1;
}

static int parse_double(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end || errno || !isfinite(v)) return -1;
    *out = v;
    return 0;
}

static int parse_int(const char *s, long long *out)
{
    char *end;
    errno = 0;
    long long v = strtoll(s, &end, 10);
    if (end == s || *end || errno) return -1;
    *out = v;
    return 0;
}

/* "X,Y,Z" to a JSON array of three numbers. */
static json_t *vec3(const char *s)
{
    char buf[128];
    snprintf(buf, sizeof buf, "%s", s);
    json_t *a = json_array();
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        double v;
        if (parse_double(tok, &v) < 0) break;
        json_array_append_new(a, json_real(v));
    }
    if (json_array_size(a) != 3 || strlen(s) >= sizeof buf) {
        json_decref(a);
        return NULL;
    }
    return a;
}

/* Options after the command words that streams and force take. */
typedef struct {
    int csv, follow;
    long long count;
    double for_s, rate_hz, duration_s;
    const char *at;
} sub_opts;

/* Splits the words after the command word `cmd` into positional ones and the options in
 * `allowed` (names followed by a blank, e.g. "csv count "). */
static int sub_options(const char *cmd, int argc, char **argv, int *npos, char **pos, const char *allowed,
                       sub_opts *s, char *err, size_t errsz)
{
    *npos = 0;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (strncmp(a, "--", 2) != 0) {
            pos[(*npos)++] = argv[i];
            continue;
        }
        char key[32];
        snprintf(key, sizeof key, "%s ", a + 2);
        if (!strstr(allowed, key)) return bad(err, errsz, "%s does not take %s (see --help)", cmd, a);
        if (!strcmp(a, "--csv")) {
            s->csv = 1;
            continue;
        }
        if (!strcmp(a, "--follow")) {
            s->follow = 1;
            continue;
        }
        if (i + 1 >= argc) return bad(err, errsz, "%s needs a value", a);
        const char *v = argv[++i];
        double d = 0;
        int numeric = parse_double(v, &d) == 0;
        if (!strcmp(a, "--at")) s->at = v;
        else if (!strcmp(a, "--count") && parse_int(v, &s->count) == 0 && s->count > 0) continue;
        else if (!strcmp(a, "--for") && numeric && d > 0) s->for_s = d;
        else if (!strcmp(a, "--rate") && numeric && d > 0) s->rate_hz = d;
        else if (!strcmp(a, "--duration") && numeric && d >= 0) s->duration_s = d;
        else return bad(err, errsz, "%s needs a positive number, got \"%s\"", a, v);
    }
    return 0;
}

static void session_arg(ctl_cmd *c, const ctl_opts *o)
{
    if (o->session) json_object_set_new(c->args, "session", json_integer(o->session));
}

static int stream(ctl_cmd *c, const ctl_opts *o, const sub_opts *s, int view, const char *fields)
{
    c->op = "subscribe";
    c->view = view;
    c->count = s->count;
    c->for_s = s->for_s;
    c->csv = s->csv;
    json_object_set_new(c->args, "fields", json_pack("[s]", fields));
    if (s->rate_hz > 0) json_object_set_new(c->args, "rate_hz", json_real(s->rate_hz));
    session_arg(c, o);
    return 0;
}

static const struct {
    const char *word, *op;
    int view, takes_session;
} simple[] = {
    {"hello", "hello", CTL_VIEW_HELLO, 0},        {"ping", "ping", CTL_VIEW_GENERIC, 0},
    {"scenarios", "list_scenarios", CTL_VIEW_SCENARIOS, 0},
    {"sessions", "list_sessions", CTL_VIEW_SESSIONS, 0},
    {"start", "start", CTL_VIEW_GENERIC, 1},      {"pause", "pause", CTL_VIEW_GENERIC, 1},
    {"resume", "resume", CTL_VIEW_GENERIC, 1},    {"reset", "reset", CTL_VIEW_GENERIC, 1},
    {"snapshot", "snapshot", CTL_VIEW_GENERIC, 1},
};

static int build(int argc, char **argv, const ctl_opts *o, int stream_ok, ctl_cmd *c, char *err, size_t errsz)
{
    const char *w = argv[0];
    char *pos[16];
    int npos = 0;
    sub_opts s = {0};
    int nrest = argc - 1;
    char **rest = argv + 1;
    if (nrest > 16) return bad(err, errsz, "%s: too many arguments", w);
    for (size_t i = 0; i < sizeof simple / sizeof simple[0]; i++) {
        if (strcmp(w, simple[i].word) != 0) continue;
        if (nrest) return bad(err, errsz, "%s takes no arguments", w);
        c->op = simple[i].op;
        c->view = simple[i].view;
        if (simple[i].takes_session) session_arg(c, o);
        return 0;
    }
    if (!strcmp(w, "metrics")) {
        if (sub_options(w, nrest, rest, &npos, pos, "csv follow count for rate ", &s, err, errsz)) return -1;
        if (npos) return bad(err, errsz, "metrics takes options only, not \"%s\"", pos[0]);
        if (!s.follow && (s.count || s.for_s > 0 || s.rate_hz > 0))
            return bad(err, errsz, "--count, --for and --rate go with metrics --follow");
        if (s.follow && !stream_ok) return bad(err, errsz, "metrics --follow streams and cannot run here");
        if (s.follow) return stream(c, o, &s, CTL_VIEW_WATCH_METRICS, "metrics");
        c->op = "get_metrics";
        c->view = CTL_VIEW_METRICS;
        c->csv = s.csv;
        session_arg(c, o);
        return 0;
    }
    if (!strcmp(w, "watch")) {
        if (sub_options(w, nrest, rest, &npos, pos, "count for rate ", &s, err, errsz)) return -1;
        if (npos != 1 || (strcmp(pos[0], "events") && strcmp(pos[0], "frames")))
            return bad(err, errsz, "watch needs what to watch: watch events, or watch frames");
        if (!stream_ok) return bad(err, errsz, "watch streams and cannot run here");
        int frames = pos[0][0] == 'f';
        return stream(c, o, &s, frames ? CTL_VIEW_WATCH_FRAMES : CTL_VIEW_WATCH_EVENTS, frames ? "poses" : "metrics");
    }
    if (!strcmp(w, "force")) {
        s.duration_s = 0.1;
        if (sub_options(w, nrest, rest, &npos, pos, "at duration ", &s, err, errsz)) return -1;
        if (npos != 2) return bad(err, errsz, "force needs BODY FX,FY,FZ (newtons), e.g. force head 0,0,-2");
        json_t *force = vec3(pos[1]), *at = vec3(s.at ? s.at : "0,0,0");
        if (!force || !at) {
            json_decref(force);
            json_decref(at);
            return bad(err, errsz, "force: \"%s\" is not three numbers X,Y,Z", force ? s.at : pos[1]);
        }
        long long body;
        c->op = "apply_force";
        json_object_set_new(c->args, "body", parse_int(pos[0], &body) == 0 ? json_integer(body) : json_string(pos[0]));
        json_object_set_new(c->args, "point", at);
        json_object_set_new(c->args, "force", force);
        json_object_set_new(c->args, "duration", json_real(s.duration_s));
        session_arg(c, o);
        return 0;
    }
    for (int i = 0; i < nrest; i++)
        if (!strncmp(rest[i], "--", 2)) return bad(err, errsz, "%s does not take %s (see --help)", w, rest[i]);
    if (!strcmp(w, "load")) {
        if (nrest != 1) return bad(err, errsz, "load needs one scenario name, e.g. load neck-bench");
        size_t l = strlen(rest[0]);
        char name[256];
        if (l + 6 > sizeof name) return bad(err, errsz, "load: the scenario name is too long");
        snprintf(name, sizeof name, "%s%s", rest[0], l > 5 && !strcmp(rest[0] + l - 5, ".json") ? "" : ".json");
        c->op = "load_scenario";
        json_object_set_new(c->args, "scenario", json_string(name));
        session_arg(c, o);
        return 0;
    }
    if (!strcmp(w, "close")) {
        long long id = o->session;
        if (nrest > 1 || (nrest == 1 && (parse_int(rest[0], &id) < 0 || id < 1)))
            return bad(err, errsz, "close needs one session number, e.g. close 2");
        if (!id) return bad(err, errsz, "close needs a session number (close N or --session N)");
        c->op = "close_session";
        json_object_set_new(c->args, "session", json_integer(id));
        return 0;
    }
    if (!strcmp(w, "step") || !strcmp(w, "restore")) {
        long long n = 1;
        int restore = w[0] == 'r';
        if (nrest > 1 || (restore && nrest != 1) || (nrest == 1 && parse_int(rest[0], &n) < 0))
            return bad(err, errsz, restore ? "restore needs a snapshot slot number, e.g. restore 0"
                                           : "step takes one whole number of steps, e.g. step 100");
        c->op = restore ? "restore" : "step";
        json_object_set_new(c->args, restore ? "snapshot" : "n", json_integer(n));
        session_arg(c, o);
        return 0;
    }
    if (!strcmp(w, "set")) {
        double v;
        if (nrest != 2) return bad(err, errsz, "set needs PATH VALUE, e.g. set neck.k_flexion_nm_per_deg 0.02");
        if (parse_double(rest[1], &v) < 0) return bad(err, errsz, "set: VALUE must be a number, got \"%s\"", rest[1]);
        c->op = "set_param";
        json_object_set_new(c->args, "path", json_string(rest[0]));
        json_object_set_new(c->args, "value", json_real(v));
        session_arg(c, o);
        return 0;
    }
    if (!strcmp(w, "get")) {
        if (nrest != 1) return bad(err, errsz, "get needs one of: state, params, metrics, or a parameter path");
        const char *what = rest[0];
        c->op = !strcmp(what, "state") ? "get_state" : !strcmp(what, "metrics") ? "get_metrics" : "get_params";
        c->view = !strcmp(what, "state")     ? CTL_VIEW_STATE
                  : !strcmp(what, "metrics") ? CTL_VIEW_METRICS
                  : !strcmp(what, "params")  ? CTL_VIEW_PARAMS
                                             : CTL_VIEW_PARAM;
        if (c->view == CTL_VIEW_PARAM) c->param = what;
        session_arg(c, o);
        return 0;
    }
    if (!strcmp(w, "record")) {
        if (nrest != 1 || (strcmp(rest[0], "start") && strcmp(rest[0], "stop")))
            return bad(err, errsz, "record needs start or stop");
        c->op = rest[0][2] == 'a' ? "record_start" : "record_stop";
        session_arg(c, o);
        return 0;
    }
    if (!strcmp(w, "call")) {
        if (nrest < 1 || nrest > 2) return bad(err, errsz, "call needs OP and optionally ARGS as a JSON object");
        if (!ptp_op_find(rest[0])) return bad(err, errsz, "call: \"%s\" is not a partus.v1 op", rest[0]);
        if (!strcmp(rest[0], "subscribe") && !stream_ok)
            return bad(err, errsz, "call subscribe streams; use watch instead");
        c->op = ptp_op_find(rest[0])->name;
        if (nrest == 2) {
            json_error_t je;
            json_t *a = json_loads(rest[1], JSON_REJECT_DUPLICATES, &je);
            if (!json_is_object(a)) {
                json_decref(a);
                return bad(err, errsz, "call: ARGS must be a JSON object, e.g. '{\"n\": 10}'%s%s",
                           a ? "" : ": ", a ? "" : je.text);
            }
            json_object_update(c->args, a);
            json_decref(a);
        }
        if (!json_object_get(c->args, "session") && strcmp(c->op, "hello") && strcmp(c->op, "ping") &&
            strncmp(c->op, "list_", 5))
            session_arg(c, o);
        if (!strcmp(c->op, "subscribe")) c->view = CTL_VIEW_WATCH_EVENTS;
        return 0;
    }
    return bad(err, errsz, "unknown command \"%s\" (see --help)", w);
}

int ctl_build(int argc, char **argv, const ctl_opts *o, int stream_ok, ctl_cmd *c, char *err, size_t errsz)
{
    memset(c, 0, sizeof *c);
    if (argc < 1) return bad(err, errsz, "no command given (see --help)");
    c->args = json_object();
    if (build(argc, argv, o, stream_ok, c, err, errsz) == 0) return 0;
    ctl_cmd_free(c);
    return -1;
}

void ctl_cmd_free(ctl_cmd *c)
{
    json_decref(c->args);
    c->args = NULL;
}
