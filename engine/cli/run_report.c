/* The JSON reports of `partus run`: summary.json and events.json, built with jansson so that
 * names and paths are escaped and a value that is not finite (a tissue that ran away) is written
 * as null rather than as a token no JSON reader accepts. */
#include "run_report.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>

/* A number rounded to `digits` decimals, as the reports print it; null when not finite. */
static json_t *number(double v, int digits)
{
    if (!isfinite(v)) return json_null();
    double s = pow(10, digits);
    return json_real(round(v * s) / s);
}

/* The document as a text file: ends with a newline, as `cat` and line tools expect. */
static int dump(json_t *doc, const char *path)
{
    if (!doc) return -1;
    FILE *f = fopen(path, "w");
    int rc = f ? json_dumpf(doc, f, JSON_INDENT(2) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(12)) : -1;
    if (f && (fputc('\n', f) == EOF || rc != 0)) rc = -1;
    if (f && fclose(f) != 0) rc = -1;
    json_decref(doc);
    return rc;
}

static json_t *tissue_report(const pt_model *m, const pt_data *d, int i)
{
    pt_tissue_info ti;
    pt_tissue_status st;
    pt_tissue_strain sn;
    pt_tissue_get(m, i, &ti);
    pt_tissue_status_get(m, d, i, &st);
    pt_tissue_strain_get(m, d, i, &sn);
    /* stable_substep_s is compiled at rest; last_substep_s follows the tissue's stiffening. */
    return json_pack("{s:s, s:i, s:i, s:o, s:o, s:o, s:o, s:I, s:i, s:o, s:i}", "name", ti.name, "nodes", ti.nnode,
                     "elements", ti.nelem, "mass_scale", number(ti.mass_scale, 6), "stable_substep_s",
                     number(ti.dt_substep, 9), "last_substep_s", number(st.substep, 9), "largest_frequency_rad_s",
                     number(st.max_frequency, 6), "substeps", (json_int_t)st.substeps, "rollbacks", st.rollbacks,
                     "max_stretch", number(sn.max_stretch, 6), "inverted_elements", sn.inverted);
}

int run_write_summary(const char *path, const pt_model *m, const pt_data *d, const char *scenario, double wall)
{
    pt_metrics_t x;
    pt_metrics(m, d, &x);
    char hash[17];
    snprintf(hash, sizeof hash, "%016llx", (unsigned long long)pt_state_hash(m, d));
    json_t *tissues = json_array();
    for (int i = 0; i < pt_tissue_count(m); i++) json_array_append_new(tissues, tissue_report(m, d, i));
    json_t *final = json_pack("{s:o, s:o, s:o, s:o}", "neck_flexion_deg", number(x.neck_flexion / PT_DEG, 6),
                              "neck_axial_rotation_deg", number(x.neck_axial / PT_DEG, 6),
                              "neck_lateral_bending_deg", number(x.neck_lateral / PT_DEG, 6), "kinetic_energy_j",
                              number(x.kinetic_energy, 9));
    json_t *o = json_pack("{s:s, s:s, s:s, s:f, s:o, s:I, s:o, s:o, s:I, s:s, s:o, s:o}", "scenario", m->name,
                          "scenario_file", scenario, "partus_version", pt_version(), "time_step_s", m->dt,
                          "simulated_s", number(d->time, 6), "steps", (json_int_t)d->nstep, "wall_s",
                          number(wall, 6), "real_time_factor", number(wall > 0 ? d->time / wall : 0.0, 3),
                          "warnings", (json_int_t)d->warnings, "state_hash", hash, "tissues", tissues, "final",
                          final);
    if (o && m->credit) json_object_set_new(o, "credit", json_string(m->credit));
    return dump(o, path);
}

int run_write_events(const char *path, const pt_model *m, const pt_data *d)
{
    int order[PT_NEVENT], n = 0;
    for (int e = 0; e < PT_NEVENT; e++)
        if (pt_event_time(m, d, e) >= 0) order[n++] = e;
    for (int i = 1; i < n; i++) /* by time, then by the order of the cardinal movements */
        for (int j = i; j > 0 && pt_event_time(m, d, order[j]) < pt_event_time(m, d, order[j - 1]); j--) {
            int t = order[j];
            order[j] = order[j - 1];
            order[j - 1] = t;
        }
    json_t *events = json_array();
    for (int i = 0; i < n; i++)
        json_array_append_new(events, json_pack("{s:s, s:o}", "event", pt_event_name(order[i]), "time_s",
                                                number(pt_event_time(m, d, order[i]), 3)));
    json_t *doc = json_pack("{s:s, s:o}", "scenario", m->name, "events", events);
    if (!doc) return -1;
    if (m->has_labour) {
        pt_labour_metrics l;
        pt_labour_metrics_of(m, d, &l);
        json_object_set_new(doc, "arrest", json_string(pt_arrest_name(pt_arrest_reason(m, d))));
        json_object_set_new(doc, "start_position",
                            json_string(m->fetal_position >= 0 ? pt_position_name(m->fetal_position) : "as written"));
        json_object_set_new(doc, "final_position", json_string(pt_position_name(pt_position_nearest(l.rotation_deg))));
        json_object_set_new(doc, "final_station_cm", number(l.station_cm, 2));
    } else {
        json_object_set_new(doc, "arrest", json_string("none"));
    }
    json_object_set_new(doc, "delivered", json_boolean(m->has_labour && pt_event_time(m, d, PT_EV_EXPULSION) >= 0));
    return dump(doc, path);
}
