/* The engine alone, in this process: loads a scenario, takes STEPS steps from its initial state
 * and prints what the tissue streaming test compares partusd's frames with, as one JSON object:
 *   {"state_hash", "time_s", "bodies": [[x, y, z], ...], "tissues": [{"name", "force_n",
 *    "max_stretch", "u": [nnode x 3 displacements, m]}, ...]}
 * Usage: tissue_reference SCENARIO.json STEPS */
#include "partus/partus.h"

#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>

static json_t *array_of(const double *v, int n)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++) json_array_append_new(a, json_real(v[i]));
    return a;
}

int main(int argc, char **argv)
{
    char err[2048], *end;
    long steps = argc == 3 ? strtol(argv[2], &end, 10) : -1;
    if (argc != 3 || *end || steps < 0) {
        fprintf(stderr, "usage: tissue_reference SCENARIO.json STEPS\n");
        return 2;
    }
    pt_spec *spec = pt_spec_load(argv[1], err, sizeof err);
    pt_model *m = spec ? pt_compile(spec, err, sizeof err) : NULL;
    if (!m) {
        fprintf(stderr, "tissue_reference: %s\n", err);
        return 1;
    }
    pt_data *d = pt_data_create(m);
    for (long i = 0; i < steps; i++) pt_step(m, d);
    char hash[32];
    snprintf(hash, sizeof hash, "%016llx", (unsigned long long)pt_state_hash(m, d));
    json_t *bodies = json_array(), *tissues = json_array();
    for (int i = 0; i < m->nbody; i++) json_array_append_new(bodies, array_of(d->body_pos + 3 * i, 3));
    for (int i = 0; i < pt_tissue_count(m); i++) {
        pt_tissue_info t;
        pt_tissue_status st;
        pt_tissue_get(m, i, &t);
        pt_tissue_status_get(m, d, i, &st);
        json_array_append_new(tissues, json_pack("{s:s,s:o,s:f,s:o}", "name", t.name, "force_n", array_of(st.force, 3),
                                                 "max_stretch", pt_tissue_max_stretch(m, d, i, NULL), "u",
                                                 array_of(pt_tissue_displacement(m, d, i), 3 * t.nnode)));
    }
    json_t *o = json_pack("{s:s,s:f,s:o,s:o}", "state_hash", hash, "time_s", d->time, "bodies", bodies, "tissues", tissues);
    json_dumpf(o, stdout, JSON_COMPACT | JSON_REAL_PRECISION(17));
    putchar('\n');
    json_decref(o);
    pt_data_free(d);
    pt_model_free(m);
    pt_spec_free(spec);
    return 0;
}
