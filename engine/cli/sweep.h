/* partus sweep, shared by its parts: the sweep file as read (sweep.c), one case run or searched
 * (sweep_case.c) and the plot of a search's results (sweep_plot.c). */
#ifndef PARTUS_CLI_SWEEP_H
#define PARTUS_CLI_SWEEP_H

#include <jansson.h>

#define SWEEP_MAX_KEYS 16

/* The optional "search": per case, the smallest value of one runtime parameter for which an
 * event happens within the duration, found by bisection between from and to. It assumes the
 * event is reached for every value above the smallest, as for a larger expulsion force. */
typedef struct {
    int on;
    char param[96];   /* runtime parameter path, e.g. expulsion.peak_max_n */
    double from, to;  /* the bracket searched */
    double resolution;
    int event;        /* PT_EV_* */
} sweep_search;

typedef struct {
    char scenario[1024]; /* resolved path */
    char out[1024];
    double duration;
    int nkeys;
    char key[SWEEP_MAX_KEYS][96];
    int ncases;
    json_t *cases;       /* array of objects key -> number */
    sweep_search search;
} sweep;

/* Runs case index (a search when the sweep has one) and writes out/case-NNNNNN.json.
 * Returns 0, or -1 with the reason on stderr. */
int sweep_run_case(const sweep *s, int index);

/* The searched minimum of every case against the first key, one line per value of the others;
 * a case whose event was not reached at the top of the bracket is marked at it. Returns 0, or
 * -1 when the file cannot be written. */
int sweep_plot_search(const char *path, const sweep *s, json_t *results);

#endif
