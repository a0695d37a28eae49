/* Configuration file reading and token lookup. */
#include "config.h"

#include "partus/proto_cmd.h"

#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void pd_config_defaults(pd_config *c)
{
    memset(c, 0, sizeof *c);
    c->port = 8080;
    snprintf(c->web_root, sizeof c->web_root, "web/dist");
    snprintf(c->scenario_dir, sizeof c->scenario_dir, "assets/scenarios");
    snprintf(c->record_dir, sizeof c->record_dir, "recordings");
    c->checkpoint_s = 10;
    c->frame_rate_hz = 30;
    c->zlib_level = 6;
    c->max_message_bytes = PTP_MAX_TEXT;
    c->commands_per_s = 50;
    c->commands_burst = 100;
    c->max_connections = 1000;
    c->max_sessions = 8;
    c->slow_viewer_frames = 150;
    c->max_queued_messages = 512;
    c->socket_send_buffer = 262144;
    c->anonymous_role = PTP_ROLE_VIEWER;
    pd_haptic_config_defaults(&c->haptic);
}

static int str(json_t *o, const char *key, char *dst, size_t n, char *err, size_t errsz)
{
    json_t *v = json_object_get(o, key);
    if (!v) return 0;
    if (!json_is_string(v) || json_string_length(v) >= n) {
        snprintf(err, errsz, "config: \"%s\" must be a string shorter than %zu characters", key, n);
        return -1;
    }
    snprintf(dst, n, "%s", json_string_value(v));
    return 0;
}

/* Keys of o (the section named by prefix: "" or "limits.") must be in the NULL-terminated list. */
static int known_keys(json_t *o, const char *prefix, const char *const *known, char *err, size_t errsz)
{
    const char *key;
    json_t *v;
    json_object_foreach(o, key, v) {
        const char *const *k = known;
        while (*k && strcmp(*k, key) != 0) k++;
        if (!*k) {
            snprintf(err, errsz, "config: %s%.64s: unknown key", prefix, key);
            return -1;
        }
    }
    return 0;
}

static int num(json_t *o, const char *prefix, const char *key, double min, double max, double *dst, char *err,
               size_t errsz)
{
    json_t *v = json_object_get(o, key);
    if (!v) return 0;
    if (!json_is_number(v) || !(json_number_value(v) >= min && json_number_value(v) <= max)) {
        snprintf(err, errsz, "config: \"%s%s\" must be a number in [%g, %g]", prefix, key, min, max);
        return -1;
    }
    *dst = json_number_value(v);
    return 0;
}

static int integer(json_t *o, const char *prefix, const char *key, double min, double max, int *dst, char *err,
                   size_t errsz)
{
    double d = *dst;
    json_t *v = json_object_get(o, key);
    if (v && !json_is_integer(v)) {
        snprintf(err, errsz, "config: \"%s%s\" must be an integer", prefix, key);
        return -1;
    }
    if (num(o, prefix, key, min, max, &d, err, errsz) < 0) return -1;
    *dst = (int)d;
    return 0;
}

static int tokens(pd_config *c, json_t *arr, char *err, size_t errsz)
{
    if (!arr) return 0;
    if (!json_is_array(arr)) {
        snprintf(err, errsz, "config: \"tokens\" must be an array of {\"token\", \"role\"}");
        return -1;
    }
    c->tokens = calloc(json_array_size(arr) + 1, sizeof *c->tokens);
    size_t i;
    json_t *t;
    json_array_foreach(arr, i, t) {
        const char *tok = json_string_value(json_object_get(t, "token"));
        const char *role = json_string_value(json_object_get(t, "role"));
        if (!tok || strlen(tok) < 8 || strlen(tok) >= sizeof c->tokens[0].token || !role || !ptp_role_parse(role)) {
            snprintf(err, errsz, "config: tokens[%zu] needs \"token\" (8 to 127 characters) and \"role\" "
                     "(viewer, instructor, bridge or script)", i);
            return -1;
        }
        snprintf(c->tokens[c->ntokens].token, sizeof c->tokens[0].token, "%s", tok);
        c->tokens[c->ntokens++].role = ptp_role_parse(role);
    }
    return 0;
}

int pd_config_load(pd_config *c, const char *path, char *err, size_t errsz)
{
    json_error_t je;
    json_t *o = json_load_file(path, JSON_REJECT_DUPLICATES, &je);
    if (!o || !json_is_object(o)) {
        snprintf(err, errsz, "config %s: %s (line %d)", path, o ? "not a JSON object" : je.text, je.line);
        json_decref(o);
        return -1;
    }
    static const char *const known[] = {"port", "bind", "web_root", "scenario_dir", "state_dir", "record_dir",
        "record_all", "checkpoint_s", "frame_rate_hz", "zlib_level", "limits", "anonymous_role", "tokens", "haptic", NULL};
    static const char *const known_limits[] = {"max_message_bytes", "commands_per_s", "commands_burst",
        "max_connections", "max_sessions", "slow_viewer_frames", "max_queued_messages", "socket_send_buffer", NULL};
    json_t *limits = json_object_get(o, "limits");
    int rc = -1;
    if (known_keys(o, "", known, err, errsz) < 0) goto done;
    if (limits && !json_is_object(limits)) {
        snprintf(err, errsz, "config: \"limits\" must be an object");
        goto done;
    }
    if (limits && known_keys(limits, "limits.", known_limits, err, errsz) < 0) goto done;
    double mmb = (double)c->max_message_bytes;
    json_t *anon = json_object_get(o, "anonymous_role");
    if (integer(o, "", "port", 0, 65535, &c->port, err, errsz) || str(o, "bind", c->bind, sizeof c->bind, err, errsz) ||
        str(o, "web_root", c->web_root, sizeof c->web_root, err, errsz) ||
        str(o, "scenario_dir", c->scenario_dir, sizeof c->scenario_dir, err, errsz) ||
        str(o, "state_dir", c->state_dir, sizeof c->state_dir, err, errsz) ||
        str(o, "record_dir", c->record_dir, sizeof c->record_dir, err, errsz) ||
        num(o, "", "checkpoint_s", 0, 86400, &c->checkpoint_s, err, errsz) ||
        num(o, "", "frame_rate_hz", 1, 240, &c->frame_rate_hz, err, errsz) ||
        integer(o, "", "zlib_level", 0, 9, &c->zlib_level, err, errsz) ||
        num(limits, "limits.", "max_message_bytes", 1024, 16 << 20, &mmb, err, errsz) ||
        num(limits, "limits.", "commands_per_s", 0.1, 1e6, &c->commands_per_s, err, errsz) ||
        num(limits, "limits.", "commands_burst", 1, 1e6, &c->commands_burst, err, errsz) ||
        integer(limits, "limits.", "max_connections", 1, 100000, &c->max_connections, err, errsz) ||
        integer(limits, "limits.", "max_sessions", 1, 1024, &c->max_sessions, err, errsz) ||
        integer(limits, "limits.", "slow_viewer_frames", 1, 1000000, &c->slow_viewer_frames, err, errsz) ||
        integer(limits, "limits.", "max_queued_messages", 1, 1000000, &c->max_queued_messages, err, errsz) ||
        integer(limits, "limits.", "socket_send_buffer", 4096, 64 << 20, &c->socket_send_buffer, err, errsz) ||
        tokens(c, json_object_get(o, "tokens"), err, errsz) ||
        pd_haptic_config_parse(&c->haptic, json_object_get(o, "haptic"), err, errsz))
        goto done;
    json_t *rec = json_object_get(o, "record_all");
    if (rec && !json_is_boolean(rec)) {
        snprintf(err, errsz, "config: \"record_all\" must be true or false");
        goto done;
    }
    c->record_all = json_is_true(rec);
    if (anon) {
        if (json_is_null(anon)) c->anonymous_role = 0;
        else if (!json_is_string(anon) || !ptp_role_parse(json_string_value(anon))) {
            snprintf(err, errsz, "config: \"anonymous_role\" must be null or a role name");
            goto done;
        } else c->anonymous_role = ptp_role_parse(json_string_value(anon));
    }
    c->max_message_bytes = (size_t)mmb;
    rc = 0;
done:
    json_decref(o);
    return rc;
}

int pd_config_role(const pd_config *c, const char *token)
{
    size_t n = strlen(token);
    int role = 0;
    /* compare every byte of every token so the time taken does not reveal a prefix */
    for (int i = 0; i < c->ntokens; i++) {
        const char *t = c->tokens[i].token;
        size_t tn = strlen(t);
        unsigned diff = (unsigned)(tn != n);
        for (size_t k = 0; k < tn; k++) diff |= (unsigned char)t[k] ^ (unsigned char)(k < n ? token[k] : 0);
        if (!diff) role = c->tokens[i].role;
    }
    return role;
}

void pd_config_free(pd_config *c)
{
    free(c->tokens);
    c->tokens = NULL;
    c->ntokens = 0;
}
