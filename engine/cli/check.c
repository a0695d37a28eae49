/* partus check: validate scenarios (spec and compile) and report every problem. */
#include "cli.h"
#include "partus/partus.h"

#include <stdio.h>
#include <stdlib.h>

int cli_check(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: partus check SCENARIO.json...\n");
        return 2;
    }
    enum { ERRSZ = 1 << 16 };
    char *err = malloc(ERRSZ);
    if (!err) return 1;
    int bad = 0;
    for (int i = 1; i < argc; i++) {
        pt_spec *s = pt_spec_load(argv[i], err, ERRSZ);
        pt_model *m = s ? pt_compile(s, err, ERRSZ) : NULL;
        if (!m) {
            bad = 1;
            fprintf(stderr, "%s: invalid\n", argv[i]);
            /* one problem per line, each prefixed by the file */
            for (char *line = err; *line;) {
                char *nl = line;
                while (*nl && *nl != '\n') nl++;
                fprintf(stderr, "  %.*s\n", (int)(nl - line), line);
                line = *nl ? nl + 1 : nl;
            }
        } else {
            printf("%s: ok (%d bodies, %d bushings, %d runtime parameters, dt %g s)\n", argv[i], m->nbody,
                   m->nbushing, m->nparam, m->dt);
        }
        pt_model_free(m);
        pt_spec_free(s);
    }
    free(err);
    return bad ? 1 : 0;
}
