/* The scenario's contact section: every kind of bad input gets an error naming its JSON path
 * (and compiles nothing); a good section compiles with the meshes and pairs it describes. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "contact_model.h"
#include "partus/anatomy.h"
#include "partus/partus.h"

static char json[4096];

static const char *scene(const char *contact, const char *head_shape)
{
    snprintf(json, sizeof json,
             "{\"name\": \"s\", \"bodies\": ["
             " {\"name\": \"pelvis\", \"mass_kg\": 10, \"fixed\": true, \"inertia_kg_m2\": [1, 1, 1]},"
             " {\"name\": \"head\", \"mass_kg\": 1.5, %s}], \"contact\": %s}",
             head_shape, contact);
    return json;
}

static const char *HEAD = "\"shape\": {\"type\": \"ellipsoid\", \"size_m\": [0.047, 0.05, 0.0575]}";
static const char *GRID = "\"grid\": {\"size_m\": [1, 0, 1]}";

/* Spec errors: parsing fails with each needle in the message. */
static void spec_fails(const char *contact, const char *needle)
{
    char err[2048] = "";
    const char *text = scene(contact, HEAD);
    pt_spec *s = pt_spec_parse(text, strlen(text), err, sizeof err);
    CHECK_MSG(s == NULL, "accepted: %s", contact);
    CHECK_MSG(strstr(err, needle) != NULL, "error \"%s\" lacks \"%s\"", err, needle);
    pt_spec_free(s);
}

static void bad_sections_are_named(void)
{
    spec_fails("[]", "contact: is an array; expected an object");
    spec_fails("{}", "contact.meshes: expected a list of 1 to 8");
    spec_fails("{\"meshes\": []}", "contact.meshes");
    spec_fails("{\"stifness_n_per_m\": 1e4, \"meshes\": [{\"body\": \"pelvis\", \"grid\": {\"size_m\": [1, 0, 1]}}]}",
               "contact.stifness_n_per_m: unknown field");
    spec_fails("{\"friction\": -1, \"meshes\": [{\"body\": \"pelvis\", \"grid\": {\"size_m\": [1, 0, 1]}}]}",
               "contact.friction");
    spec_fails("{\"meshes\": [{\"body\": \"womb\", \"grid\": {\"size_m\": [1, 0, 1]}}]}",
               "contact.meshes[0].body: 'womb' is not a body");
    spec_fails("{\"meshes\": [{\"body\": \"pelvis\"}]}", "contact.meshes[0]: needs exactly one of obj, funnel, grid or pelvis");
    spec_fails("{\"meshes\": [{\"body\": \"pelvis\", \"obj\": \"a.obj\", \"grid\": {\"size_m\": [1, 0, 1]}}]}",
               "needs exactly one of obj, funnel, grid or pelvis (has 2)");
    spec_fails("{\"meshes\": [{\"body\": \"pelvis\", \"pelvis\": {\"bone\": \"sacrum\"}}]}",
               "contact.meshes[0].pelvis.source");
    spec_fails("{\"meshes\": [{\"body\": \"pelvis\", \"pelvis\": {\"source\": \"oval\"}}]}",
               "contact.meshes[0].pelvis.source: 'oval' is not a pelvis; use gynecoid, android, anthropoid, platypelloid or vhf");
    spec_fails("{\"meshes\": [{\"body\": \"pelvis\", \"pelvis\": {\"source\": \"android\", \"bone\": \"femur\"}}]}",
               "contact.meshes[0].pelvis.bone: 'femur' is not a bone; use hip_left, hip_right, sacrum, coccyx or all");
    spec_fails("{\"meshes\": [{\"body\": \"pelvis\", \"pelvis\": {\"source\": \"android\", \"decimated\": 1}}]}",
               "contact.meshes[0].pelvis.decimated");
    spec_fails("{\"meshes\": [{\"body\": \"pelvis\", \"pelvis\": {\"source\": \"android\", \"side\": 1}}]}",
               "contact.meshes[0].pelvis.side: unknown field");
    spec_fails("{\"meshes\": [{\"body\": \"pelvis\", \"pelvis\": \"gynecoid\"}]}", "contact.meshes[0].pelvis");
    spec_fails("{\"meshes\": [{\"body\": \"pelvis\", \"obj\": \"/nonexistent/pelvis.obj\"}]}",
               "contact.meshes[0].obj: cannot read mesh file /nonexistent/pelvis.obj");
    spec_fails("{\"meshes\": [{\"body\": \"pelvis\", \"funnel\": {\"top_radius_m\": 0.08}}]}",
               "contact.meshes[0].funnel.bottom_radius_m");
    spec_fails("{\"meshes\": [{\"body\": \"pelvis\", \"funnel\": {\"top_radius_m\": 0.08, \"bottom_radius_m\": 0.03,"
               " \"height_m\": 0.1, \"segments\": 2.5}}]}",
               "contact.meshes[0].funnel.segments");
    spec_fails("{\"meshes\": [{\"body\": \"pelvis\", \"grid\": {\"size_m\": [1, 0, 0]}}]}",
               "contact.meshes[0].grid.size_m: x and z sizes must be positive");
    spec_fails("{\"bodies\": [\"ghost\"], \"meshes\": [{\"body\": \"pelvis\", \"grid\": {\"size_m\": [1, 0, 1]}}]}",
               "contact.bodies[0]: 'ghost' is not a body");
    spec_fails("{\"meshes\": [{\"body\": \"pelvis\", \"orientation\": {\"axis\": [0, 0, 0], \"angle_deg\": 10},"
               " \"grid\": {\"size_m\": [1, 0, 1]}}]}",
               "contact.meshes[0].orientation: axis is the zero vector");
}

/* Compile errors: the spec is valid but the scene cannot collide. */
static void compile_fails(const char *contact, const char *head_shape, const char *needle)
{
    char err[2048] = "";
    const char *text = scene(contact, head_shape);
    pt_spec *s = pt_spec_parse(text, strlen(text), err, sizeof err);
    CHECK_MSG(s != NULL, "spec: %s", err);
    if (!s) return;
    pt_model *m = pt_compile(s, err, sizeof err);
    CHECK_MSG(m == NULL, "compiled: %s", contact);
    CHECK_MSG(strstr(err, needle) != NULL, "error \"%s\" lacks \"%s\"", err, needle);
    pt_model_free(m);
    pt_spec_free(s);
}

static void scenes_that_cannot_collide(void)
{
    char c[512];
    snprintf(c, sizeof c, "{\"bodies\": [\"head\"], \"meshes\": [{\"body\": \"pelvis\", %s}]}", GRID);
    compile_fails(c, "\"inertia_kg_m2\": [0.01, 0.01, 0.01]", "'head' has no shape to collide with");
    snprintf(c, sizeof c, "{\"meshes\": [{\"body\": \"head\", %s}]}", GRID);
    compile_fails(c, HEAD, "no body can touch a mesh");
    /* An OBJ that exists but is not a mesh: the loader's line-numbered error, with the body. */
    char path[] = "/tmp/partus_bad_obj_XXXXXX";
    int fd = mkstemp(path);
    FILE *f = fdopen(fd, "w");
    fputs("v 0 0 0\nv 1 0 0\nf 1 2 3\n", f);
    fclose(f);
    snprintf(c, sizeof c, "{\"meshes\": [{\"body\": \"pelvis\", \"obj\": \"%s\"}]}", path);
    compile_fails(c, HEAD, "line 3: face refers to vertex 3 of 2");
    remove(path);
}

static void good_section_compiles(void)
{
    char c[1024], err[2048] = "";
    snprintf(c, sizeof c,
             "{\"stiffness_n_per_m\": 5e4, \"friction\": 0.4, \"meshes\": [{\"body\": \"pelvis\", \"scale\": [2, 1, 2], %s},"
             " {\"body\": \"pelvis\", \"funnel\": {\"top_radius_m\": 0.08, \"bottom_radius_m\": 0.03, \"height_m\": 0.1,"
             " \"segments\": 12, \"rings\": 3}}]}",
             GRID);
    const char *text = scene(c, HEAD);
    pt_spec *s = pt_spec_parse(text, strlen(text), err, sizeof err);
    CHECK_MSG(s != NULL, "spec: %s", err);
    if (!s) return;
    pt_model *m = pt_compile(s, err, sizeof err);
    CHECK_MSG(m != NULL, "compile: %s", err);
    if (m) {
        const pt_contact_model *cm = m->contact;
        CHECK_EQ_INT(cm->nmesh, 2);
        CHECK_EQ_INT(cm->npair, 2);
        CHECK_EQ_INT(cm->mesh[0].mesh.ntri, 2 * 10 * 10);
        CHECK_EQ_INT(cm->mesh[1].mesh.ntri, 4 * 12 * 3 + 4 * 12);
        double lo[3], hi[3];
        ptu_trimesh_bounds(&cm->mesh[0].mesh, lo, hi);
        CHECK_NEAR(hi[0] - lo[0], 2.0, 1e-12); /* scaled */
        CHECK_NEAR(cm->params.stiffness, 5e4, 0);
        CHECK_NEAR(cm->params.tangent_stiffness, 5e4, 0); /* defaults to the normal one */
        CHECK_NEAR(cm->params.friction, 0.4, 0);
        pt_model_free(m);
    }
    pt_spec_free(s);
}

/* Pelvis meshes: each bone as the procedural pelvis builds it, placed in the pelvis frame and
 * then moved like any mesh; "all" is the four bones in one mesh. */
static void pelvis_meshes_compile(void)
{
    char err[2048] = "";
    pt_pelvimetry p;
    pt_pelvis pv;
    pt_pelvimetry_preset(PTT_ANDROID, &p);
    CHECK_EQ_INT(pt_anatomy_pelvis_procedural(&p, &pv, err, sizeof err), 0);
    const char *c = "{\"meshes\": [{\"body\": \"pelvis\", \"pelvis\": {\"source\": \"android\", \"bone\": \"hip_left\"}},"
                    " {\"body\": \"pelvis\", \"pelvis\": {\"source\": \"android\", \"bone\": \"coccyx\"}, \"position_m\": [0, 0.01, 0]},"
                    " {\"body\": \"pelvis\", \"pelvis\": {\"source\": \"android\"}}]}";
    const char *text = scene(c, HEAD);
    pt_spec *s = pt_spec_parse(text, strlen(text), err, sizeof err);
    CHECK_MSG(s != NULL, "spec: %s", err);
    pt_model *m = s ? pt_compile(s, err, sizeof err) : NULL;
    CHECK_MSG(m != NULL, "compile: %s", err);
    if (m) {
        const pt_contact_model *cm = m->contact;
        CHECK_EQ_INT(cm->nmesh, 3);
        CHECK_EQ_INT(cm->mesh[0].mesh.ntri, pv.bone[PTT_HIP_LEFT]->ntri);
        CHECK_NEAR(cm->mesh[0].mesh.vert[0], pv.bone[PTT_HIP_LEFT]->vert[0], 1e-15);
        CHECK_NEAR(cm->mesh[0].mesh.vert[4], pv.bone[PTT_HIP_LEFT]->vert[4], 1e-15);
        CHECK_EQ_INT(cm->mesh[1].mesh.ntri, pv.bone[PTT_COCCYX]->ntri);
        CHECK_NEAR(cm->mesh[1].pos[1], 0.01, 0);
        int all = 0;
        for (int b = 0; b < PTT_PELVIS_NBONE; b++) all += pv.bone[b]->ntri;
        CHECK_EQ_INT(cm->mesh[2].mesh.ntri, all);
        pt_model_free(m);
    }
    pt_spec_free(s);
    pt_anatomy_pelvis_free(&pv);
    /* The Visible Human Female pelvis from a directory that is not there fails to compile. */
    const char *old = getenv("PARTUS_ANATOMY_DIR");
    char *saved = old ? strdup(old) : NULL;
    setenv("PARTUS_ANATOMY_DIR", "/nonexistent/anatomy", 1);
    compile_fails("{\"meshes\": [{\"body\": \"pelvis\", \"pelvis\": {\"source\": \"vhf\", \"bone\": \"sacrum\"}}]}", HEAD,
                  "contact mesh on 'pelvis': ");
    if (saved) setenv("PARTUS_ANATOMY_DIR", saved, 1);
    else unsetenv("PARTUS_ANATOMY_DIR");
    free(saved);
}

CHECK_MAIN("contact_spec", CASE(bad_sections_are_named), CASE(scenes_that_cannot_collide), CASE(good_section_compiles),
           CASE(pelvis_meshes_compile))
