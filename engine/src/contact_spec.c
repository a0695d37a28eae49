/* The scenario's contact section: response parameters, collision meshes on bodies (an OBJ file,
 * a procedural funnel or floor, or a bone of a named pelvis) and the bodies whose shapes collide
 * with them. */
#include "contact_spec.h"
#include "anatomy_source.h"
#include "spec_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "partus/math.h"

static const char *const contact_keys[] = {"stiffness_n_per_m", "damping_ns_per_m", "friction",
                                           "tangent_stiffness_n_per_m", "tangent_damping_ns_per_m",
                                           "meshes", "bodies", NULL};
static const char *const mesh_keys[] = {"body", "obj", "funnel", "grid", "pelvis", "scale", "position_m", "orientation", NULL};
static const char *const pelvis_keys[] = {"source", "bone", "decimated", NULL};
static const char *const bone_names[] = {"hip_left", "hip_right", "sacrum", "coccyx", "all"};
static const char *const funnel_keys[] = {"top_radius_m", "bottom_radius_m", "height_m", "wall_m", "segments", "rings", NULL};
static const char *const grid_keys[] = {"size_m", "cells", NULL};
static const char *const orient_keys[] = {"axis", "angle_deg", NULL};

static void read_count(json_t *o, const char *key, const char *path, int min, int max, int def, int *out,
                       spec_errors *e)
{
    double v;
    char p[256];
    spec_path_key(p, sizeof p, path, key);
    if (spec_number(o, key, path, "", min, max, def, 0, &v, e) < 0) return;
    if (v != floor(v)) spec_errorf(e, p, "%g is not a whole number", v);
    *out = (int)v;
}

static void read_obj_path(json_t *o, const char *path, const char *data_dir, spec_contact_mesh *m, spec_errors *e)
{
    char name[PT_CONTACT_PATH_LEN], p[256];
    spec_path_key(p, sizeof p, path, "obj");
    if (spec_string(o, "obj", path, "", 1, name, sizeof name, e) <= 0) return;
    const char *anat = getenv("PARTUS_ANATOMY_DIR");
    const char *dir = name[0] == '/' ? "" : anat && anat[0] ? anat : data_dir;
    int n = snprintf(m->path, sizeof m->path, "%s%s%s", dir, dir[0] ? "/" : "", name);
    if (n < 0 || (size_t)n >= sizeof m->path)
        spec_errorf(e, p, "the resolved path is longer than %d characters", PT_CONTACT_PATH_LEN - 1);
    else if (access(m->path, R_OK) != 0)
        spec_errorf(e, p, "cannot read mesh file %s (relative names resolve against PARTUS_ANATOMY_DIR, else %s)",
                    m->path, data_dir);
}

static void read_pelvis(json_t *pv, const char *path, const char *data_dir, spec_contact_mesh *m, spec_errors *e)
{
    if (!spec_expect_object(pv, path, e)) return;
    spec_unknown_keys(pv, path, pelvis_keys, e);
    char src[32], bone[32], p[300];
    spec_path_key(p, sizeof p, path, "source");
    if (spec_string(pv, "source", path, "", 1, src, sizeof src, e) == 1) {
        m->pelvis_source = anat_source_from_name(src);
        char dir[1024];
        if (m->pelvis_source < 0) spec_errorf(e, p, "'%s' is not a pelvis; use %s", src, anat_source_names());
        else if (m->pelvis_source == ANAT_SOURCE_VHF && !anat_dir_for(data_dir, dir, sizeof dir))
            spec_errorf(e, p, "no anatomy directory for 'vhf' (" ANAT_DIR_HINT ")");
    }
    spec_path_key(p, sizeof p, path, "bone");
    m->pelvis_bone = -1;
    if (spec_string(pv, "bone", path, "all", 0, bone, sizeof bone, e) >= 0) {
        for (int b = 0; b <= PT_CMESH_ALL_BONES; b++)
            if (strcmp(bone, bone_names[b]) == 0) m->pelvis_bone = b;
        if (m->pelvis_bone < 0) spec_errorf(e, p, "'%s' is not a bone; use hip_left, hip_right, sacrum, coccyx or all", bone);
    }
    spec_bool(pv, "decimated", path, 0, &m->pelvis_decimated, e);
}

static void read_mesh(json_t *o, const char *path, const char *data_dir, spec_contact_mesh *m, spec_errors *e)
{
    memset(m, 0, sizeof *m);
    m->quat[3] = 1;
    if (!spec_expect_object(o, path, e)) return;
    spec_unknown_keys(o, path, mesh_keys, e);
    spec_string(o, "body", path, "", 1, m->body, sizeof m->body, e);
    static const double zero[3] = {0, 0, 0}, one[3] = {1, 1, 1};
    char p[256];
    json_t *sc = json_object_get(o, "scale");
    if (json_is_number(sc)) {
        spec_number(o, "scale", path, "", 1e-6, 1e6, 1, 0, &m->scale[0], e);
        m->scale[1] = m->scale[2] = m->scale[0];
    } else {
        spec_vec3(o, "scale", path, "", 1e-6, 1e6, one, 0, m->scale, e);
    }
    spec_vec3(o, "position_m", path, "m", -10, 10, zero, 0, m->pos, e);
    json_t *or = json_object_get(o, "orientation");
    if (or) {
        spec_path_key(p, sizeof p, path, "orientation");
        if (spec_expect_object(or, p, e)) {
            spec_unknown_keys(or, p, orient_keys, e);
            static const double yaxis[3] = {0, 1, 0};
            double axis[3], angle;
            spec_vec3(or, "axis", p, "(unit-less)", -1e9, 1e9, yaxis, 1, axis, e);
            spec_number(or, "angle_deg", p, "deg", -360, 360, 0, 1, &angle, e);
            pt_vec3 a = ptu_v3_load(axis);
            if (ptu_v3_norm(a) > 1e-12) ptu_q_store(m->quat, ptu_q_axis_angle(ptu_v3_normalize(a), angle * PT_DEG));
            else spec_errorf(e, p, "axis is the zero vector; an axis needs a direction");
        }
    }
    json_t *fun = json_object_get(o, "funnel"), *grid = json_object_get(o, "grid"), *pv = json_object_get(o, "pelvis");
    int nsrc = (json_object_get(o, "obj") != NULL) + (fun != NULL) + (grid != NULL) + (pv != NULL);
    if (nsrc != 1) {
        spec_errorf(e, path, "needs exactly one of obj, funnel, grid or pelvis (has %d)", nsrc);
        return;
    }
    if (pv) {
        m->kind = PT_CMESH_PELVIS;
        spec_path_key(p, sizeof p, path, "pelvis");
        read_pelvis(pv, p, data_dir, m, e);
    } else if (fun) {
        m->kind = PT_CMESH_FUNNEL;
        spec_path_key(p, sizeof p, path, "funnel");
        if (!spec_expect_object(fun, p, e)) return;
        spec_unknown_keys(fun, p, funnel_keys, e);
        spec_number(fun, "top_radius_m", p, "m", 1e-3, 2, 0, 1, &m->funnel[0], e);
        spec_number(fun, "bottom_radius_m", p, "m", 1e-3, 2, 0, 1, &m->funnel[1], e);
        spec_number(fun, "height_m", p, "m", 1e-3, 2, 0, 1, &m->funnel[2], e);
        spec_number(fun, "wall_m", p, "m", 1e-4, 1, 0.01, 0, &m->funnel[3], e);
        read_count(fun, "segments", p, 3, 4096, 64, &m->funnel_n[0], e);
        read_count(fun, "rings", p, 1, 4096, 16, &m->funnel_n[1], e);
    } else if (grid) {
        m->kind = PT_CMESH_GRID;
        spec_path_key(p, sizeof p, path, "grid");
        if (!spec_expect_object(grid, p, e)) return;
        spec_unknown_keys(grid, p, grid_keys, e);
        double size[3], cells[3];
        static const double ten[3] = {10, 0, 10};
        spec_vec3(grid, "size_m", p, "m", 0, 100, NULL, 1, size, e);
        spec_vec3(grid, "cells", p, "", 0, 4096, ten, 0, cells, e);
        char q[300];
        spec_path_key(q, sizeof q, p, "size_m");
        if (!(size[0] > 0 && size[2] > 0)) spec_errorf(e, q, "x and z sizes must be positive (y is ignored)");
        spec_path_key(q, sizeof q, p, "cells");
        if (!(cells[0] >= 1 && cells[2] >= 1) || cells[0] != floor(cells[0]) || cells[2] != floor(cells[2]))
            spec_errorf(e, q, "x and z cell counts must be whole numbers from 1 to 4096 (y is ignored)");
        m->grid[0] = size[0];
        m->grid[1] = size[2];
        m->grid_n[0] = (int)cells[0];
        m->grid_n[1] = (int)cells[2];
    } else {
        m->kind = PT_CMESH_OBJ;
        read_obj_path(o, path, data_dir, m, e);
    }
}

void spec_read_contact(json_t *o, const char *data_dir, spec_contact *c, spec_errors *e)
{
    memset(c, 0, sizeof *c);
    if (!spec_expect_object(o, "contact", e)) return;
    c->enabled = 1;
    spec_unknown_keys(o, "contact", contact_keys, e);
    spec_number(o, "stiffness_n_per_m", "contact", "N/m", 1, 1e9, 2e4, 0, &c->stiffness, e);
    spec_number(o, "damping_ns_per_m", "contact", "N s/m", 0, 1e6, 100, 0, &c->damping, e);
    spec_number(o, "friction", "contact", "", 0, 5, 0.3, 0, &c->friction, e);
    spec_number(o, "tangent_stiffness_n_per_m", "contact", "N/m", 0, 1e9, c->stiffness, 0, &c->tangent_stiffness, e);
    spec_number(o, "tangent_damping_ns_per_m", "contact", "N s/m", 0, 1e6, c->damping, 0, &c->tangent_damping, e);
    json_t *meshes = json_object_get(o, "meshes");
    if (!json_is_array(meshes) || json_array_size(meshes) == 0 || json_array_size(meshes) > PT_CONTACT_MAX_MESH) {
        spec_errorf(e, "contact.meshes", "expected a list of 1 to %d collision meshes", PT_CONTACT_MAX_MESH);
    } else {
        size_t i;
        json_t *m;
        json_array_foreach(meshes, i, m) {
            char p[64];
            spec_path_index(p, sizeof p, "contact.meshes", (int)i);
            read_mesh(m, p, data_dir, &c->mesh[c->nmesh++], e);
        }
    }
    json_t *bodies = json_object_get(o, "bodies");
    if (bodies && (!json_is_array(bodies) || json_array_size(bodies) > PT_CONTACT_MAX_BODY)) {
        spec_errorf(e, "contact.bodies", "expected a list of at most %d body names", PT_CONTACT_MAX_BODY);
    } else if (bodies) {
        size_t i;
        json_t *b;
        json_array_foreach(bodies, i, b) {
            char p[64];
            spec_path_index(p, sizeof p, "contact.bodies", (int)i);
            if (!json_is_string(b) || json_string_length(b) == 0 || json_string_length(b) >= PT_NAME_LEN)
                spec_errorf(e, p, "expected a body name of 1 to %d characters", PT_NAME_LEN - 1);
            else snprintf(c->body[c->nbody++], PT_NAME_LEN, "%s", json_string_value(b));
        }
    }
}

static int known(const pt_spec *s, const char *name)
{
    for (int i = 0; i < s->nbody; i++)
        if (strcmp(s->body[i].name, name) == 0) return 1;
    return 0;
}

void spec_check_contact_bodies(const pt_spec *s, spec_errors *e)
{
    const spec_contact *c = &s->contact;
    char p[80];
    for (int i = 0; i < c->nmesh; i++)
        if (c->mesh[i].body[0] && !known(s, c->mesh[i].body)) {
            snprintf(p, sizeof p, "contact.meshes[%d].body", i);
            spec_errorf(e, p, "'%s' is not a body of this scenario", c->mesh[i].body);
        }
    for (int i = 0; i < c->nbody; i++)
        if (!known(s, c->body[i])) {
            snprintf(p, sizeof p, "contact.bodies[%d]", i);
            spec_errorf(e, p, "'%s' is not a body of this scenario", c->body[i]);
        }
}
