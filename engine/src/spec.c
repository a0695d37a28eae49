/* Scenario files: the top level, bodies and loads. The neck section is in spec_neck.c. */
#include "spec_internal.h"
#include "partus/anatomy.h"
#include "partus/spec.h"

#include <errno.h>
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *const top_keys[] = {"name", "description", "time_step_s", "duration_s",
                                       "gravity", "bodies", "neck", "loads", "labour", "contact", "bushings", "tissues", NULL};
static const char *const body_keys[] = {"name", "mass_kg", "inertia_kg_m2", "linear_damping_ns_per_m",
                                        "rotational_damping_nms_per_deg", "position_m", "orientation",
                                        "com_m", "velocity_m_per_s", "angular_velocity_deg_per_s",
                                        "fixed", "shape", NULL};
static const char *const shape_keys[] = {"type", "size_m", NULL};
static const char *const head_shape_keys[] = {"type", "bpd_m", "of_m", "sob_m", "mv_m", NULL};
static const char *const orient_keys[] = {"quat_xyzw", "axis", "angle_deg", NULL};
static const char *const load_keys[] = {"body", "frame", "force_n", "torque_nm", "start_s", "end_s", NULL};

static const struct { const char *name; int shape; } shape_names[] = {
    {"sphere", PT_SHAPE_SPHERE}, {"ellipsoid", PT_SHAPE_ELLIPSOID}, {"box", PT_SHAPE_BOX},
    {"capsule", PT_SHAPE_CAPSULE}, {"cylinder", PT_SHAPE_CYLINDER},
};

/* Principal moments of a uniform solid of the given shape and mass. */
static void shape_inertia(int shape, const double s[3], double mass, double out[3])
{
    double a = s[0], b = s[1], c = s[2];
    switch (shape) {
    case PT_SHAPE_SPHERE: out[0] = out[1] = out[2] = 0.4 * mass * a * a; return;
    case PT_SHAPE_ELLIPSOID:
        out[0] = 0.2 * mass * (b * b + c * c);
        out[1] = 0.2 * mass * (a * a + c * c);
        out[2] = 0.2 * mass * (a * a + b * b);
        return;
    case PT_SHAPE_BOX:
        out[0] = mass * (b * b + c * c) / 3.0;
        out[1] = mass * (a * a + c * c) / 3.0;
        out[2] = mass * (a * a + b * b) / 3.0;
        return;
    case PT_SHAPE_CAPSULE: /* approximated by the cylinder of the same overall length */
    case PT_SHAPE_CYLINDER: {
        double r = a, h = 2.0 * b + (shape == PT_SHAPE_CAPSULE ? 2.0 * a : 0.0);
        out[1] = 0.5 * mass * r * r;
        out[0] = out[2] = mass * (3.0 * r * r + h * h) / 12.0;
        return;
    }
    default: out[0] = out[1] = out[2] = 0.0;
    }
}

static void read_orientation(json_t *o, const char *path, double q[4], spec_errors *e)
{
    q[0] = q[1] = q[2] = 0.0;
    q[3] = 1.0;
    if (!o) return;
    if (!spec_expect_object(o, path, e)) return;
    spec_unknown_keys(o, path, orient_keys, e);
    json_t *qv = json_object_get(o, "quat_xyzw");
    char p[256];
    if (qv) {
        spec_path_key(p, sizeof p, path, "quat_xyzw");
        double n2 = 0;
        if (!json_is_array(qv) || json_array_size(qv) != 4) {
            spec_errorf(e, p, "expected four numbers [x, y, z, w]");
            return;
        }
        for (int i = 0; i < 4; i++) {
            json_t *c = json_array_get(qv, (size_t)i);
            if (!json_is_number(c)) { spec_errorf(e, p, "expected four numbers [x, y, z, w]"); return; }
            q[i] = json_number_value(c);
            n2 += q[i] * q[i];
        }
        if (!(n2 > 1e-12) || !isfinite(n2)) { spec_errorf(e, p, "is not a rotation (zero length)"); return; }
        for (int i = 0; i < 4; i++) q[i] /= sqrt(n2);
        return;
    }
    double axis[3], angle;
    static const double yaxis[3] = {0, 1, 0};
    spec_vec3(o, "axis", path, "(unit-less)", -1e9, 1e9, yaxis, 1, axis, e);
    spec_number(o, "angle_deg", path, "deg", -360, 360, 0, 1, &angle, e);
    pt_vec3 a = ptu_v3_load(axis);
    if (ptu_v3_norm(a) < 1e-12) {
        spec_path_key(p, sizeof p, path, "axis");
        spec_errorf(e, p, "is the zero vector; an axis needs a direction");
        return;
    }
    ptu_q_store(q, ptu_q_axis_angle(ptu_v3_normalize(a), angle * PT_DEG));
}

/* The parametric head (partus/anatomy.h) as a tilted ellipsoid; its diameters default to the
 * term neonate's. */
static void read_head_shape(json_t *s, const char *path, spec_body *b, spec_errors *e)
{
    spec_unknown_keys(s, path, head_shape_keys, e);
    pt_head_params hp;
    pt_head_params_default(&hp);
    spec_number(s, "bpd_m", path, "m", 0.06, 0.12, hp.bpd_m, 0, &hp.bpd_m, e);
    spec_number(s, "of_m", path, "m", 0.08, 0.15, hp.of_m, 0, &hp.of_m, e);
    spec_number(s, "sob_m", path, "m", 0.07, 0.13, hp.sob_m, 0, &hp.sob_m, e);
    spec_number(s, "mv_m", path, "m", 0.09, 0.17, hp.mv_m, 0, &hp.mv_m, e);
    double centre[3];
    char msg[256];
    b->shape = PT_SHAPE_ELLIPSOID;
    if (pt_head_ellipsoid(&hp, b->size, b->shape_quat, centre, msg, sizeof msg) != 0) spec_errorf(e, path, "%s", msg);
}

static void read_shape(json_t *s, const char *path, spec_body *b, spec_errors *e)
{
    b->shape = PT_SHAPE_NONE;
    b->shape_quat[3] = 1.0;
    if (!s) return;
    if (!spec_expect_object(s, path, e)) return;
    char type[32];
    if (spec_string(s, "type", path, "", 1, type, sizeof type, e) <= 0) return;
    if (strcmp(type, "head") == 0) {
        read_head_shape(s, path, b, e);
        return;
    }
    spec_unknown_keys(s, path, shape_keys, e);
    for (size_t i = 0; i < sizeof shape_names / sizeof shape_names[0]; i++)
        if (strcmp(type, shape_names[i].name) == 0) b->shape = shape_names[i].shape;
    char p[256];
    spec_path_key(p, sizeof p, path, "type");
    if (b->shape == PT_SHAPE_NONE)
        spec_errorf(e, p, "'%s' is not a shape; use sphere, ellipsoid, box, capsule, cylinder or head", type);
    if (spec_vec3(s, "size_m", path, "m", 0, 2.0, NULL, 1, b->size, e) == 1 && !(b->size[0] > 0)) {
        char ps[256];
        spec_path_key(ps, sizeof ps, path, "size_m");
        spec_errorf(e, ps, "the first size (radius or half-extent x) must be more than 0 m");
    }
}

/* Moments about the body axes of a shape turned by q in the body: the diagonal of R I R^T (the
 * products of inertia of a turned shape are left out). */
static void turned_inertia(const double q[4], const double principal[3], double out[3])
{
    pt_quat r = ptu_q_load(q);
    pt_vec3 ax[3] = {ptu_q_rotate(r, ptu_v3(1, 0, 0)), ptu_q_rotate(r, ptu_v3(0, 1, 0)), ptu_q_rotate(r, ptu_v3(0, 0, 1))};
    for (int i = 0; i < 3; i++) {
        out[i] = 0;
        for (int k = 0; k < 3; k++) {
            double c = i == 0 ? ax[k].x : i == 1 ? ax[k].y : ax[k].z;
            out[i] += principal[k] * c * c;
        }
    }
}

static void read_body(json_t *o, const char *path, spec_body *b, spec_errors *e)
{
    memset(b, 0, sizeof *b);
    if (!spec_expect_object(o, path, e)) return;
    spec_unknown_keys(o, path, body_keys, e);
    spec_string(o, "name", path, "", 1, b->name, sizeof b->name, e);
    spec_number(o, "mass_kg", path, "kg", 1e-3, 1e3, 1.0, 1, &b->mass, e);
    static const double zero[3] = {0, 0, 0};
    int inertia = spec_vec3(o, "inertia_kg_m2", path, "kg m^2", 1e-9, 1e3, zero, 0, b->inertia, e);
    b->inertia_given = inertia != 0; /* given, or given wrongly (already reported) */
    spec_number(o, "linear_damping_ns_per_m", path, "N s/m", 0, 1e6, 0, 0, &b->lin_damp, e);
    double rd;
    spec_number(o, "rotational_damping_nms_per_deg", path, "N m s/deg", 0, 1e4, 0, 0, &rd, e);
    b->rot_damp = rd / PT_DEG;
    spec_vec3(o, "position_m", path, "m", -10, 10, zero, 0, b->pos, e);
    spec_vec3(o, "com_m", path, "m", -1, 1, zero, 0, b->com, e);
    spec_vec3(o, "velocity_m_per_s", path, "m/s", -100, 100, zero, 0, b->vel, e);
    spec_vec3(o, "angular_velocity_deg_per_s", path, "deg/s", -1e5, 1e5, zero, 0, b->angvel, e);
    for (int i = 0; i < 3; i++) b->angvel[i] *= PT_DEG;
    spec_bool(o, "fixed", path, 0, &b->fixed, e);
    char p[256];
    spec_path_key(p, sizeof p, path, "orientation");
    read_orientation(json_object_get(o, "orientation"), p, b->quat, e);
    spec_path_key(p, sizeof p, path, "shape");
    read_shape(json_object_get(o, "shape"), p, b, e);
    if (!b->inertia_given) {
        if (b->shape == PT_SHAPE_NONE) {
            spec_path_key(p, sizeof p, path, "inertia_kg_m2");
            spec_errorf(e, p, "missing; give the principal moments in kg m^2 or a shape to compute them from");
        } else {
            double principal[3];
            shape_inertia(b->shape, b->size, b->mass, principal);
            turned_inertia(b->shape_quat, principal, b->inertia);
        }
    }
}

static void read_load(json_t *o, const char *path, spec_load *l, spec_errors *e)
{
    memset(l, 0, sizeof *l);
    if (!spec_expect_object(o, path, e)) return;
    spec_unknown_keys(o, path, load_keys, e);
    spec_string(o, "body", path, "", 1, l->body, sizeof l->body, e);
    char frame[16];
    spec_string(o, "frame", path, "world", 0, frame, sizeof frame, e);
    char p[256];
    spec_path_key(p, sizeof p, path, "frame");
    if (strcmp(frame, "neck") == 0) l->frame_neck = 1;
    else if (strcmp(frame, "world") != 0)
        spec_errorf(e, p, "'%s' is not a frame; use world or neck", frame);
    static const double zero[3] = {0, 0, 0};
    spec_vec3(o, "force_n", path, "N", -1e4, 1e4, zero, 0, l->force, e);
    spec_vec3(o, "torque_nm", path, "N m", -1e3, 1e3, zero, 0, l->torque, e);
    spec_number(o, "start_s", path, "s", 0, 1e7, 0, 0, &l->start, e);
    spec_number(o, "end_s", path, "s", 0, 1e7, 1e7, 0, &l->end, e);
    if (l->end < l->start) {
        spec_path_key(p, sizeof p, path, "end_s");
        spec_errorf(e, p, "%g s is before start_s %g s", l->end, l->start);
    }
}

static int body_named(const pt_spec *s, const char *name)
{
    for (int i = 0; i < s->nbody; i++)
        if (strcmp(s->body[i].name, name) == 0) return i;
    return -1;
}

/* A tissue's relative file name resolves against the scenario's data directory. */
static void resolve_tissue_file(char *name, size_t size, const char *data_dir, const char *path, const char *key,
                                spec_errors *e)
{
    if (!name[0]) return;
    char full[1024], p[96];
    snprintf(p, sizeof p, "%s.%s", path, key);
    int n = name[0] == '/' ? snprintf(full, sizeof full, "%s", name) : snprintf(full, sizeof full, "%s/%s", data_dir, name);
    if (n < 0 || (size_t)n >= size) {
        spec_errorf(e, p, "the resolved path is longer than %zu characters", size - 1);
        return;
    }
    if (access(full, R_OK) != 0) {
        spec_errorf(e, p, "cannot read %s (relative names resolve against %s)", full, data_dir);
        return;
    }
    memcpy(name, full, (size_t)n + 1);
}

static void read_tissues(json_t *list, pt_spec *s, spec_errors *e)
{
    if (!list) return;
    if (!json_is_array(list) || json_array_size(list) > PT_SPEC_MAX_TISSUE) {
        spec_errorf(e, "tissues", "expected a list of at most %d tissues", PT_SPEC_MAX_TISSUE);
        return;
    }
    size_t i;
    json_t *t;
    json_array_foreach(list, i, t) {
        char p[64];
        spec_path_index(p, sizeof p, "tissues", (int)i);
        spec_tissue *st = &s->tissue[s->ntissue++];
        spec_read_tissue(t, p, st, e);
        resolve_tissue_file(st->mesh_file, sizeof st->mesh_file, s->data_dir, p, "mesh", e);
        resolve_tissue_file(st->fix_surface, sizeof st->fix_surface, s->data_dir, p, "fix_surface", e);
        for (int j = 0; j < st->ncontact; j++)
            if (body_named(s, st->contact[j]) < 0) {
                char q[96];
                snprintf(q, sizeof q, "%s.contact_bodies[%d]", p, j);
                spec_errorf(e, q, "'%s' is not a body of this scenario", st->contact[j]);
            }
        for (int j = 0; j + 1 < s->ntissue; j++)
            if (strcmp(s->tissue[j].name, st->name) == 0) {
                char q[96];
                snprintf(q, sizeof q, "%s.name", p);
                spec_errorf(e, q, "'%s' names an earlier tissue too; names must be unique", st->name);
            }
    }
}

static void read_top(json_t *root, pt_spec *s, spec_errors *e)
{
    if (!spec_expect_object(root, "", e)) return;
    spec_unknown_keys(root, "", top_keys, e);
    spec_string(root, "name", "", "scenario", 0, s->name, sizeof s->name, e);
    spec_number(root, "time_step_s", "", "s", 1e-6, 0.05, 1e-3, 0, &s->dt, e);
    spec_number(root, "duration_s", "", "s", 0, 1e6, 0, 0, &s->duration, e);
    json_t *g = json_object_get(root, "gravity");
    if (g && !json_is_boolean(g)) spec_errorf(e, "gravity", "expected true or false");
    /* the pelvis frame's +y is cranial along the inlet axis; a standing mother's vertical is
       close to it, so gravity pulls towards -y unless a scene tilts the pelvis */
    if (json_is_true(g)) { s->gravity[0] = 0; s->gravity[1] = -9.81; s->gravity[2] = 0; }

    json_t *bodies = json_object_get(root, "bodies");
    if (!json_is_array(bodies) || json_array_size(bodies) == 0) {
        spec_errorf(e, "bodies", "missing or empty; a list of at least one body is required");
    } else if (json_array_size(bodies) > PT_SPEC_MAX_BODY) {
        spec_errorf(e, "bodies", "has %zu bodies; at most %d are allowed", json_array_size(bodies), PT_SPEC_MAX_BODY);
    } else {
        size_t i;
        json_t *b;
        json_array_foreach(bodies, i, b) {
            char p[64];
            spec_path_index(p, sizeof p, "bodies", (int)i);
            read_body(b, p, &s->body[s->nbody], e);
            char pn[80];
            spec_path_key(pn, sizeof pn, p, "name");
            if (s->body[s->nbody].name[0] && body_named(s, s->body[s->nbody].name) >= 0)
                spec_errorf(e, pn, "'%s' names an earlier body too; names must be unique", s->body[s->nbody].name);
            s->nbody++;
        }
    }

    json_t *neck = json_object_get(root, "neck");
    if (neck) {
        s->has_neck = 1;
        spec_read_neck(neck, s->data_dir, s, e);
    }

    json_t *bushings = json_object_get(root, "bushings");
    if (bushings) spec_read_bushings(bushings, s, e);

    json_t *labour = json_object_get(root, "labour");
    if (labour) {
        s->has_labour = 1;
        spec_read_labour(labour, s, e);
    }

    json_t *loads = json_object_get(root, "loads");
    if (loads && (!json_is_array(loads) || json_array_size(loads) > PT_SPEC_MAX_LOAD)) {
        spec_errorf(e, "loads", "expected a list of at most %d loads", PT_SPEC_MAX_LOAD);
    } else if (loads) {
        size_t i;
        json_t *l;
        json_array_foreach(loads, i, l) {
            char p[64];
            spec_path_index(p, sizeof p, "loads", (int)i);
            spec_load *ld = &s->load[s->nload++];
            read_load(l, p, ld, e);
            char pb[80];
            spec_path_key(pb, sizeof pb, p, "body");
            if (ld->body[0] && body_named(s, ld->body) < 0)
                spec_errorf(e, pb, "'%s' is not a body of this scenario", ld->body);
            if (ld->frame_neck && !s->has_neck)
                spec_errorf(e, p, "frame 'neck' needs a neck section");
        }
    }

    read_tissues(json_object_get(root, "tissues"), s, e);

    json_t *contact = json_object_get(root, "contact");
    if (contact) {
        spec_read_contact(contact, s->data_dir, &s->contact, e);
        spec_check_contact_bodies(s, e);
    }
}

static pt_spec *parse(const char *json, size_t len, const char *data_dir, char *err, size_t errsz)
{
    spec_errors e = {err, errsz, 0, 0};
    if (err && errsz) err[0] = 0;
    json_error_t je;
    json_t *root = json_loadb(json, len, JSON_REJECT_DUPLICATES, &je);
    if (!root) {
        spec_errorf(&e, "(file)", "not valid JSON at line %d, column %d: %s", je.line, je.column, je.text);
        return NULL;
    }
    pt_spec *s = calloc(1, sizeof *s);
    if (!s) {
        json_decref(root);
        spec_errorf(&e, "(file)", "out of memory");
        return NULL;
    }
    snprintf(s->data_dir, sizeof s->data_dir, "%s", data_dir);
    read_top(root, s, &e);
    json_decref(root);
    if (e.count) {
        free(s);
        return NULL;
    }
    return s;
}

static void default_data_dir(char *out, size_t outsz, const char *scenario_path)
{
    const char *env = getenv("PARTUS_DATA_DIR");
    if (env && env[0]) { snprintf(out, outsz, "%s", env); return; }
    if (!scenario_path) { snprintf(out, outsz, "assets/data"); return; }
    char copy[512];
    snprintf(copy, sizeof copy, "%s", scenario_path);
    /* scenarios live in assets/scenarios/, their data beside in assets/data/ */
    snprintf(out, outsz, "%s/../data", dirname(copy));
}

pt_spec *pt_spec_parse(const char *json, size_t len, char *err, size_t errsz)
{
    char dir[512];
    default_data_dir(dir, sizeof dir, NULL);
    return parse(json, len, dir, err, errsz);
}

pt_spec *pt_spec_load(const char *path, char *err, size_t errsz)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        if (err && errsz) snprintf(err, errsz, "%s: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    enum { MAX_SCENARIO = 4 << 20 };
    char *buf = malloc(MAX_SCENARIO);
    size_t n = buf ? fread(buf, 1, MAX_SCENARIO, f) : 0;
    int too_big = buf && n == MAX_SCENARIO;
    fclose(f);
    if (!buf || too_big) {
        if (err && errsz) snprintf(err, errsz, "%s: %s", path, buf ? "larger than 4 MiB" : "out of memory");
        free(buf);
        return NULL;
    }
    char dir[512];
    default_data_dir(dir, sizeof dir, path);
    pt_spec *s = parse(buf, n, dir, err, errsz);
    free(buf);
    return s;
}

void pt_spec_free(pt_spec *spec) { free(spec); }

double pt_spec_duration(const pt_spec *spec) { return spec->duration; }
