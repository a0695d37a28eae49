/* partus: run, check (headless). */
#include "cli.h"
#include "partus/partus.h"

#include <stdio.h>
#include <string.h>

static void usage(FILE *f)
{
    fprintf(f,
            "usage: partus run SCENARIO.json [--duration S] [--out DIR] [--sample-hz N]\n"
            "       partus check SCENARIO.json...\n"
            "       partus sweep SWEEP.json [--jobs N | --index I | --collect]\n"
            "       partus anatomy [--pelvis TYPE|vhf] [--decimated] [--full] [--out DIR]\n"
            "       partus --version\n"
            "\n"
            "run    steps the scenario headless and writes DIR/metrics.csv and DIR/summary.json\n"
            "       (DIR defaults to out/NAME); nothing is written when the scenario is invalid\n"
            "check  validates scenarios and prints every problem found, one per line\n"
            "sweep  runs a grid or list of parameter sets (one process each, N at a time) and\n"
            "       collects DIR/results.csv and results.json; --index runs one case (batch arrays)\n"
            "anatomy writes the pelvis bones, fetal head and trunk as OBJ in the pelvis frame, with\n"
            "       landmarks and pelvimetry (anatomy.json), and the surfaces of the pelvic floor,\n"
            "       sacrospinous ligaments and cervix generated around it (--full: at the thesis's\n"
            "       resolution); vhf reads the Visible Human Female pelvis from the anatomy\n"
            "       directory ($PARTUS_ANATOMY_DIR)\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if (strcmp(argv[1], "run") == 0) return cli_run(argc - 1, argv + 1);
    if (strcmp(argv[1], "check") == 0) return cli_check(argc - 1, argv + 1);
    if (strcmp(argv[1], "sweep") == 0) return cli_sweep(argc - 1, argv + 1);
    if (strcmp(argv[1], "anatomy") == 0) return cli_anatomy(argc - 1, argv + 1);
    if (strcmp(argv[1], "--version") == 0) {
        printf("partus %s\n", pt_version());
        return 0;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        usage(stdout);
        return 0;
    }
    fprintf(stderr, "partus: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
