/* One case of a sweep: the scenario patched by the case's JSON pointers, compiled once, then run
 * with the case's runtime parameters, or, with a search, run repeatedly by bisection on the
 * searched parameter. The result holds the neck and, in a labour scene, the station, rotation,
 * events and arrest of the run it reports. */
#include "sweep.h"
#include "partus/partus.h"

#include <errno.h>
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

static pt_model *compile_case(const sweep *s, json_t *c, int index, double *duration)
{
    json_error_t je;
    json_t *doc = json_load_file(s->scenario, 0, &je);
    if (!doc) {
        fprintf(stderr, "partus sweep: %s: %s\n", s->scenario, je.text);
        return NULL;
    }
    const char *key;
    json_t *v;
    json_object_foreach(c, key, v) if (key[0] == '/' && set_pointer(doc, key, v) != 0) {
        fprintf(stderr, "partus sweep: case %d: %s does not point into the scenario\n", index, key);
        json_decref(doc);
        return NULL;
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
    if (!m) fprintf(stderr, "partus sweep: case %d: invalid scenario:\n%s\n", index, err);
    else *duration = s->duration > 0 ? s->duration : pt_spec_duration(spec);
    pt_spec_free(spec);
    return m;
}

static int set_param(pt_model *m, pt_data *d, int index, const char *path, double value)
{
    char err[512];
    if (pt_param_set(m, d, path, value, err, sizeof err) == PT_OK) return 0;
    fprintf(stderr, "partus sweep: case %d: %s\n", index, err);
    return -1;
}

/* One run from the initial state; searched (not NULL) sets the searched parameter and ends the
 * run at the searched event. The result, or NULL with the reason on stderr. */
static json_t *run_once(const sweep *s, pt_model *m, json_t *c, int index, double duration, const double *searched)
{
    pt_data *d = pt_data_create(m);
    if (!d) {
        fprintf(stderr, "partus sweep: case %d: out of memory\n", index);
        return NULL;
    }
    json_t *r = NULL;
    const char *key;
    json_t *v;
    json_object_foreach(c, key, v) if (key[0] != '/' && set_param(m, d, index, key, json_number_value(v)) != 0) goto done;
    if (searched && set_param(m, d, index, s->search.param, *searched) != 0) goto done;
    long long n = (long long)(duration / m->dt + 0.5);
    for (long long i = 0; i < n; i++) {
        pt_step(m, d);
        if (searched && pt_event_time(m, d, s->search.event) >= 0) break;
    }
    pt_metrics_t x;
    pt_metrics(m, d, &x);
    char hash[17];
    snprintf(hash, sizeof hash, "%016llx", (unsigned long long)pt_state_hash(m, d));
    r = json_pack("{s:i, s:O, s:f, s:I, s:s, s:f, s:f, s:f, s:f}", "index", index, "params", c, "simulated_s", d->time,
                  "warnings", (json_int_t)d->warnings, "state_hash", hash, "neck_flexion_deg", x.neck_flexion / PT_DEG,
                  "neck_axial_rotation_deg", x.neck_axial / PT_DEG, "neck_lateral_bending_deg", x.neck_lateral / PT_DEG,
                  "kinetic_energy_j", x.kinetic_energy);
    if (m->has_labour) {
        pt_labour_metrics lm;
        pt_labour_metrics_of(m, d, &lm);
        json_t *events = json_object();
        for (int e = 0; e < PT_NEVENT; e++)
            if (pt_event_time(m, d, e) >= 0) json_object_set_new(events, pt_event_name(e), json_real(pt_event_time(m, d, e)));
        json_object_set_new(r, "station_cm", json_real(lm.station_cm));
        json_object_set_new(r, "rotation_deg", json_real(lm.rotation_deg));
        json_object_set_new(r, "events", events);
        json_object_set_new(r, "arrest", json_string(pt_arrest_name(pt_arrest_reason(m, d))));
    }
done:
    pt_data_free(d);
    return r;
}

static int reached(const sweep *s, json_t *r)
{
    return json_object_get(json_object_get(r, "events"), pt_event_name(s->search.event)) != NULL;
}

/* Bisection: the top of the bracket first (nothing to find if the event is not reached there),
 * then its bottom (the minimum is at most there if it is reached), then halves until the bracket
 * is within the resolution. The result is that of the smallest value that reached the event,
 * with "search" saying what was found. */
static json_t *search_case(const sweep *s, pt_model *m, json_t *c, int index, double duration)
{
    const sweep_search *q = &s->search;
    double hi = q->to, lo = q->from, probe = q->from;
    int runs = 1, found, below = 0;
    json_t *best = run_once(s, m, c, index, duration, &hi);
    if (!best) return NULL;
    found = reached(s, best);
    while (found) {
        json_t *r = run_once(s, m, c, index, duration, &probe);
        runs++;
        if (!r) {
            json_decref(best);
            return NULL;
        }
        if (reached(s, r)) {
            json_decref(best);
            best = r;
            hi = probe;
        } else {
            json_decref(r);
            lo = probe;
            below = 1;
        }
        if (!below || hi - lo <= q->resolution) break;
        probe = 0.5 * (lo + hi);
    }
    json_object_set_new(best, "search",
                        json_pack("{s:s, s:s, s:o, s:o, s:i}", "param", q->param, "event", pt_event_name(q->event), "min",
                                  found ? json_real(hi) : json_null(), "below",
                                  !found ? json_real(hi) : below ? json_real(lo) : json_null(), "runs", runs));
    return best;
}

int sweep_run_case(const sweep *s, int index)
{
    json_t *c = json_array_get(s->cases, (size_t)index);
    double duration = 0;
    pt_model *m = compile_case(s, c, index, &duration);
    if (!m) return -1;
    json_t *r = s->search.on ? search_case(s, m, c, index, duration) : run_once(s, m, c, index, duration, NULL);
    int rc = -1;
    if (r) {
        char path[1100];
        snprintf(path, sizeof path, "%s/case-%06d.json", s->out, index);
        rc = write_result(path, r);
        if (rc != 0) fprintf(stderr, "partus sweep: cannot write %s: %s\n", path, strerror(errno));
        json_decref(r);
    }
    pt_model_free(m);
    return rc;
}
