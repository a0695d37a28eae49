/* Global options of partusctl, the token sources (option, file, environment) and --help. */
#include "ctl.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

void ctl_usage(FILE *f)
{
    fprintf(f,
            "usage: partusctl [OPTIONS] COMMAND [ARGS...]\n"
            "       partusctl [OPTIONS] --jsonl < requests\n"
            "\n"
            "options:\n"
            "  --url URL          ws://HOST:PORT/ or wss://HOST/ (default $PARTUS_URL, else ws://127.0.0.1:8080/)\n"
            "  --token T          token of a role in the server's configuration (default $PARTUS_TOKEN)\n"
            "  --token-file FILE  read the token from the first line of FILE (keeps it out of ps)\n"
            "  --session N        the session to address (default: the server's first session)\n"
            "  --timeout S        seconds to wait for the connection and for each reply (default 30)\n"
            "  --json             print replies, events and frames as JSON, one per line\n"
            "  --ca FILE          PEM certificates to verify a wss:// server with\n"
            "  --insecure         wss:// without verifying the server's certificate\n"
            "  --jsonl            read one request per line from standard input, print one reply per line\n"
            "  --events           with --jsonl: also print pushed events, one per line\n"
            "\n"
            "commands:\n"
            "  hello                          role, allowed ops, sessions and limits\n"
            "  ping                           server uptime\n"
            "  scenarios | sessions           list scenario files / running sessions\n"
            "  load NAME                      new session on scenario NAME (.json optional);\n"
            "                                 with --session N: replace session N's scenario\n"
            "  close [N]                      close session N (or --session)\n"
            "  start | pause | resume | reset run, hold, continue, back to the initial state\n"
            "  step [N]                       N steps (default 1) of a paused session\n"
            "  set PATH VALUE                 set a parameter (see get params), or time_scale\n"
            "  get state|params|metrics|PATH  state, parameter table, metrics, one parameter\n"
            "  metrics [--csv] [--follow] [--count N] [--for S] [--rate HZ]\n"
            "                                 metrics now, or one row per frame with --follow\n"
            "  watch events|frames [--count N] [--for S] [--rate HZ]\n"
            "                                 print pushed events or frames until stopped\n"
            "  force BODY FX,FY,FZ [--at X,Y,Z] [--duration S]\n"
            "                                 push a body: force in N, world frame, at the world point\n"
            "                                 X,Y,Z in m (default 0,0,0), for S seconds (default 0.1)\n"
            "  snapshot | restore K           keep the state in a slot / go back to slot K\n"
            "  record start|stop              record the session to the server's record_dir\n"
            "  call OP [ARGS-JSON]            any partus.v1 op with its arguments as a JSON object\n"
            "\n"
            "exit status: 0 done; 1 the server refused (its code and message are printed);\n"
            "  2 bad command line or input; 3 cannot connect, connection lost or no reply in time;\n"
            "  4 token refused or its role may not do this.\n");
}

static int read_token_file(ctl_opts *o, const char *path, char *err, size_t errsz)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errsz, "--token-file %s: %s", path, strerror(errno));
        return -1;
    }
    int ok = fgets(o->token_buf, sizeof o->token_buf, f) != NULL;
    fclose(f);
    o->token_buf[strcspn(o->token_buf, "\r\n")] = 0;
    if (!ok || !o->token_buf[0]) {
        snprintf(err, errsz, "--token-file %s: the first line is empty", path);
        return -1;
    }
    o->token = o->token_buf;
    return 0;
}

static int number(const char *opt, const char *s, double min, double max, double *out, char *err, size_t errsz)
{
    char *end;
    errno = 0;
    double v = s ? strtod(s, &end) : 0;
    if (!s || end == s || *end || errno || !(v >= min && v <= max)) {
        snprintf(err, errsz, "%s needs a number from %g to %g, got \"%s\"", opt, min, max, s ? s : "");
        return -1;
    }
    *out = v;
    return 0;
}

int ctl_parse_opts(int argc, char **argv, ctl_opts *o, char *err, size_t errsz)
{
    memset(o, 0, sizeof *o);
    o->url = getenv("PARTUS_URL");
    if (!o->url || !o->url[0]) o->url = "ws://127.0.0.1:8080/";
    o->token = getenv("PARTUS_TOKEN");
    if (o->token && !o->token[0]) o->token = NULL;
    o->timeout_s = 30;
    int i = 1;
    for (; i < argc && strncmp(argv[i], "--", 2) == 0; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        double d;
        if (!strcmp(a, "--")) {
            i++;
            break;
        }
        if (!strcmp(a, "--json")) o->json = 1;
        else if (!strcmp(a, "--jsonl")) o->jsonl = 1;
        else if (!strcmp(a, "--events")) o->events = 1;
        else if (!strcmp(a, "--insecure")) o->insecure = 1;
        else if (!strcmp(a, "--help")) {
            ctl_usage(stdout);
            exit(0);
        } else if (!v) {
            snprintf(err, errsz, "unknown option %s, or it needs a value (see --help)", a);
            return -1;
        } else if (!strcmp(a, "--url")) o->url = argv[++i];
        else if (!strcmp(a, "--token")) o->token = argv[++i];
        else if (!strcmp(a, "--ca")) o->ca_file = argv[++i];
        else if (!strcmp(a, "--token-file")) {
            if (read_token_file(o, argv[++i], err, errsz) < 0) return -1;
        } else if (!strcmp(a, "--timeout")) {
            if (number(a, argv[++i], 0.01, 86400, &o->timeout_s, err, errsz) < 0) return -1;
        } else if (!strcmp(a, "--session")) {
            if (number(a, argv[++i], 1, 4294967295.0, &d, err, errsz) < 0) return -1;
            if (d != (double)(long long)d) {
                snprintf(err, errsz, "--session needs a whole number, got \"%s\"", argv[i]);
                return -1;
            }
            o->session = (long long)d;
        } else {
            snprintf(err, errsz, "unknown option %s (see --help)", a);
            return -1;
        }
    }
    if (o->events && !o->jsonl) {
        snprintf(err, errsz, "--events goes with --jsonl");
        return -1;
    }
    if (o->jsonl && i < argc) {
        snprintf(err, errsz, "--jsonl reads its commands from standard input, not from \"%s\"", argv[i]);
        return -1;
    }
    if (!o->jsonl && i >= argc) {
        snprintf(err, errsz, "no command given (see --help)");
        return -1;
    }
    return i;
}
