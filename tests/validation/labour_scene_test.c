/* The default labour scene (assets/scenarios/labour-lot.json) over its first 40 s and through
 * the birth of the head, and the half-trunk scene until its trunk is delivered. The default
 * scene over its first 40 s: the head descends into the pelvis, engages and presses on the
 * pelvic floor, which carries part of the expulsion force and stretches; nothing is rolled
 * back. The scene steps at 2 ms, and the levator ani with it, by mass scaling (selective: each
 * element only as heavy as its own stability at 2 ms needs, with a safety factor of 0.7). Both
 * are checked with the acceptance rule of the scene's real-time budget (the same events in the
 * same order, event times within 10%, final rotation within 10 degrees): over 40 s against a
 * reference run at a 1 ms step with the levator at a tenth of that, where most elements keep
 * their physical mass, with the final station also within 3 mm; and through the birth of the
 * head, at 130 s, against the scene at a 1 ms step, the levator at 1 ms. The thesis gives no
 * step; an unscaled run (a 14 us substep) would take ten minutes of the suite. The thesis's
 * experiments on the same scene are in labour_experiments_test.c. */
#include <math.h>
#include <stdlib.h>

#include "scene.h"

#define SCENE_STEP "\"time_step_s\": 0.002"
#define SCENE_TISSUE_STEP "\"target_dt_s\": 0.002, \"mass_scaling\": \"selective\", \"safety\": 0.7"

/* The text of the default scene with from (which it must hold once) replaced by to. */
static char *replaced(const char *text, const char *from, const char *to)
{
    const char *at = strstr(text, from);
    CHECK_MSG(at != NULL, "the scene has no %s", from);
    if (!at) return NULL;
    size_t n = strlen(text) - strlen(from) + strlen(to) + 1;
    char *out = malloc(n);
    if (out) snprintf(out, n, "%.*s%s%s", (int)(at - text), text, to, at + strlen(from));
    return out;
}

/* The default scene stepped at step (SCENE_STEP's replacement), its levator as tissue says
 * (SCENE_TISSUE_STEP's). */
static char *scenario_text(const char *step, const char *tissue)
{
    char *buf = scene_text("assets/scenarios/labour-lot.json");
    if (!buf) return NULL;
    char *a = replaced(buf, SCENE_STEP, step), *b = a ? replaced(a, SCENE_TISSUE_STEP, tissue) : NULL;
    free(a);
    return b;
}

typedef struct {
    double event[PT_NEVENT], rotation, station, floor_force_max, stretch;
    long warnings;
    double scale;
} outcome;

static outcome run(const char *step, const char *tissue, double seconds)
{
    outcome o;
    memset(&o, 0, sizeof o);
    char *json = scenario_text(step, tissue);
    pt_model *m = json ? scene_compile(json) : NULL;
    free(json);
    if (!m) return o;
    pt_data *d = pt_data_create(m);
    long n = (long)(seconds / m->dt + 0.5);
    for (long i = 0; i < n; i++) {
        pt_step(m, d);
        pt_tissue_status st;
        pt_tissue_status_get(m, d, 0, &st);
        o.floor_force_max = fmax(o.floor_force_max, sqrt(st.force[0] * st.force[0] + st.force[1] * st.force[1] +
                                                          st.force[2] * st.force[2]));
    }
    for (int e = 0; e < PT_NEVENT; e++) o.event[e] = pt_event_time(m, d, e);
    pt_labour_metrics lm;
    pt_labour_metrics_of(m, d, &lm);
    o.rotation = lm.rotation_deg;
    o.station = lm.station_cm;
    o.stretch = pt_tissue_max_stretch(m, d, 0, NULL);
    o.warnings = (long)d->warnings;
    pt_tissue_info ti;
    pt_tissue_get(m, 0, &ti);
    o.scale = ti.mass_scale;
    pt_data_free(d);
    pt_model_free(m);
    return o;
}

static void print(const char *label, const outcome *o)
{
    printf("%s (mass scale %.0f): station %+.2f cm, rotation %.1f deg, floor force max %.1f N, stretch %.2f, "
           "warnings %ld; events:",
           label, o->scale, o->station, o->rotation, o->floor_force_max, o->stretch, o->warnings);
    for (int e = 0; e < PT_NEVENT; e++)
        if (o->event[e] >= 0) printf(" %s %.2f s", pt_event_name(e), o->event[e]);
    printf("\n");
}

/* The acceptance rule: the same events in the same order, their times within 10%, the final
 * rotation within 10 degrees. */
static void same_outcome(const outcome *a, const outcome *ref)
{
    for (int e = 0; e < PT_NEVENT; e++) {
        CHECK_MSG((a->event[e] >= 0) == (ref->event[e] >= 0), "event %s: %g vs %g", pt_event_name(e), a->event[e],
                  ref->event[e]);
        if (a->event[e] >= 0 && ref->event[e] >= 0) CHECK_NEAR(a->event[e], ref->event[e], 0.1 * ref->event[e]);
        for (int f = 0; f < PT_NEVENT; f++)
            if (a->event[e] >= 0 && a->event[f] >= 0 && ref->event[e] >= 0 && ref->event[f] >= 0)
                CHECK_MSG((a->event[e] < a->event[f]) == (ref->event[e] < ref->event[f]), "%s and %s swap order",
                          pt_event_name(e), pt_event_name(f));
    }
    CHECK_NEAR(a->rotation, ref->rotation, 10.0);
}

static void head_descends_onto_the_pelvic_floor_and_mass_scaling_keeps_the_outcome(void)
{
    const double T = 40;
    outcome a = run(SCENE_STEP, SCENE_TISSUE_STEP, T),
            ref = run("\"time_step_s\": 0.001", "\"target_dt_s\": 0.0001, \"mass_scaling\": \"selective\"", T);
    print("scene", &a);
    print("reference", &ref);
    CHECK(ref.scale < a.scale / 50);
    /* what the scene does */
    CHECK(a.event[PT_EV_DESCENT] >= 0 && a.event[PT_EV_ENGAGEMENT] >= 0);
    CHECK(a.event[PT_EV_DESCENT] < a.event[PT_EV_ENGAGEMENT]);
    CHECK(a.station > 1.0);
    CHECK(a.floor_force_max > 5.0);
    CHECK(a.stretch > 1.2);
    CHECK_EQ_INT(a.warnings, 0);
    /* the step and the mass scaling change none of it */
    same_outcome(&a, &ref);
    CHECK_NEAR(a.station, ref.station, 0.3);
    CHECK_EQ_INT(ref.warnings, 0);
}

/* Through the birth of the head (at about 125 s): the scene's 2 ms step against 1 ms, the levator
 * stepped with it. */
static void the_step_keeps_the_outcome_through_the_birth(void)
{
    const double T = 130;
    outcome a = run(SCENE_STEP, SCENE_TISSUE_STEP, T),
            ref = run("\"time_step_s\": 0.001", "\"target_dt_s\": 0.001, \"mass_scaling\": \"selective\", \"safety\": 0.7", T);
    print("scene", &a);
    print("1 ms step", &ref);
    CHECK(a.event[PT_EV_HEAD_BORN] > 0);
    CHECK_EQ_INT(a.warnings, 0);
    CHECK_EQ_INT(ref.warnings, 0);
    same_outcome(&a, &ref);
}

/* The half-trunk scene (thesis 4.3.4) as shipped, until its trunk is delivered: the head
 * descends, engages, flexes and is born, and the trunk follows it through the canal and out.
 * The thesis could not deliver a trunk. The trunk's centre stays within 7 cm of the inlet axis on
 * its way out (4.0 cm at most in the shipped scene): it goes through the canal, not round the
 * outside of the pelvis, where a trunk that tipped back behind the sacrum was 17 cm from it (the
 * expulsion event refuses that too). A scene may refuse a few steps, each one in which the fetus
 * pushed a levator element through itself and stopped for it (none here). The bound of 20
 * guards against a scene that refuses every step: at this friction labour-op-nm01 did so from
 * 108 s while an element that the tissue's own motion had inverted could not push back out. The
 * coarse levator's most stretched element stays below 8 (5.6 here; 3.3 is what MRI-based models
 * give for the most stretched muscle, Lien et al. 2004); the bound guards against the failure the
 * ROT scene had while the sheet's coccygeal end was held to the coccyx: a stretch of 14, an
 * inverted element and every step rolled back from 128 s. With the levator's safety factor at
 * 0.9 instead of the scenes' 0.7, an element the trunk squashed at 127 s stiffened beyond its
 * step (1 ms then) and every later step was refused: the warnings bound catches that too. The
 * head does not rotate: in these scenes the trunk stays behind it (labour_experiments_test.c
 * turns it, with the trunk in front). */
static void half_trunk_is_delivered(void)
{
    pt_model *m = scene_file("assets/scenarios/labour-half-trunk.json");
    if (!m) return;
    pt_data *d = pt_data_create(m);
    int trunk = pt_body_index(m, "trunk");
    double stretch = 0, off_axis = 0;
    long n = (long)(240 / m->dt + 0.5);
    for (long i = 0; i < n && pt_event_time(m, d, PT_EV_EXPULSION) < 0; i++) {
        pt_step(m, d);
        if (i % 100) continue;
        stretch = fmax(stretch, pt_tissue_max_stretch(m, d, 0, NULL));
        const double *c = &d->body_pos[3 * trunk];
        off_axis = fmax(off_axis, sqrt(c[0] * c[0] + c[2] * c[2]));
    }
    double born = pt_event_time(m, d, PT_EV_HEAD_BORN), out = pt_event_time(m, d, PT_EV_EXPULSION);
    pt_labour_metrics lm;
    pt_labour_metrics_of(m, d, &lm);
    printf("labour-half-trunk: head born at %.1f s, trunk delivered at %.1f s; trunk up to %.1f cm off the inlet axis; "
           "largest levator stretch %.2f; rotation %.1f deg; %ld warnings\n",
           born, out, 100 * off_axis, stretch, lm.rotation_deg, (long)d->warnings);
    CHECK(born > 0 && out > born);
    CHECK(pt_event_time(m, d, PT_EV_DESCENT) < pt_event_time(m, d, PT_EV_ENGAGEMENT));
    CHECK(pt_event_time(m, d, PT_EV_ENGAGEMENT) < pt_event_time(m, d, PT_EV_FLEXION));
    CHECK(pt_event_time(m, d, PT_EV_FLEXION) < born);
    CHECK(pt_event_time(m, d, PT_EV_ARREST) < 0);
    CHECK(d->warnings <= 20);
    CHECK(off_axis < 0.07);
    CHECK(stretch < 8.0);
    pt_data_free(d);
    pt_model_free(m);
}

CHECK_MAIN("labour_scene", CASE(head_descends_onto_the_pelvic_floor_and_mass_scaling_keeps_the_outcome),
           CASE(the_step_keeps_the_outcome_through_the_birth), CASE(half_trunk_is_delivered))
