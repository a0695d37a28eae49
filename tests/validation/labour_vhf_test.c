/* The default labour scene in the Visible Human Female pelvis (assets/scenarios/labour-lot-vhf.json;
 * skipped, with a note, when no mirror of it is configured). The scenario places the mobile
 * sacrum and coccyx at this pelvis's own joints and its interspinous plane at its spines: the
 * first case checks those numbers against the pelvis as Partus measures it, so that the file
 * cannot drift from the anatomy. The second runs the scene to the delivery: the head descends,
 * engages and flexes, is born, and the trunk follows, as in the procedural pelvis (the thesis's
 * default LOT delivers, 4.7), with no step refused. The third does the same with the fetus in
 * ROT, which in this pelvis is not LOT's mirror, with at most a few steps refused. The
 * levator's largest stretch, 4.6 as the trunk passes the pubis, is above the 3.26 that Lien et
 * al. (2004) give for its most stretched part in a real birth; the bound of 6 catches a levator
 * torn apart, not that. Refused steps used to stall the LOT scene for good from 105.5 s, when
 * the trunk came to lie on the levator's attachment to the pubis, and cost ROT 311 steps
 * (tissue_scene_test.c has both cases on their own). The fourth runs the scene from the public
 * release's GLB alone, whose pelvis the engine decimates itself, against the mirror's parts. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "partus/anatomy.h"
#include "release_dir.h"
#include "scene.h"

#define SCENE "assets/scenarios/labour-lot-vhf.json"

static int have_mirror(void)
{
    char buf[1024], p[1200];
    const char *dir = pt_anatomy_dir(getenv("PARTUS_ROOT"), buf, sizeof buf);
    snprintf(p, sizeof p, "%s/VH_F_sacrum_12k.obj", dir ? dir : "");
    if (dir && access(p, R_OK) == 0) return 1;
    printf("note: no Visible Human Female mirror (PARTUS_ANATOMY_DIR), skipped\n");
    return 0;
}

static double dist(const double *a, pt_vec3 b)
{
    return sqrt((a[0] - b.x) * (a[0] - b.x) + (a[1] - b.y) * (a[1] - b.y) + (a[2] - b.z) * (a[2] - b.z));
}

static void the_scene_sits_on_the_pelvis_it_names(void)
{
    if (!have_mirror()) return;
    pt_model *m = scene_file(SCENE);
    pt_pelvis pv;
    char err[512];
    int rc = pt_anatomy_pelvis_vhf(NULL, 1, &pv, err, sizeof err);
    CHECK_MSG(rc == 0, "%s", err);
    if (!m || rc != 0) {
        pt_model_free(m);
        return;
    }
    int sacrum = pt_body_index(m, "sacrum"), coccyx = pt_body_index(m, "coccyx");
    double si = dist(&m->body_pos0[3 * sacrum], pv.sacroiliac.origin);
    double sc = dist(&m->body_pos0[3 * coccyx], pv.sacrococcygeal.origin);
    double spines = m->spines_y - 0.5 * (pv.lm.spine_l.y + pv.lm.spine_r.y);
    printf("sacrum %.2f mm from the sacroiliac axis, coccyx %.2f mm from the sacrococcygeal joint, interspinous plane "
           "%.2f mm off the spines\n",
           1000 * si, 1000 * sc, 1000 * spines);
    CHECK(si < 2e-4);
    CHECK(sc < 2e-4);
    CHECK(fabs(spines) < 2e-4);
    /* the sacrococcygeal bushing's anchor on the sacrum is the coccyx's place */
    int k = -1;
    for (int b = 0; b < m->nbushing; b++)
        if (strcmp(m->bushing_name[b], "sacrococcygeal") == 0) k = b;
    CHECK(k >= 0);
    if (k >= 0) {
        const double *a = &m->bushing_parent_pos[3 * k], *s = &m->body_pos0[3 * sacrum];
        double at[3] = {s[0] + a[0], s[1] + a[1], s[2] + a[2]};
        CHECK(dist(at, pv.sacrococcygeal.origin) < 2e-4);
    }
    pt_tissue_info ti;
    CHECK_EQ_INT(pt_tissue_get(m, 0, &ti), PT_OK);
    CHECK_EQ_INT(ti.nelem, 2112);
    pt_anatomy_pelvis_free(&pv);
    pt_model_free(m);
}

/* The scene, or with the fetus in ROT when rot: the text of the file with its one position
 * replaced. */
static pt_model *scene(int rot)
{
    if (!rot) return scene_file(SCENE);
    char *buf = scene_text(SCENE);
    if (!buf) return NULL;
    char *at = strstr(buf, "\"fetal_position\": \"LOT\"");
    CHECK(at != NULL);
    if (!at) return NULL;
    memcpy(strstr(at, "LOT"), "ROT", 3);
    return scene_compile(buf);
}

static const int order[] = {PT_EV_DESCENT, PT_EV_ENGAGEMENT, PT_EV_FLEXION, PT_EV_HEAD_BORN, PT_EV_EXPULSION};
#define NORDER ((int)(sizeof order / sizeof order[0]))

typedef struct {
    double t[NORDER], stretch, arrest;
    long refused;
} outcome;

/* Runs the scene (in ROT when rot) until the trunk is delivered, or 240 s. */
static int run(int rot, const char *what, outcome *o)
{
    pt_model *m = scene(rot);
    if (!m) return -1;
    pt_data *d = pt_data_create(m);
    long n = (long)(240 / m->dt + 0.5);
    o->stretch = 0;
    for (long i = 0; i < n && pt_event_time(m, d, PT_EV_EXPULSION) < 0; i++) {
        pt_step(m, d);
        if (i % 100 == 0) o->stretch = fmax(o->stretch, pt_tissue_max_stretch(m, d, 0, NULL));
    }
    printf("labour-lot-vhf%s:", what);
    for (int k = 0; k < NORDER; k++) {
        o->t[k] = pt_event_time(m, d, order[k]);
        printf(" %s %.1f s", pt_event_name(order[k]), o->t[k]);
    }
    o->arrest = pt_event_time(m, d, PT_EV_ARREST);
    o->refused = (long)d->warnings;
    printf("; largest levator stretch %.2f; %ld steps refused\n", o->stretch, o->refused);
    pt_data_free(d);
    pt_model_free(m);
    return 0;
}

static void check_in_order(const outcome *o)
{
    for (int k = 0; k < NORDER; k++) {
        CHECK_MSG(o->t[k] >= 0, "no %s", pt_event_name(order[k]));
        if (k > 0)
            CHECK_MSG(o->t[k] > o->t[k - 1], "%s before %s", pt_event_name(order[k]), pt_event_name(order[k - 1]));
    }
    CHECK(o->arrest < 0);
}

static void delivered(int rot)
{
    outcome o;
    if (!have_mirror() || run(rot, rot ? " in ROT" : "", &o) != 0) return;
    check_in_order(&o);
    CHECK(o.refused <= (rot ? 5 : 0));
    CHECK(o.stretch > 1.5 && o.stretch < 6);
}

static void the_head_is_born_and_the_trunk_delivered(void) { delivered(0); }

/* The pelvis is not symmetric, so ROT is not LOT's mirror; it is delivered too. Its trunk comes
 * down onto the levator's attachment to the pubis, where the tissue pinched against the bone
 * must yield: refused at every step, the crush cost 311 refused steps. */
static void in_rot_the_head_is_born_and_the_trunk_delivered(void) { delivered(1); }

/* The public release has the full meshes only (its GLB): there the engine decimates the hip
 * bones and sacrum itself, to the budgets of the mirror's 12k-triangle parts, and keeps the
 * coccyx whole. Run from a directory with the GLB alone, the scene must keep the outcome of the
 * mirror's parts by the rule for coarser collision meshes: the same events in the same order,
 * their times within 10%. With the coccyx decimated too (1,390 to 294 triangles) the head was
 * born 12% later (122.6 s against 109.5 s): the head touches no hip bone on the way, only the
 * coccyx, whose tip the decimation cut. */
static void from_the_release_glb_alone_the_scene_keeps_its_outcome(void)
{
    char buf[1024], tmpl[] = "/tmp/partus-vhf-glb-XXXXXX";
    if (!have_mirror() || release_dir_make(tmpl, pt_anatomy_dir(getenv("PARTUS_ROOT"), buf, sizeof buf)) != 0)
        return;
    outcome mirror, release;
    const char *before = getenv("PARTUS_ANATOMY_DIR");
    char *saved = before ? strdup(before) : NULL;
    setenv("PARTUS_ANATOMY_DIR", tmpl, 1);
    int rc = run(0, " from the release GLB", &release);
    if (saved) setenv("PARTUS_ANATOMY_DIR", saved, 1);
    else unsetenv("PARTUS_ANATOMY_DIR");
    free(saved);
    release_dir_remove(tmpl);
    if (rc != 0 || run(0, " from the mirror's 12k parts", &mirror) != 0) return;
    check_in_order(&release);
    for (int k = 0; k < NORDER; k++)
        CHECK_MSG(fabs(release.t[k] - mirror.t[k]) <= 0.1 * mirror.t[k], "%s at %.1f s against %.1f s",
                  pt_event_name(order[k]), release.t[k], mirror.t[k]);
    CHECK(release.refused <= 5);
}

CHECK_MAIN("labour_vhf", CASE(the_scene_sits_on_the_pelvis_it_names), CASE(the_head_is_born_and_the_trunk_delivered),
           CASE(in_rot_the_head_is_born_and_the_trunk_delivered),
           CASE(from_the_release_glb_alone_the_scene_keeps_its_outcome))
