/* partusd configuration: a JSON file (see protocol/SPEC.md, "Server configuration") with
 * defaults for everything; command-line options override the port and the scenario. */
#ifndef PARTUSD_CONFIG_H
#define PARTUSD_CONFIG_H

#include <stddef.h>

typedef struct {
    char token[128];
    int role;                 /* PTP_ROLE_* */
} pd_token;

typedef struct {
    int port;
    char bind[64];            /* interface address; "" = all */
    char web_root[512];       /* served at / */
    char scenario_dir[512];   /* list_scenarios / load_scenario look here */
    char state_dir[512];      /* checkpoints; "" = none */
    char record_dir[512];     /* recordings */
    int record_all;           /* record every session from its start */
    double checkpoint_s;      /* wall seconds between checkpoints; 0 = none */
    double frame_rate_hz;     /* frames a session publishes per wall second */
    int zlib_level;           /* 0..9 */
    size_t max_message_bytes; /* incoming message cap, close 1009 beyond */
    double commands_per_s;    /* sustained rate per client */
    double commands_burst;    /* bucket size */
    int max_connections;
    int max_sessions;
    int slow_viewer_frames;   /* consecutive skipped frames before a viewer is dropped */
    int max_queued_messages;  /* text messages waiting for one client before it is dropped */
    int socket_send_buffer;   /* SO_SNDBUF of each WebSocket, bytes: bounds what a stalled client holds */
    int anonymous_role;       /* role of a connection without a token; 0 = token required */
    pd_token *tokens;
    int ntokens;
} pd_config;

void pd_config_defaults(pd_config *c);
/* Reads a JSON config file over the defaults. 0, or -1 with a message naming the key. */
int pd_config_load(pd_config *c, const char *path, char *err, size_t errsz);
/* Role of a token (PTP_ROLE_*), or 0. */
int pd_config_role(const pd_config *c, const char *token);
void pd_config_free(pd_config *c);

#endif
