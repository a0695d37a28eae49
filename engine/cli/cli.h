/* The headless runner `partus`: one function per subcommand. */
#ifndef PARTUS_CLI_H
#define PARTUS_CLI_H

int cli_run(int argc, char **argv);
int cli_check(int argc, char **argv);
int cli_sweep(int argc, char **argv);

/* mkdir -p: 0, or -1 with errno set. */
int cli_make_dirs(const char *path);

#endif
