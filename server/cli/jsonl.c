/* JSON-lines mode: one request per input line, either a partus.v1 request object
 * ({"op", "args"}, "id" optional) or command words as on the command line ("set PATH VALUE");
 * one reply per output line, in input order. Blank lines and lines starting with # are skipped. */
#include "ctl.h"

#include "partus/proto_cmd.h"

#include <stdlib.h>
#include <string.h>

#define MAX_WORDS 16

/* Splits on blanks; '...' and "..." group words (backslash escapes inside "..."). */
static int split(char *s, char **words, char *err, size_t errsz)
{
    int n = 0;
    char *out = s;
    while (*s) {
        while (*s == ' ' || *s == '\t') s++;
        if (!*s) break;
        if (n == MAX_WORDS) {
            snprintf(err, errsz, "more than %d words", MAX_WORDS);
            return -1;
        }
        words[n++] = out;
        while (*s && *s != ' ' && *s != '\t') {
            char q = *s;
            if (q != '\'' && q != '"') {
                *out++ = *s++;
                continue;
            }
            for (s++; *s && *s != q; s++) {
                if (q == '"' && *s == '\\' && s[1]) s++;
                *out++ = *s;
            }
            if (*s != q) {
                snprintf(err, errsz, "unterminated %c quote", q);
                return -1;
            }
            s++;
        }
        if (*s) s++;
        *out++ = 0;
    }
    return n;
}

static void print_line(FILE *out, char *text)
{
    fprintf(out, "%s\n", text ? text : "{}");
    fflush(out);
    free(text);
}

/* The request of one line, or NULL with a local error reply printed. */
static json_t *request_of(const ctl_opts *o, char *line, long long lineno, ctl_cmd *c, FILE *out)
{
    char err[600];
    json_t *id = json_integer(lineno);
    json_t *req = NULL;
    if (line[0] == '{') {
        json_error_t je;
        req = json_loads(line, JSON_REJECT_DUPLICATES, &je);
        if (!json_is_object(req)) {
            snprintf(err, sizeof err, "line %lld: %s", lineno, req ? "a request is a JSON object" : je.text);
            print_line(out, ptp_reply_error(id, req ? PTP_ERR_BAD_REQUEST : PTP_ERR_BAD_JSON, err));
            json_decref(req);
            json_decref(id);
            return NULL;
        }
        if (!json_object_get(req, "id")) json_object_set(req, "id", id);
    } else {
        char *words[MAX_WORDS];
        int n = split(line, words, err, sizeof err);
        if (n > 0 && ctl_build(n, words, o, 0, c, err, sizeof err) == 0)
            req = json_pack("{s:O,s:s,s:O}", "id", id, "op", c->op, "args", c->args);
        else print_line(out, ptp_reply_error(id, PTP_ERR_BAD_REQUEST, err));
    }
    json_decref(id);
    return req;
}

/* `get PATH` in words: the reply's result becomes that one parameter. */
static void narrow_to_param(const ctl_cmd *c, json_t *reply)
{
    json_t *result = json_object_get(reply, "result");
    size_t i;
    json_t *p;
    json_array_foreach(json_object_get(result, "params"), i, p)
        if (!strcmp(json_string_value(json_object_get(p, "path")), c->param)) {
            json_object_set(reply, "result", p);
            return;
        }
    char msg[200];
    snprintf(msg, sizeof msg, "\"%.100s\" is not a parameter of this session (see get params)", c->param);
    json_object_del(reply, "result");
    json_object_set_new(reply, "ok", json_false());
    json_object_set_new(reply, "error", json_pack("{s:s,s:s}", "code", ptp_err_name(PTP_ERR_NOT_FOUND), "message", msg));
}

int ctl_run_jsonl(const ctl_opts *opts, FILE *in, FILE *out)
{
    ctl_opts jo = *opts;
    const ctl_opts *o = &jo;
    jo.json = 1; /* events too are printed as JSON lines */
    int rc = ctl_open(o, NULL);
    if (rc != CTL_EXIT_OK) return rc;
    char *line = NULL;
    size_t cap = 0;
    long long lineno = 0;
    int failed = 0;
    for (ssize_t len; (len = getline(&line, &cap, in)) >= 0;) {
        lineno++;
        while (len > 0 && (line[len - 1] == '\n' || line[len - 1] == '\r')) line[--len] = 0;
        char *s = line + strspn(line, " \t");
        if (!*s || *s == '#') continue;
        ctl_cmd c = {0};
        json_t *req = request_of(o, s, lineno, &c, out);
        if (!req) {
            failed = 1;
            ctl_cmd_free(&c);
            continue;
        }
        char err[600];
        int bad = ctl_check(req, err, sizeof err);
        json_t *reply = bad ? NULL : ctl_call_request(o, req, o->events ? out : NULL, err, sizeof err);
        if (bad) {
            /* refused by the envelope check before sending: answered as the server would */
            json_t *id = json_object_get(req, "id");
            print_line(out, ptp_reply_error(json_is_integer(id) || json_is_string(id) ? id : NULL, (ptp_err)bad, err));
            failed = 1;
        } else if (!reply) {
            fprintf(stderr, "partusctl: line %lld: %s\n", lineno, err);
            json_decref(req);
            ctl_cmd_free(&c);
            rc = CTL_EXIT_CONN;
            break;
        } else {
            if (c.view == CTL_VIEW_PARAM && json_is_true(json_object_get(reply, "ok"))) narrow_to_param(&c, reply);
            if (!json_is_true(json_object_get(reply, "ok"))) failed = 1;
            print_line(out, json_dumps(reply, JSON_COMPACT));
            json_decref(reply);
        }
        json_decref(req);
        ctl_cmd_free(&c);
    }
    free(line);
    return rc != CTL_EXIT_OK ? rc : failed ? CTL_EXIT_REFUSED : CTL_EXIT_OK;
}
