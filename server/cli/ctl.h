/* partusctl: command-line client of partusd over partus.v1 (see server/cli/README.md).
 * Shared types of the command-line parser, the request builder, the printers and the runner. */
#ifndef PARTUSCTL_H
#define PARTUSCTL_H

#include "conn.h"

#include <jansson.h>
#include <stdio.h>

/* Exit statuses (partusctl --help lists them). */
enum {
    CTL_EXIT_OK = 0,
    CTL_EXIT_REFUSED = 1, /* the server answered with an error (JSON lines: any reply did) */
    CTL_EXIT_USAGE = 2,   /* bad command line or bad input, nothing was sent */
    CTL_EXIT_CONN = 3,    /* cannot connect, connection lost, or no reply in time */
    CTL_EXIT_AUTH = 4,    /* the token was refused, or its role may not do this */
};

typedef struct {
    const char *url, *token, *ca_file;
    char token_buf[256];
    int insecure, json, jsonl, events;
    long long session;   /* 0 = the server's default session */
    double timeout_s;
} ctl_opts;

/* How a result is printed. */
enum { CTL_VIEW_GENERIC, CTL_VIEW_HELLO, CTL_VIEW_STATE, CTL_VIEW_PARAMS, CTL_VIEW_PARAM, CTL_VIEW_METRICS,
       CTL_VIEW_SESSIONS, CTL_VIEW_SCENARIOS, CTL_VIEW_WATCH_EVENTS, CTL_VIEW_WATCH_FRAMES,
       CTL_VIEW_WATCH_METRICS };

typedef struct {
    const char *op;     /* a partus.v1 op name */
    json_t *args;       /* owned */
    int view;
    const char *param;  /* CTL_VIEW_PARAM: the parameter picked out of get_params */
    int csv;
    long long count;    /* streams: items before stopping, 0 = no limit */
    double for_s;       /* streams: seconds before stopping, 0 = no limit */
} ctl_cmd;

/* Global options (anywhere before the command words). Returns the index of the first command
 * word, or -1 with a message in err. Fills defaults from PARTUS_URL / PARTUS_TOKEN. */
int ctl_parse_opts(int argc, char **argv, ctl_opts *o, char *err, size_t errsz);
/* Command words to a request. 0, or -1 with a message in err. stream_ok = 0 refuses the
 * streaming commands (watch, metrics --follow), as JSON-lines mode does. */
int ctl_build(int argc, char **argv, const ctl_opts *o, int stream_ok, ctl_cmd *c, char *err, size_t errsz);
void ctl_cmd_free(ctl_cmd *c);
void ctl_usage(FILE *f);

/* Server error codes in plain words, and the exit status an error code maps to. */
const char *ctl_err_words(const char *code);
int ctl_err_exit(const char *code);

/* Printers: a successful reply's result, a pushed event, a decoded frame. */
void ctl_show(const ctl_cmd *c, const ctl_opts *o, json_t *result, FILE *f);
void ctl_show_event(const ctl_opts *o, json_t *event, FILE *f);
/* names: the metric names of the scene event (may be NULL). */
void ctl_show_frame(const ctl_cmd *c, const ctl_opts *o, const ctl_msg *m, json_t *names, long long nframe, FILE *f);

/* Connects and says hello with the token; prints the reason and returns an exit status on failure. */
int ctl_open(const ctl_opts *o, json_t **hello);
/* Sends one request and waits for its reply (retrying while rate limited). Returns the reply
 * object, or NULL with the reason in err when the connection failed or timed out. */
json_t *ctl_call(const ctl_opts *o, const char *op, json_t *args, char *err, size_t errsz);
/* The library's envelope check of a request before it leaves: a ptp_err, 0 when it is valid. */
int ctl_check(json_t *request, char *err, size_t errsz);
/* Sends a request object {"id","op","args"} and waits for its reply; pushed events that come
 * first are printed to `events` (NULL: dropped), frames are dropped. */
json_t *ctl_call_request(const ctl_opts *o, json_t *request, FILE *events, char *err, size_t errsz);
/* Prints "partusctl: WHAT refused: <plain words> (code): message"; returns the exit status. */
int ctl_report(const char *what, json_t *reply);
int ctl_run_command(const ctl_opts *o, ctl_cmd *c);
int ctl_run_jsonl(const ctl_opts *o, FILE *in, FILE *out);

#endif
