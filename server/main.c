/* partusd: the real-time simulation daemon.
 *   partusd [--config FILE] [--port N] [--scenario FILE] [--resume] [--replay FILE]
 * One network thread (this one, running libwebsockets) and one sim thread per session. */
#include "conn.h"
#include "record.h"
#include "stats.h"

#include <dirent.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

pd_stats pd_stat;
static volatile sig_atomic_t stopping;

static void on_signal(int sig)
{
    (void)sig;
    stopping = 1;
    /* writes to lws's wake-up pipe, which is safe here */
    if (pd.ctx) lws_cancel_service(pd.ctx);
}

static void usage(void)
{
    fprintf(stderr, "usage: partusd [--config FILE] [--port N] [--scenario FILE] [--resume] [--replay FILE]\n"
                    "  --config FILE    JSON configuration (protocol/SPEC.md, \"Server configuration\")\n"
                    "  --port N         listen port (overrides the config; 0 picks a free one)\n"
                    "  --scenario FILE  start a running session on this scenario (a name in scenario_dir)\n"
                    "  --resume         continue every session from its last checkpoint in state_dir\n"
                    "  --replay FILE    serve a recording to viewers instead of simulating\n");
}

/* Sessions from the checkpoints in state_dir; returns how many. */
static int resume_sessions(void)
{
    DIR *dir = opendir(pd.cfg.state_dir);
    int n = 0;
    for (struct dirent *e; dir && (e = readdir(dir));) {
        size_t l = strlen(e->d_name);
        if (strncmp(e->d_name, "session-", 8) != 0 || l < 6 || strcmp(e->d_name + l - 5, ".ckpt") != 0) continue;
        char path[1200], scenario[256], spath[1024], err[1400];
        unsigned id;
        int running;
        double scale;
        unsigned char *img;
        size_t len;
        snprintf(path, sizeof path, "%s/%s", pd.cfg.state_dir, e->d_name);
        if (pd_checkpoint_read(path, &id, scenario, sizeof scenario, spath, sizeof spath, &running, &scale, &img,
                               &len, err, sizeof err) < 0) {
            fprintf(stderr, "partusd: skipping %s\n", err);
            continue;
        }
        pd_session *s = pd_add_session(scenario, id, err, sizeof err);
        if (!s) {
            fprintf(stderr, "partusd: cannot resume %s: %s\n", path, err);
            free(img);
            continue;
        }
        snprintf(s->scenario_path, sizeof s->scenario_path, "%s", spath);
        s->resume_ckpt = img;
        s->resume_ckpt_len = len;
        s->resume_running = running;
        s->time_scale = scale;
        fprintf(stderr, "partusd: resuming session %u (%s) from %s\n", id, scenario, path);
        n++;
    }
    if (dir) closedir(dir);
    return n;
}

int main(int argc, char **argv)
{
    const char *config = NULL, *scenario = NULL, *replay = NULL;
    int port = -1, resume = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--config") && i + 1 < argc) config = argv[++i];
        else if (!strcmp(argv[i], "--port") && i + 1 < argc) port = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--scenario") && i + 1 < argc) scenario = argv[++i];
        else if (!strcmp(argv[i], "--replay") && i + 1 < argc) replay = argv[++i];
        else if (!strcmp(argv[i], "--resume")) resume = 1;
        else {
            usage();
            return 2;
        }
    }
    char err[2048];
    pd_config_defaults(&pd.cfg);
    if (config && pd_config_load(&pd.cfg, config, err, sizeof err) < 0) {
        fprintf(stderr, "partusd: %s\n", err);
        return 2;
    }
    if (port >= 0) pd.cfg.port = port;
    if (pd.cfg.state_dir[0]) mkdir(pd.cfg.state_dir, 0755);
    /* a scenario given as a path: its directory becomes the scenario directory */
    const char *slash = scenario ? strrchr(scenario, '/') : NULL;
    if (slash) {
        snprintf(pd.cfg.scenario_dir, sizeof pd.cfg.scenario_dir, "%.*s", (int)(slash - scenario), scenario);
        scenario = slash + 1;
    }
    lws_set_log_level(LLL_ERR | LLL_WARN, NULL);
    signal(SIGPIPE, SIG_IGN);
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);

    static struct lws_protocols protocols[3];
    protocols[0] = (struct lws_protocols){"http", pd_http_callback, 0, 0, 0, NULL, 0};
    protocols[0].per_session_data_size = pd_http_pss_size;
    protocols[1] = (struct lws_protocols){PTP_SUBPROTOCOL, pd_ws_callback, sizeof(pd_conn), 4096, 0, NULL, 0};
    static const struct lws_http_mount m_api = {.mountpoint = "/api", .origin = "http",
                                                .origin_protocol = LWSMPRO_CALLBACK, .mountpoint_len = 4};
    static const struct lws_http_mount m_metrics = {.mount_next = &m_api, .mountpoint = "/metrics", .origin = "http",
                                                    .origin_protocol = LWSMPRO_CALLBACK, .mountpoint_len = 8};
    static const struct lws_http_mount m_health = {.mount_next = &m_metrics, .mountpoint = "/healthz",
                                                   .origin = "http", .origin_protocol = LWSMPRO_CALLBACK,
                                                   .mountpoint_len = 8};
    static struct lws_http_mount m_files = {.mount_next = &m_health, .mountpoint = "/", .def = "index.html",
                                            .origin_protocol = LWSMPRO_FILE, .mountpoint_len = 1};
    m_files.origin = pd.cfg.web_root;
    static const uint32_t retry[] = {1000};
    static const lws_retry_bo_t retry_policy = {.retry_ms_table = retry, .retry_ms_table_count = 1,
                                                .secs_since_valid_ping = 30, .secs_since_valid_hangup = 60};
    struct lws_context_creation_info info;
    memset(&info, 0, sizeof info);
    info.port = pd.cfg.port;
    info.iface = pd.cfg.bind[0] ? pd.cfg.bind : NULL;
    info.protocols = protocols;
    info.mounts = &m_files;
    info.retry_and_idle_policy = &retry_policy;
    info.options = LWS_SERVER_OPTION_VALIDATE_UTF8;
    info.vhost_name = "partusd";
    pd.started = pd_now();
    pd.ctx = lws_create_context(&info);
    if (!pd.ctx) {
        fprintf(stderr, "partusd: cannot listen on port %d\n", pd.cfg.port);
        return 1;
    }
    struct lws_vhost *vh = lws_get_vhost_by_name(pd.ctx, "partusd");
    int listen_port = vh ? lws_get_vhost_listen_port(vh) : pd.cfg.port;

    int nstart = 0;
    if (replay) {
        pd_session *s = pd_add_session("replay", 0, err, sizeof err);
        if (s) {
            snprintf(s->replay_path, sizeof s->replay_path, "%s", replay);
            snprintf(s->scenario, sizeof s->scenario, "replay:%s", strrchr(replay, '/') ? strrchr(replay, '/') + 1 : replay);
            nstart = 1;
        }
    } else {
        if (resume && pd.cfg.state_dir[0]) nstart = resume_sessions();
        if (!nstart && scenario) {
            pd_session *s = pd_add_session(scenario, 0, err, sizeof err);
            if (s) {
                s->resume_running = 1;
                nstart = 1;
            }
        }
    }
    int rc = 0;
    for (int i = 0; i < pd.nsessions; i++)
        if (pd_session_start(pd.sessions[i]) < 0) {
            fprintf(stderr, "partusd: cannot start a thread for session %u\n", pd.sessions[i]->id);
            rc = 1;
            stopping = 1;
        }
    printf("partusd %s listening on http://%s:%d/ (WebSocket subprotocol %s)\n", pt_version(),
           pd.cfg.bind[0] ? pd.cfg.bind : "127.0.0.1", listen_port, PTP_SUBPROTOCOL);
    fflush(stdout);

    while (!stopping)
        if (lws_service(pd.ctx, 0) < 0) break;

    for (int i = 0; i < pd.nsessions; i++) pd_session_stop(pd.sessions[i]);
    for (int i = 0; i < pd.nsessions; i++) {
        pd_record_close(pd.sessions[i]->rec);
        pd.sessions[i]->rec = NULL;
    }
    lws_context_destroy(pd.ctx);
    for (int i = 0; i < pd.nsessions; i++) pd_session_free(pd.sessions[i]);
    pd_config_free(&pd.cfg);
    fprintf(stderr, "partusd: stopped\n");
    return rc;
}
