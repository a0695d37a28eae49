/* A scenario's tissue given by "anatomy": generated around the named pelvis, its attachment
 * nodes held (with a fix_plane's nodes on top), the same mesh as the generator gives directly;
 * bad entries name their JSON paths; a pelvis that cannot be built leaves nothing behind. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "partus/anatomy_tissue.h"
#include "spec_tissue.h"

static int read(const char *text, spec_tissue *t, char *buf, size_t n)
{
    json_error_t je;
    json_t *o = json_loads(text, 0, &je);
    CHECK_MSG(o != NULL, "%s", je.text);
    buf[0] = 0;
    spec_errors e = {buf, n, 0, 0};
    spec_read_tissue(o, "tissues[0]", t, &e);
    json_decref(o);
    return e.count;
}

static int held(const pt_tled_model *m)
{
    int n = 0;
    for (int i = 0; i < m->nnode; i++) n += m->dmask[i] == 7;
    return n;
}

static void anatomy_entry_builds(void)
{
    spec_tissue t;
    char buf[2048], err[512];
    int ne = read("{\"name\": \"floor\", \"anatomy\": {\"kind\": \"pelvic_floor\", \"pelvis\": \"android\"},"
                  " \"shear_pa\": 50000}",
                  &t, buf, sizeof buf);
    CHECK_MSG(ne == 0, "%s", buf);
    pt_tetmesh mesh;
    pt_tled_model m;
    anat_pelves pelves = {0};
    CHECK_MSG(tissue_build(&t, &pelves, &mesh, &m, err, sizeof err) == 0, "%s", err);
    /* The generator directly, for the same pelvis: the same mesh and attachment nodes. */
    pt_pelvimetry p;
    pt_pelvis pv;
    pt_pelvimetry_preset(PTT_ANDROID, &p);
    CHECK_EQ_INT(pt_anatomy_pelvis_procedural(&p, &pv, err, sizeof err), 0);
    pt_tetmesh ref;
    int *fixed, nfixed;
    CHECK_EQ_INT(pt_anatomy_tissue(&pv, PTT_TISSUE_PELVIC_FLOOR, 0, &ref, &fixed, &nfixed, err, sizeof err), 0);
    CHECK_EQ_INT(m.nelem, ref.nelem);
    CHECK_EQ_INT(m.nnode, ref.nnode);
    CHECK(memcmp(mesh.node, ref.node, sizeof(double) * 3 * (size_t)ref.nnode) == 0);
    CHECK_EQ_INT(held(&m), nfixed);
    for (int i = 0; i < nfixed; i++) CHECK(m.dmask[fixed[i]] == 7);
    CHECK_NEAR(m.material.shear, 50000, 0);
    /* A plane adds its nodes to the attachments: everything below y = -5 cm as well. */
    int below = 0, both = 0;
    for (int n = 0; n < ref.nnode; n++)
        if (ref.node[3 * n + 1] <= -0.05) {
            below++;
            for (int i = 0; i < nfixed; i++) both += fixed[i] == n;
        }
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
    ne = read("{\"name\": \"floor\", \"anatomy\": {\"kind\": \"pelvic_floor\", \"pelvis\": \"android\", \"resolution\": \"coarse\"},"
              " \"fix_plane\": {\"normal\": [0, 1, 0], \"offset_m\": -0.05}}",
              &t, buf, sizeof buf);
    CHECK_MSG(ne == 0, "%s", buf);
    CHECK_MSG(tissue_build(&t, &pelves, &mesh, &m, err, sizeof err) == 0, "%s", err);
    CHECK(below > 0);
    CHECK_EQ_INT(held(&m), nfixed + below - both);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
    free(fixed);
    pt_tetmesh_free(&ref);
    pt_anatomy_pelvis_free(&pv);
    /* Full resolution and the other kinds. */
    ne = read("{\"name\": \"ligaments\", \"anatomy\": {\"kind\": \"sacrospinous\", \"resolution\": \"full\"}}", &t, buf,
              sizeof buf);
    CHECK_MSG(ne == 0, "%s", buf);
    CHECK_MSG(tissue_build(&t, &pelves, &mesh, &m, err, sizeof err) == 0, "%s", err);
    CHECK_EQ_INT(m.nelem, 8640);
    CHECK(held(&m) > 50);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
    ne = read("{\"name\": \"cervix\", \"anatomy\": {\"kind\": \"cervix\", \"pelvis\": \"platypelloid\"}}", &t, buf, sizeof buf);
    CHECK_MSG(ne == 0, "%s", buf);
    CHECK_MSG(tissue_build(&t, &pelves, &mesh, &m, err, sizeof err) == 0, "%s", err);
    CHECK_EQ_INT(m.nelem, 1920);
    pt_tled_model_free(&m);
    pt_tetmesh_free(&mesh);
    anat_pelves_free(&pelves);
}

static void bad_entries_are_named(void)
{
    spec_tissue t;
    char buf[4096];
    struct {
        const char *json, *want;
    } bad[] = {
        {"{\"anatomy\": {\"kind\": \"perineum\"}}", "tissues[0].anatomy.kind: 'perineum' is not a tissue"},
        {"{\"anatomy\": {}}", "tissues[0].anatomy.kind"},
        {"{\"anatomy\": {\"kind\": \"cervix\", \"pelvis\": \"oval\"}}",
         "tissues[0].anatomy.pelvis: 'oval' is not a pelvis; use gynecoid, android, anthropoid, platypelloid or vhf"},
        {"{\"anatomy\": {\"kind\": \"cervix\", \"resolution\": \"fine\"}}",
         "tissues[0].anatomy.resolution: 'fine' is not a resolution"},
        {"{\"anatomy\": {\"kind\": \"cervix\", \"pelvis\": 3}}", "tissues[0].anatomy.pelvis"},
        {"{\"anatomy\": {\"kind\": \"cervix\", \"decimated\": \"yes\"}}", "tissues[0].anatomy.decimated"},
        {"{\"anatomy\": {\"kind\": \"cervix\", \"colour\": 1}}", "tissues[0].anatomy.colour"},
        {"{\"anatomy\": \"pelvic_floor\"}", "tissues[0].anatomy"},
        {"{\"anatomy\": {\"kind\": \"cervix\"}, \"mesh\": \"x.msh\"}", "tissues[0].mesh: give exactly one"},
        {"{\"anatomy\": {\"kind\": \"cervix\"}, \"box\": {\"hi_m\": [1, 1, 1]}}", "tissues[0].mesh: give exactly one"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        int ne = read(bad[k].json, &t, buf, sizeof buf);
        CHECK_MSG(ne > 0 && strstr(buf, bad[k].want) != NULL, "%s: errors lack \"%s\":\n%s", bad[k].json, bad[k].want, buf);
    }
}

/* The VHF pelvis from a directory that is not there: an error naming the tissue, nothing built. */
static void missing_pelvis_fails_cleanly(void)
{
    const char *old = getenv("PARTUS_ANATOMY_DIR");
    char *saved = old ? strdup(old) : NULL;
    setenv("PARTUS_ANATOMY_DIR", "/nonexistent/anatomy", 1);
    spec_tissue t;
    char buf[1024], err[512];
    CHECK_EQ_INT(read("{\"name\": \"floor\", \"anatomy\": {\"kind\": \"pelvic_floor\", \"pelvis\": \"vhf\"}}", &t, buf,
                      sizeof buf),
                 0);
    pt_tetmesh mesh;
    pt_tled_model m;
    anat_pelves pelves = {0};
    CHECK(tissue_build(&t, &pelves, &mesh, &m, err, sizeof err) != 0);
    CHECK_MSG(strstr(err, "tissue 'floor': ") == err && strstr(err, "/nonexistent/anatomy") != NULL, "message: %s", err);
    CHECK(mesh.node == NULL && m.x0 == NULL);
    anat_pelves_free(&pelves);
    if (saved) setenv("PARTUS_ANATOMY_DIR", saved, 1);
    else unsetenv("PARTUS_ANATOMY_DIR");
    free(saved);
}

/* One compile builds each pelvis once however many parts name it; a pelvis that failed to
 * build is tried again and fails again, rather than standing in the cache half made. */
static void a_pelvis_named_twice_is_built_once(void)
{
    char err[512];
    anat_pelves pelves = {0};
    const pt_pelvis *a = anat_pelves_get(&pelves, PTT_GYNECOID, 0, err, sizeof err);
    CHECK_MSG(a != NULL, "%s", err);
    const pt_trimesh *sacrum = a ? a->bone[PTT_SACRUM] : NULL;
    CHECK(anat_pelves_get(&pelves, PTT_GYNECOID, 1, err, sizeof err) == a);
    CHECK(a && a->bone[PTT_SACRUM] == sacrum);
    const pt_pelvis *b = anat_pelves_get(&pelves, PTT_ANDROID, 0, err, sizeof err);
    CHECK(b != NULL && b != a);
    CHECK(a && b && a->measured.conjugate_m != b->measured.conjugate_m);
    CHECK(anat_pelves_get(&pelves, -1, 0, err, sizeof err) == NULL);
    CHECK_MSG(strstr(err, "unknown source") != NULL, "message: %s", err);

    const char *old = getenv("PARTUS_ANATOMY_DIR");
    char *saved = old ? strdup(old) : NULL;
    setenv("PARTUS_ANATOMY_DIR", "/nonexistent/anatomy", 1);
    for (int k = 0; k < 2; k++) {
        err[0] = 0;
        CHECK(anat_pelves_get(&pelves, ANAT_SOURCE_VHF, 0, err, sizeof err) == NULL);
        CHECK_MSG(strstr(err, "/nonexistent/anatomy") != NULL, "try %d: %s", k, err);
    }
    if (saved) setenv("PARTUS_ANATOMY_DIR", saved, 1);
    else unsetenv("PARTUS_ANATOMY_DIR");
    free(saved);
    anat_pelves_free(&pelves);
    CHECK(pelves.built[PTT_GYNECOID] == 0 && pelves.pelvis[PTT_GYNECOID].bone[0] == NULL);
}

CHECK_MAIN("spec_tissue", CASE(anatomy_entry_builds), CASE(bad_entries_are_named), CASE(missing_pelvis_fails_cleanly),
           CASE(a_pelvis_named_twice_is_built_once))
