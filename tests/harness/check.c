#include "check.h"

#include <stdarg.h>
#include <string.h>

static int failures_in_case;
static const char *current_suite;
static const char *current_case;

void check_fail(const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stdout, "  %s:%d: ", file, line);
    vfprintf(stdout, fmt, ap);
    fputc('\n', stdout);
    va_end(ap);
    fflush(stdout);
    failures_in_case++;
}

int check_failures(void) { return failures_in_case; }

static int selected(const char *name, int argc, char **argv)
{
    if (argc <= 1) return 1;
    for (int i = 1; i < argc; i++)
        if (strcmp(argv[i], name) == 0) return 1;
    return 0;
}

/* "--list" prints the case names, one per line; any other arguments name the cases to run, each
 * of which must exist. */
int check_run(const char *suite, const check_case *cases, int ncases, int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "--list") == 0) {
        for (int i = 0; i < ncases; i++) printf("%s\n", cases[i].name);
        return 0;
    }
    for (int i = 1; i < argc; i++) {
        int known = 0;
        for (int k = 0; k < ncases && !known; k++) known = strcmp(argv[i], cases[k].name) == 0;
        if (!known) {
            fprintf(stderr, "%s: no case named '%s' (--list prints them)\n", suite, argv[i]);
            return 2;
        }
    }
    int failed = 0;
    current_suite = suite;
    for (int i = 0; i < ncases; i++) {
        if (!selected(cases[i].name, argc, argv)) continue;
        current_case = cases[i].name;
        failures_in_case = 0;
        cases[i].fn();
        printf("%s %s/%s\n", failures_in_case ? "FAIL" : "PASS", current_suite, current_case);
        fflush(stdout);
        if (failures_in_case) failed++;
    }
    return failed ? 1 : 0;
}
