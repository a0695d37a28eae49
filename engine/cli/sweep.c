/* partus sweep: expand a grid or list of parameter sets into independent headless runs, run
 * them on a pool of worker processes, and collect one results table.
 *
 *   partus sweep SPEC.json [--jobs N]    run every case, then collect
 *   partus sweep SPEC.json --index I     run case I only (a Slurm array task, a k8s index)
 *   partus sweep SPEC.json --collect     merge the finished cases into results.csv/.json
 *
 * A key starting with "/" is a JSON pointer into the scenario (a structural change, e.g.
 * "/neck/length_m"); any other key is a runtime parameter path ("neck.k_flexion_nm_per_deg"). */
#include "cli.h"
#include "partus/partus.h"

#include <errno.h>
#include <jansson.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#define MAX_KEYS 16

typedef struct {
    char scenario[1024];    /* resolved path */
    char out[1024];
    double duration;
    int nkeys;
    char key[MAX_KEYS][96];
    int ncases;
    json_t *cases;          /* array of objects key -> number */
} sweep;

static int fail(const char *spec, const char *what)
{
    fprintf(stderr, "partus sweep: %s: %s\n", spec, what);
    return -1;
}

/* Grid: the cartesian product of every key's values, the first key varying slowest. */
static json_t *expand_grid(json_t *grid, sweep *s)
{
    json_t *cases = json_array();
    json_array_append_new(cases, json_object());
    const char *key;
    json_t *vals;
    json_object_foreach(grid, key, vals) {
        json_t *next = json_array();
        size_t i, j;
        json_t *c, *v;
        json_array_foreach(cases, i, c) json_array_foreach(vals, j, v) {
            json_t *n = json_deep_copy(c);
            json_object_set(n, key, v);
            json_array_append_new(next, n);
        }
        json_decref(cases);
        cases = next;
        if (s->nkeys < MAX_KEYS) snprintf(s->key[s->nkeys++], sizeof s->key[0], "%s", key);
    }
    return cases;
}

static int load_sweep(const char *path, sweep *s)
{
    memset(s, 0, sizeof *s);
    json_error_t je;
    json_t *j = json_load_file(path, JSON_REJECT_DUPLICATES, &je);
    if (!j) {
        char msg[256];
        snprintf(msg, sizeof msg, "not readable JSON (line %d: %s)", je.line, je.text);
        return fail(path, msg);
    }
    int rc = -1;
    char dir[1024];
    snprintf(dir, sizeof dir, "%s", path);
    char *base = dirname(dir);
    json_t *sc = json_object_get(j, "scenario"), *grid = json_object_get(j, "grid"), *list = json_object_get(j, "list");
    json_t *out = json_object_get(j, "out_dir"), *dur = json_object_get(j, "duration_s");
    if (!json_is_string(sc)) { fail(path, "scenario: missing; the path of a scenario file is required"); goto done; }
    snprintf(s->scenario, sizeof s->scenario, "%s%s%s", json_string_value(sc)[0] == '/' ? "" : base,
             json_string_value(sc)[0] == '/' ? "" : "/", json_string_value(sc));
    snprintf(s->out, sizeof s->out, "%s", json_is_string(out) ? json_string_value(out) : "out/sweep");
    s->duration = json_is_number(dur) ? json_number_value(dur) : 0;
    if (dur && !(json_is_number(dur) && s->duration > 0 && s->duration <= 1e6)) {
        fail(path, "duration_s: expected seconds, more than 0 and at most 1e6");
        goto done;
    }
    if ((grid != NULL) == (list != NULL)) { fail(path, "give either grid (key -> list of values) or list (of objects)"); goto done; }
    if (grid) {
        const char *key;
        json_t *v;
        if (!json_is_object(grid) || json_object_size(grid) == 0 || json_object_size(grid) > MAX_KEYS) {
            fail(path, "grid: expected an object of at most 16 keys, each a list of numbers");
            goto done;
        }
        json_object_foreach(grid, key, v) {
            size_t i;
            json_t *x;
            if (!json_is_array(v) || json_array_size(v) == 0) { fail(path, "grid: every key needs a non-empty list of numbers"); goto done; }
            json_array_foreach(v, i, x) if (!json_is_number(x)) { fail(path, "grid: values must be numbers"); goto done; }
        }
        s->cases = expand_grid(grid, s);
    } else {
        size_t i;
        json_t *c;
        if (!json_is_array(list) || json_array_size(list) == 0) { fail(path, "list: expected a non-empty list of objects"); goto done; }
        json_array_foreach(list, i, c) {
            const char *key;
            json_t *v;
            if (!json_is_object(c)) { fail(path, "list: every case is an object of key -> number"); goto done; }
            json_object_foreach(c, key, v) {
                if (!json_is_number(v)) { fail(path, "list: values must be numbers"); goto done; }
                int known = 0;
                for (int k = 0; k < s->nkeys; k++) known |= strcmp(s->key[k], key) == 0;
                if (!known && s->nkeys < MAX_KEYS) snprintf(s->key[s->nkeys++], sizeof s->key[0], "%s", key);
            }
        }
        s->cases = json_incref(list);
    }
    s->ncases = (int)json_array_size(s->cases);
    if (s->ncases > 100000) { fail(path, "more than 100000 cases"); goto done; }
    rc = 0;
done:
    json_decref(j);
    return rc;
}

/* Sets the value at a JSON pointer ("/neck/length_m") in doc; -1 if a parent is missing. */
static int set_pointer(json_t *doc, const char *ptr, json_t *value)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", ptr + 1);
    json_t *at = doc;
    char *tok = buf, *slash;
    while ((slash = strchr(tok, '/'))) {
        *slash = 0;
        at = json_is_array(at) ? json_array_get(at, (size_t)strtoul(tok, NULL, 10)) : json_object_get(at, tok);
        if (!at) return -1;
        tok = slash + 1;
    }
    if (json_is_array(at)) return json_array_set(at, (size_t)strtoul(tok, NULL, 10), value);
    return json_is_object(at) ? json_object_set(at, tok, value) : -1;
}

static int write_result(const char *path, json_t *result)
{
    char tmp[1200];
    snprintf(tmp, sizeof tmp, "%s.partial", path);
    if (json_dump_file(result, tmp, JSON_INDENT(1) | JSON_SORT_KEYS) != 0) return -1;
    return rename(tmp, path);
}

static int run_case(const sweep *s, int index)
{
    json_t *c = json_array_get(s->cases, (size_t)index);
    json_error_t je;
    json_t *doc = json_load_file(s->scenario, 0, &je);
    if (!doc) {
        fprintf(stderr, "partus sweep: %s: %s\n", s->scenario, je.text);
        return -1;
    }
    const char *key;
    json_t *v;
    json_object_foreach(c, key, v) if (key[0] == '/' && set_pointer(doc, key, v) != 0) {
        fprintf(stderr, "partus sweep: case %d: %s does not point into the scenario\n", index, key);
        json_decref(doc);
        return -1;
    }
    char *text = json_dumps(doc, 0);
    json_decref(doc);
    char err[8192];
    /* the patched text resolves its presets against the original scenario's data directory */
    char dir[1024], data[1100];
    snprintf(dir, sizeof dir, "%s", s->scenario);
    snprintf(data, sizeof data, "%s/../data", dirname(dir));
    if (!getenv("PARTUS_DATA_DIR")) setenv("PARTUS_DATA_DIR", data, 1);
    pt_spec *spec = pt_spec_parse(text, strlen(text), err, sizeof err);
    free(text);
    pt_model *m = spec ? pt_compile(spec, err, sizeof err) : NULL;
    if (!m) {
        fprintf(stderr, "partus sweep: case %d: invalid scenario:\n%s\n", index, err);
        pt_spec_free(spec);
        return -1;
    }
    double duration = s->duration > 0 ? s->duration : pt_spec_duration(spec);
    pt_spec_free(spec);
    pt_data *d = pt_data_create(m);
    int rc = -1;
    json_object_foreach(c, key, v) if (key[0] != '/' &&
                                       pt_param_set(m, d, key, json_number_value(v), err, sizeof err) != PT_OK) {
        fprintf(stderr, "partus sweep: case %d: %s\n", index, err);
        goto done;
    }
    long long n = (long long)(duration / m->dt + 0.5);
    for (long long i = 0; i < n; i++) pt_step(m, d);
    pt_metrics_t x;
    pt_metrics(m, d, &x);
    json_t *r = json_pack("{s:i, s:O, s:f, s:I, s:s, s:f, s:f, s:f, s:f}", "index", index, "params", c,
                          "simulated_s", d->time, "warnings", (json_int_t)d->warnings, "state_hash", "",
                          "neck_flexion_deg", x.neck_flexion / PT_DEG, "neck_axial_rotation_deg", x.neck_axial / PT_DEG,
                          "neck_lateral_bending_deg", x.neck_lateral / PT_DEG, "kinetic_energy_j", x.kinetic_energy);
    char hash[17];
    snprintf(hash, sizeof hash, "%016llx", (unsigned long long)pt_state_hash(m, d));
    json_object_set_new(r, "state_hash", json_string(hash));
    char path[1100];
    snprintf(path, sizeof path, "%s/case-%06d.json", s->out, index);
    rc = write_result(path, r);
    if (rc != 0) fprintf(stderr, "partus sweep: cannot write %s: %s\n", path, strerror(errno));
    json_decref(r);
done:
    pt_data_free(d);
    pt_model_free(m);
    return rc;
}

static const char *outputs[] = {"neck_flexion_deg", "neck_axial_rotation_deg", "neck_lateral_bending_deg",
                                "kinetic_energy_j", "warnings"};

static int collect(const sweep *s)
{
    char csv[1100], js[1100];
    snprintf(csv, sizeof csv, "%s/results.csv", s->out);
    snprintf(js, sizeof js, "%s/results.json", s->out);
    json_t *all = json_array();
    int missing = 0;
    for (int i = 0; i < s->ncases; i++) {
        char path[1100];
        snprintf(path, sizeof path, "%s/case-%06d.json", s->out, i);
        json_t *r = json_load_file(path, 0, NULL);
        if (!r) {
            if (missing++ < 10) fprintf(stderr, "partus sweep: case %d has no result (%s)\n", i, path);
            continue;
        }
        json_array_append_new(all, r);
    }
    FILE *f = fopen(csv, "w");
    if (!f) {
        json_decref(all);
        return fail(csv, strerror(errno));
    }
    fprintf(f, "index");
    for (int k = 0; k < s->nkeys; k++) fprintf(f, ",%s", s->key[k]);
    for (size_t o = 0; o < sizeof outputs / sizeof outputs[0]; o++) fprintf(f, ",%s", outputs[o]);
    fprintf(f, ",state_hash\n");
    size_t i;
    json_t *r;
    json_array_foreach(all, i, r) {
        fprintf(f, "%d", (int)json_integer_value(json_object_get(r, "index")));
        for (int k = 0; k < s->nkeys; k++) {
            json_t *v = json_object_get(json_object_get(r, "params"), s->key[k]);
            if (v) fprintf(f, ",%.10g", json_number_value(v));
            else fprintf(f, ",");
        }
        for (size_t o = 0; o < sizeof outputs / sizeof outputs[0]; o++)
            fprintf(f, ",%.10g", json_number_value(json_object_get(r, outputs[o])));
        fprintf(f, ",%s\n", json_string_value(json_object_get(r, "state_hash")));
    }
    fclose(f);
    json_t *doc = json_pack("{s:s, s:i, s:i, s:o}", "scenario", s->scenario, "cases", s->ncases, "missing", missing, "results", all);
    json_dump_file(doc, js, JSON_INDENT(1));
    json_decref(doc);
    printf("%d of %d cases collected\n  %s\n  %s\n", s->ncases - missing, s->ncases, csv, js);
    return missing ? 1 : 0;
}

static int run_pool(const sweep *s, int jobs)
{
    int next = 0, running = 0, failed = 0;
    while (next < s->ncases || running > 0) {
        while (running < jobs && next < s->ncases) {
            pid_t pid = fork();
            if (pid == 0) _exit(run_case(s, next) == 0 ? 0 : 1);
            if (pid < 0) return fail(s->out, "cannot start a worker process");
            next++;
            running++;
        }
        int status;
        if (wait(&status) > 0) {
            running--;
            if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) failed++;
        }
    }
    return failed;
}

int cli_sweep(int argc, char **argv)
{
    const char *path = NULL;
    int jobs = (int)sysconf(_SC_NPROCESSORS_ONLN), index = -1, only_collect = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--jobs") == 0 && i + 1 < argc) jobs = atoi(argv[++i]);
        else if (strcmp(argv[i], "--index") == 0 && i + 1 < argc) {
            char *end;
            index = (int)strtol(argv[++i], &end, 10);
            if (*end || index < 0) { fprintf(stderr, "partus sweep: --index takes a case number from 0\n"); return 2; }
        } else if (strcmp(argv[i], "--collect") == 0) only_collect = 1;
        else if (!path && argv[i][0] != '-') path = argv[i];
        else { fprintf(stderr, "partus sweep: unknown argument '%s'\n", argv[i]); return 2; }
    }
    if (!path || jobs < 1) {
        fprintf(stderr, "usage: partus sweep SPEC.json [--jobs N | --index I | --collect]\n");
        return 2;
    }
    sweep s;
    if (load_sweep(path, &s) < 0) return 2;
    int rc = 0;
    if (cli_make_dirs(s.out) < 0) {
        fprintf(stderr, "partus sweep: cannot create %s: %s\n", s.out, strerror(errno));
        rc = 1;
    } else if (index >= 0) {
        if (index >= s.ncases) {
            fprintf(stderr, "partus sweep: --index %d but the sweep has %d cases (0 to %d)\n", index, s.ncases, s.ncases - 1);
            rc = 2;
        } else {
            rc = run_case(&s, index) == 0 ? 0 : 1;
        }
    } else {
        if (!only_collect) {
            int failed = run_pool(&s, jobs);
            if (failed) fprintf(stderr, "partus sweep: %d cases failed\n", failed);
        }
        rc = collect(&s);
    }
    json_decref(s.cases);
    return rc;
}
