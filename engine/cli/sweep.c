/* partus sweep: expand a grid or list of parameter sets into independent headless runs, run
 * them on a pool of worker processes, and collect one results table.
 *
 *   partus sweep SPEC.json [--jobs N]    run every case, then collect
 *   partus sweep SPEC.json --index I     run case I only (a Slurm array task, a k8s index)
 *   partus sweep SPEC.json --collect     merge the finished cases into results.csv/.json
 *
 * A key starting with "/" is a JSON pointer into the scenario (a structural change, e.g.
 * "/neck/length_m"); any other key is a runtime parameter path ("neck.k_flexion_nm_per_deg").
 * An optional "search" finds, per case, the smallest value of one runtime parameter for which an
 * event happens (sweep.h); the results then include it, and results.svg plots it. */
#include "cli.h"
#include "sweep.h"
#include "partus/partus.h"

#include <errno.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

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
        if (s->nkeys < SWEEP_MAX_KEYS) snprintf(s->key[s->nkeys++], sizeof s->key[0], "%s", key);
    }
    return cases;
}

static int load_search(const char *path, json_t *o, sweep_search *q)
{
    static const char *const keys[] = {"param", "from", "to", "resolution", "until", NULL};
    const char *key;
    json_t *v;
    if (!json_is_object(o)) return fail(path, "search: expected an object with param, from, to, resolution and until");
    json_object_foreach(o, key, v) {
        int known = 0;
        for (const char *const *k = keys; *k; k++) known |= strcmp(*k, key) == 0;
        if (!known) {
            char msg[160];
            snprintf(msg, sizeof msg, "search.%s: unknown field; known: param, from, to, resolution, until", key);
            return fail(path, msg);
        }
    }
    json_t *param = json_object_get(o, "param"), *until = json_object_get(o, "until");
    json_t *from = json_object_get(o, "from"), *to = json_object_get(o, "to"), *res = json_object_get(o, "resolution");
    if (!json_is_string(param) || json_string_value(param)[0] == '/' || strlen(json_string_value(param)) >= sizeof q->param)
        return fail(path, "search.param: expected a runtime parameter path, e.g. expulsion.peak_max_n");
    if (!json_is_number(from) || !json_is_number(to) || !(json_number_value(from) < json_number_value(to)))
        return fail(path, "search.from, search.to: expected numbers with from below to");
    if (!json_is_number(res) || !(json_number_value(res) > 0))
        return fail(path, "search.resolution: expected a number above 0 (the width the bracket is halved down to)");
    q->event = -1;
    for (int e = 0; json_is_string(until) && e < PT_NEVENT; e++)
        if (strcmp(json_string_value(until), pt_event_name(e)) == 0) q->event = e;
    if (q->event < 0) return fail(path, "search.until: expected an event name, e.g. \"head born\"");
    snprintf(q->param, sizeof q->param, "%s", json_string_value(param));
    q->from = json_number_value(from);
    q->to = json_number_value(to);
    q->resolution = json_number_value(res);
    q->on = 1;
    return 0;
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
        if (!json_is_object(grid) || json_object_size(grid) == 0 || json_object_size(grid) > SWEEP_MAX_KEYS) {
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
                if (!known && s->nkeys < SWEEP_MAX_KEYS) snprintf(s->key[s->nkeys++], sizeof s->key[0], "%s", key);
            }
        }
        s->cases = json_incref(list);
    }
    if (json_object_get(j, "search") && load_search(path, json_object_get(j, "search"), &s->search) < 0) goto done;
    s->ncases = (int)json_array_size(s->cases);
    if (s->ncases > 100000) { fail(path, "more than 100000 cases"); goto done; }
    rc = 0;
done:
    json_decref(j);
    return rc;
}

static const char *outputs[] = {"neck_flexion_deg", "neck_axial_rotation_deg", "neck_lateral_bending_deg",
                                "kinetic_energy_j", "warnings"};

/* A number, or nothing when the result lacks it (a scene without labour, a search that found
 * no minimum). */
static void put_number(FILE *f, json_t *v)
{
    if (json_is_number(v)) fprintf(f, ",%.10g", json_number_value(v));
    else fprintf(f, ",");
}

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
    fprintf(f, ",state_hash,station_cm,rotation_deg,head_born_s,arrest");
    if (s->search.on) fprintf(f, ",min_%s,not_reached_at,search_runs", s->search.param);
    fprintf(f, "\n");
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
        fprintf(f, ",%s", json_string_value(json_object_get(r, "state_hash")));
        put_number(f, json_object_get(r, "station_cm"));
        put_number(f, json_object_get(r, "rotation_deg"));
        put_number(f, json_object_get(json_object_get(r, "events"), pt_event_name(PT_EV_HEAD_BORN)));
        json_t *arrest = json_object_get(r, "arrest");
        fprintf(f, ",%s", json_is_string(arrest) ? json_string_value(arrest) : "");
        if (s->search.on) {
            json_t *q = json_object_get(r, "search");
            put_number(f, json_object_get(q, "min"));
            put_number(f, json_object_get(q, "below"));
            put_number(f, json_object_get(q, "runs"));
        }
        fprintf(f, "\n");
    }
    fclose(f);
    char svg[1100] = "";
    if (s->search.on) {
        snprintf(svg, sizeof svg, "%s/results.svg", s->out);
        if (sweep_plot_search(svg, s, all) != 0) {
            fprintf(stderr, "partus sweep: cannot write %s: %s\n", svg, strerror(errno));
            svg[0] = 0;
        }
    }
    json_t *doc = json_pack("{s:s, s:i, s:i, s:o}", "scenario", s->scenario, "cases", s->ncases, "missing", missing, "results", all);
    json_dump_file(doc, js, JSON_INDENT(1));
    json_decref(doc);
    printf("%d of %d cases collected\n  %s\n  %s\n", s->ncases - missing, s->ncases, csv, js);
    if (svg[0]) printf("  %s\n", svg);
    return missing ? 1 : 0;
}

static int run_pool(const sweep *s, int jobs)
{
    int next = 0, running = 0, failed = 0;
    while (next < s->ncases || running > 0) {
        while (running < jobs && next < s->ncases) {
            pid_t pid = fork();
            if (pid == 0) _exit(sweep_run_case(s, next) == 0 ? 0 : 1);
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
            rc = sweep_run_case(&s, index) == 0 ? 0 : 1;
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
