/* Engine speed on the neck bench: steps per second and the real-time factor for each neck
 * model, with NM03's cost as the baseline the others are compared with. */
#include "partus/partus.h"

#include <stdio.h>
#include <string.h>
#include <time.h>

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double steps_per_s(const char *preset, const char *key)
{
    char err[4096];
    pt_spec *s = pt_spec_load("assets/scenarios/neck-bench.json", err, sizeof err);
    pt_model *m = s ? pt_compile(s, err, sizeof err) : NULL;
    if (!m) {
        fprintf(stderr, "neck_bench: %s\n", err);
        return 0;
    }
    /* the same scene with another neck preset */
    if (preset) {
        char json[8192];
        FILE *f = fopen("assets/scenarios/neck-bench.json", "r");
        size_t n = f ? fread(json, 1, sizeof json - 1, f) : 0;
        if (f) fclose(f);
        json[n] = 0;
        char *p = strstr(json, "NM03-table-4.5");
        char edited[8400];
        if (p) {
            snprintf(edited, sizeof edited, "%.*s%s%s", (int)(p - json), json, preset, p + strlen("NM03-table-4.5"));
            pt_spec_free(s);
            pt_model_free(m);
            s = pt_spec_parse(edited, strlen(edited), err, sizeof err);
            m = s ? pt_compile(s, err, sizeof err) : NULL;
            if (!m) return 0;
        }
    }
    pt_data *d = pt_data_create(m);
    const int n = 200000;
    double t0 = now_s();
    for (int i = 0; i < n; i++) pt_step(m, d);
    double rate = n / (now_s() - t0);
    printf("neck_bench.%s.steps_per_s %.0f\n", key, rate);
    printf("neck_bench.%s.rtf %.1f\n", key, rate * m->dt);
    pt_data_free(d);
    pt_model_free(m);
    pt_spec_free(s);
    return rate;
}

int main(void)
{
    double base = steps_per_s(NULL, "nm03");
    printf("neck_bench.steps_per_s %.0f\n", base);
    const char *presets[][2] = {{"NM01-table-3.7", "nm01"}, {"NM02-luck-07P", "nm02"}, {"NM04-tables-3.12-3.13", "nm04"}};
    for (int i = 0; i < 3; i++) {
        double r = steps_per_s(presets[i][0], presets[i][1]);
        if (base > 0) printf("neck_bench.%s.cost_vs_nm03 %.3f\n", presets[i][1], base / r);
    }
    return base > 0 ? 0 : 1;
}
