/* The scenario's soft tissues: reading one "tissues" entry and building its TLED model. */
#include "spec_tissue.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anatomy_source.h"
#include "partus/anatomy_tissue.h"

static const char *const tissue_keys[] = {"name", "mesh", "box", "anatomy", "density_kg_m3", "bulk_pa", "shear_pa",
                                          "damping_per_s", "element", "safety", "target_dt_s", "mass_scaling", "fix_plane", "fix_surface",
                                          "fix_distance_m", "friction", "contact_bodies", NULL};
static const char *const box_keys[] = {"lo_m", "hi_m", "cells", "split", NULL};
static const char *const plane_keys[] = {"normal", "offset_m", NULL};
static const char *const anatomy_keys[] = {"kind", "pelvis", "resolution", "decimated", NULL};

static void read_box(json_t *b, const char *path, spec_tissue *t, spec_errors *e)
{
    if (!spec_expect_object(b, path, e)) return;
    spec_unknown_keys(b, path, box_keys, e);
    static const double lo[3] = {0, 0, 0}, hi[3] = {0.01, 0.01, 0.01}, cells[3] = {2, 2, 2};
    spec_vec3(b, "lo_m", path, "m", -10, 10, lo, 1, t->box_lo, e);
    spec_vec3(b, "hi_m", path, "m", -10, 10, hi, 1, t->box_hi, e);
    double c[3], split;
    spec_vec3(b, "cells", path, "(cells)", 1, 200, cells, 1, c, e);
    spec_number(b, "split", path, "(tetrahedra per cell)", 5, 6, 5, 0, &split, e);
    char p[256];
    for (int i = 0; i < 3; i++) {
        t->cells[i] = (int)c[i];
        if (c[i] != floor(c[i])) {
            spec_path_key(p, sizeof p, path, "cells");
            spec_errorf(e, p, "%g is not a whole number of cells", c[i]);
        }
        if (!(t->box_hi[i] > t->box_lo[i])) {
            spec_path_key(p, sizeof p, path, "hi_m");
            spec_errorf(e, p, "must exceed lo_m in every coordinate (%g <= %g)", t->box_hi[i], t->box_lo[i]);
        }
    }
    t->split = (int)split;
    if (split != 5 && split != 6) {
        spec_path_key(p, sizeof p, path, "split");
        spec_errorf(e, p, "is %g; use 5 or 6 tetrahedra per cell", split);
    }
}

static void read_contact_bodies(json_t *list, const char *path, spec_tissue *t, spec_errors *e)
{
    t->ncontact = -1;
    if (!list) return;
    char p[256];
    spec_path_key(p, sizeof p, path, "contact_bodies");
    if (!json_is_array(list) || json_array_size(list) > PT_TISSUE_MAX_BODY) {
        spec_errorf(e, p, "expected a list of at most %d body names", PT_TISSUE_MAX_BODY);
        return;
    }
    t->ncontact = 0;
    size_t i;
    json_t *b;
    json_array_foreach(list, i, b) {
        char q[300];
        spec_path_index(q, sizeof q, p, (int)i);
        if (!json_is_string(b) || json_string_length(b) == 0 || json_string_length(b) >= PT_NAME_LEN)
            spec_errorf(e, q, "expected a body name of 1 to %d characters", PT_NAME_LEN - 1);
        else snprintf(t->contact[t->ncontact++], PT_NAME_LEN, "%s", json_string_value(b));
    }
}

static void read_anatomy(json_t *a, const char *path, spec_tissue *t, spec_errors *e)
{
    if (!spec_expect_object(a, path, e)) return;
    spec_unknown_keys(a, path, anatomy_keys, e);
    char kind[32], pelvis[32], res[16], p[300];
    if (spec_string(a, "kind", path, "", 1, kind, sizeof kind, e) == 1) {
        t->anatomy_kind = pt_tissue_kind_from_name(kind);
        spec_path_key(p, sizeof p, path, "kind");
        if (t->anatomy_kind < 0) spec_errorf(e, p, "'%s' is not a tissue; use pelvic_floor, sacrospinous or cervix", kind);
    }
    spec_string(a, "pelvis", path, "gynecoid", 0, pelvis, sizeof pelvis, e);
    t->anatomy_pelvis = anat_source_from_name(pelvis);
    spec_path_key(p, sizeof p, path, "pelvis");
    if (t->anatomy_pelvis < 0) spec_errorf(e, p, "'%s' is not a pelvis; use %s", pelvis, anat_source_names());
    spec_string(a, "resolution", path, "coarse", 0, res, sizeof res, e);
    t->anatomy_full = strcmp(res, "full") == 0;
    spec_path_key(p, sizeof p, path, "resolution");
    if (!t->anatomy_full && strcmp(res, "coarse") != 0) spec_errorf(e, p, "'%s' is not a resolution; use coarse or full", res);
    spec_bool(a, "decimated", path, 0, &t->anatomy_decimated, e);
}

void spec_read_tissue(json_t *o, const char *path, spec_tissue *t, spec_errors *e)
{
    memset(t, 0, sizeof *t);
    pt_tled_def d = pt_tled_default_def();
    t->material = d.material;
    t->safety = d.safety;
    t->split = 5;
    t->anatomy_kind = -1;
    if (!spec_expect_object(o, path, e)) return;
    spec_unknown_keys(o, path, tissue_keys, e);
    spec_string(o, "name", path, "tissue", 0, t->name, sizeof t->name, e);
    json_t *box = json_object_get(o, "box"), *anat = json_object_get(o, "anatomy");
    int has_mesh = spec_string(o, "mesh", path, "", 0, t->mesh_file, sizeof t->mesh_file, e) == 1;
    char p[256];
    if (has_mesh + !!box + !!anat != 1) {
        spec_path_key(p, sizeof p, path, "mesh");
        spec_errorf(e, p, "give exactly one of \"mesh\" (a .msh, .inp or .vtk file), \"box\" and \"anatomy\"");
    }
    if (box) {
        spec_path_key(p, sizeof p, path, "box");
        read_box(box, p, t, e);
    }
    if (anat) {
        spec_path_key(p, sizeof p, path, "anatomy");
        read_anatomy(anat, p, t, e);
    }
    spec_number(o, "density_kg_m3", path, "kg/m^3", 1, 1e5, d.material.density, 0, &t->material.density, e);
    spec_number(o, "bulk_pa", path, "Pa", 1, 1e11, d.material.bulk, 0, &t->material.bulk, e);
    spec_number(o, "shear_pa", path, "Pa", 1, 1e10, d.material.shear, 0, &t->material.shear, e);
    spec_number(o, "damping_per_s", path, "1/s", 0, 1e4, 0, 0, &t->damping, e);
    static const char *const elements[] = {"linear", "anp", NULL};
    t->element = (ptt_tled_element)spec_choice(o, "element", path, elements, PTT_TLED_LINEAR, "an element",
                                               "linear (the standard tetrahedron) or anp (average nodal pressure, for "
                                               "nearly incompressible tissue)", e);
    spec_number(o, "safety", path, "(fraction of the stable step)", 0.01, 1, d.safety, 0, &t->safety, e);
    spec_number(o, "target_dt_s", path, "s", 0, 1, 0, 0, &t->target_dt, e);
    static const char *const scalings[] = {"uniform", "selective", NULL};
    t->mass_scaling = (ptt_tled_mass_scaling)spec_choice(o, "mass_scaling", path, scalings, PTT_TLED_MASS_UNIFORM,
                                                         "a mass scaling", "uniform (one density factor) or selective "
                                                         "(each element as much as it needs)", e);
    json_t *plane = json_object_get(o, "fix_plane");
    if (plane) {
        spec_path_key(p, sizeof p, path, "fix_plane");
        if (spec_expect_object(plane, p, e)) {
            static const double up[3] = {0, 1, 0};
            spec_unknown_keys(plane, p, plane_keys, e);
            spec_vec3(plane, "normal", p, "(direction)", -1, 1, up, 1, t->fix_normal, e);
            spec_number(plane, "offset_m", p, "m", -10, 10, 0, 1, &t->fix_offset, e);
            double n = sqrt(t->fix_normal[0] * t->fix_normal[0] + t->fix_normal[1] * t->fix_normal[1] +
                            t->fix_normal[2] * t->fix_normal[2]);
            if (n < 1e-9) {
                char q[300];
                spec_path_key(q, sizeof q, p, "normal");
                spec_errorf(e, q, "is the zero vector; a direction is required");
            } else {
                for (int i = 0; i < 3; i++) t->fix_normal[i] /= n;
                t->has_fix_plane = 1;
            }
        }
    }
    spec_number(o, "friction", path, "", 0, 10, 0.1, 0, &t->friction, e);
    read_contact_bodies(json_object_get(o, "contact_bodies"), path, t, e);
    int has_surface = spec_string(o, "fix_surface", path, "", 0, t->fix_surface, sizeof t->fix_surface, e) == 1;
    spec_number(o, "fix_distance_m", path, "m", 0, 0.1, 0.001, 0, &t->fix_distance, e);
    if (!has_surface && json_object_get(o, "fix_distance_m")) {
        spec_path_key(p, sizeof p, path, "fix_distance_m");
        spec_errorf(e, p, "is given without \"fix_surface\"");
    }
}

/* The mesh and the generator's attachment nodes of an anatomy entry. */
static int anatomy_mesh(const spec_tissue *t, anat_pelves *pelves, pt_tetmesh *mesh, int **fixed, int *nfixed,
                        char *err, size_t errsz)
{
    const pt_pelvis *pv = anat_pelves_get(pelves, t->anatomy_pelvis, t->anatomy_decimated, err, errsz);
    if (!pv) return -1;
    return pt_anatomy_tissue(pv, t->anatomy_kind, t->anatomy_full, mesh, fixed, nfixed, err, errsz);
}

int tissue_build(const spec_tissue *t, anat_pelves *pelves, pt_tetmesh *mesh, pt_tled_model *m, char *err,
                 size_t errsz)
{
    char msg[400];
    memset(m, 0, sizeof *m);
    memset(mesh, 0, sizeof *mesh);
    int *attached = NULL, nattached = 0, rc;
    if (t->anatomy_kind >= 0) rc = anatomy_mesh(t, pelves, mesh, &attached, &nattached, msg, sizeof msg);
    else if (t->mesh_file[0]) rc = pt_mesh_load_tet(t->mesh_file, mesh, msg, sizeof msg);
    else rc = pt_mesh_box(mesh, t->box_lo, t->box_hi, t->cells[0], t->cells[1], t->cells[2], (ptt_split)t->split, msg,
                          sizeof msg);
    if (rc != 0) {
        snprintf(err, errsz, "tissue '%s': %s", t->name, msg);
        return -1;
    }
    pt_tled_def def = pt_tled_default_def();
    def.material = t->material;
    def.damping = t->damping;
    def.element = t->element;
    def.safety = t->safety;
    def.target_dt = t->target_dt;
    def.mass_scaling = t->mass_scaling;
    int *fixed = malloc(((size_t)mesh->nnode + (size_t)nattached + 1) * sizeof *fixed);
    pt_surfmesh surf = {0, 0, NULL, NULL};
    if (!fixed) {
        snprintf(err, errsz, "tissue '%s': out of memory", t->name);
        goto fail;
    }
    /* A node both attached and below the plane is listed twice; holding it twice is harmless. */
    for (int i = 0; i < nattached; i++) fixed[def.nfixed++] = attached[i];
    if (t->has_fix_plane) {
        for (int n = 0; n < mesh->nnode; n++) {
            const double *x = mesh->node + 3 * n;
            if (t->fix_normal[0] * x[0] + t->fix_normal[1] * x[1] + t->fix_normal[2] * x[2] <= t->fix_offset)
                fixed[def.nfixed++] = n;
        }
    }
    def.fixed = fixed;
    if (t->fix_surface[0]) {
        if (pt_mesh_load_surface(t->fix_surface, &surf, msg, sizeof msg) != 0) {
            snprintf(err, errsz, "tissue '%s': %s", t->name, msg);
            goto fail;
        }
        def.fixed_surface = &surf;
        def.fixed_distance = t->fix_distance;
    }
    if (pt_tled_compile(mesh, &def, m, msg, sizeof msg) != 0) {
        snprintf(err, errsz, "tissue '%s': %s", t->name, msg);
        goto fail;
    }
    free(fixed);
    free(attached);
    pt_surfmesh_free(&surf);
    return 0;
fail:
    free(fixed);
    free(attached);
    pt_surfmesh_free(&surf);
    pt_tetmesh_free(mesh);
    return -1;
}
