/* partusctl: command-line client of partusd over partus.v1.
 *   partusctl [--url URL] [--token T] [--session N] [--json] COMMAND [ARGS...]
 *   partusctl [--url URL] [--token T] --jsonl < requests      (partusctl --help for all) */
#include "ctl.h"

#include <signal.h>
#include <string.h>

static void on_signal(int sig)
{
    (void)sig;
    ctl_interrupt();
}

int main(int argc, char **argv)
{
    ctl_opts o;
    char err[600];
    int first = ctl_parse_opts(argc, argv, &o, err, sizeof err);
    if (first < 0) {
        fprintf(stderr, "partusctl: %s\n", err);
        return CTL_EXIT_USAGE;
    }
    ctl_cmd c = {0};
    if (!o.jsonl && ctl_build(argc - first, argv + first, &o, 1, &c, err, sizeof err) < 0) {
        fprintf(stderr, "partusctl: %s\n", err);
        return CTL_EXIT_USAGE;
    }
    signal(SIGPIPE, SIG_IGN);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    int rc = o.jsonl ? ctl_run_jsonl(&o, stdin, stdout) : ctl_run_command(&o, &c);
    ctl_cmd_free(&c);
    ctl_close();
    fflush(stdout);
    return rc;
}
