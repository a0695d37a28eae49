/* The default labour scene (assets/scenarios/labour-lot.json) over its first 40 s and through
 * the birth of the head, LOT against its mirror image ROT, the half-trunk scene until its trunk
 * is delivered, and the static against the mobile sacrum. The default scene over its first 40 s:
 * the head descends into the pelvis, engages and presses on the pelvic floor, which carries part
 * of the expulsion force and stretches; nothing is rolled back. The scene steps at 2 ms, and the
 * levator ani with it, by mass scaling (selective: each element only as heavy as its own
 * stability at 2 ms needs, with a safety factor of 0.7). Both are checked with the acceptance
 * rule of the scene's real-time budget (the same events in the same order, event times within
 * 10%, final rotation within 10 degrees): over 40 s against a reference run at a 1 ms step with
 * the levator at a tenth of that, where most elements keep their physical mass, with the final
 * station also within 3 mm; and through the birth of the head, at 130 s, against the scene at a
 * 1 ms step, the levator at 1 ms. The thesis gives no step; an unscaled run (a 14 us substep)
 * would take ten minutes of the suite. */
#include <jansson.h>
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
    FILE *f = fopen("assets/scenarios/labour-lot.json", "rb");
    CHECK(f != NULL);
    if (!f) return NULL;
    static char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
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
 * head does not rotate: the thesis's internal rotation is still not reproduced. */
static void half_trunk_is_delivered(void)
{
    FILE *f = fopen("assets/scenarios/labour-half-trunk.json", "rb");
    CHECK(f != NULL);
    if (!f) return;
    static char json[1 << 16];
    json[fread(json, 1, sizeof json - 1, f)] = 0;
    fclose(f);
    pt_model *m = scene_compile(json);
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

static pt_model *scene_file(const char *path)
{
    char err[4096];
    pt_spec *s = pt_spec_load(path, err, sizeof err);
    pt_model *m = s ? pt_compile(s, err, sizeof err) : NULL;
    pt_spec_free(s);
    CHECK_MSG(m != NULL, "%s: %s", path, err);
    return m;
}

/* Static against mobile sacrum (thesis 4.2): labour-static-sacrum is labour-lot with the sacrum
 * and coccyx held still. Stepped side by side, the static pelvis arrests the head transverse
 * below the spines (no descent for the scene's 60 s stall), while the mobile one, whose
 * sacrum and coccyx give way, lets the same head be born. In the thesis the static sacrum
 * stops the head's rotation short and the mobile one lets it complete; here neither head turns,
 * so the difference shows as arrest against birth. */
static void static_sacrum_arrests_where_the_mobile_one_is_born(void)
{
    pt_model *mob = scene_file("assets/scenarios/labour-lot.json"), *fix = scene_file("assets/scenarios/labour-static-sacrum.json");
    if (!mob || !fix) return;
    pt_data *a = pt_data_create(mob), *b = pt_data_create(fix);
    long n = (long)(200 / mob->dt + 0.5);
    for (long i = 0; i < n; i++) {
        int born = pt_event_time(mob, a, PT_EV_HEAD_BORN) >= 0, stopped = pt_event_time(fix, b, PT_EV_ARREST) >= 0;
        if (born && stopped) break;
        if (!born) pt_step(mob, a);
        if (!stopped) pt_step(fix, b);
    }
    pt_labour_metrics ma, mb;
    pt_labour_metrics_of(mob, a, &ma);
    pt_labour_metrics_of(fix, b, &mb);
    printf("mobile sacrum: head born at %.1f s (arrest %.1f s); static sacrum: %s at %.1f s, station %+.1f cm, "
           "rotation %.1f deg (head born %.1f s)\n",
           pt_event_time(mob, a, PT_EV_HEAD_BORN), pt_event_time(mob, a, PT_EV_ARREST),
           pt_arrest_name(pt_arrest_reason(fix, b)), pt_event_time(fix, b, PT_EV_ARREST), mb.station_cm, mb.rotation_deg,
           pt_event_time(fix, b, PT_EV_HEAD_BORN));
    CHECK(pt_event_time(mob, a, PT_EV_HEAD_BORN) > 0);
    CHECK(pt_event_time(mob, a, PT_EV_ARREST) < 0);
    CHECK_EQ_INT(pt_arrest_reason(fix, b), PT_ARREST_TRANSVERSE);
    CHECK(pt_event_time(fix, b, PT_EV_HEAD_BORN) < 0);
    CHECK(mb.station_cm > 0);
    CHECK(a->warnings + b->warnings <= 20);
    pt_data_free(a);
    pt_data_free(b);
    pt_model_free(mob);
    pt_model_free(fix);
}

/* The default scene in the given position, with the fetus free to turn: the rotational damping
 * of head and trunk at 0.03 N m s/deg (the scene's 3 allows no turn at all) and the trunk held
 * upright by a pelvis-to-trunk bushing, free in twist, that the head's birth releases (4.3.3). */
static pt_model *free_to_turn(const char *position)
{
    json_error_t je;
    json_t *s = json_load_file("assets/scenarios/labour-lot.json", 0, &je);
    CHECK_MSG(s != NULL, "%s", je.text);
    if (!s) return NULL;
    size_t i;
    json_t *b, *trunk_pos = NULL;
    json_array_foreach(json_object_get(s, "bodies"), i, b) {
        const char *name = json_string_value(json_object_get(b, "name"));
        if (strcmp(name, "head") && strcmp(name, "trunk")) continue;
        json_object_set_new(b, "rotational_damping_nms_per_deg", json_real(0.03));
        if (!strcmp(name, "trunk")) trunk_pos = json_object_get(b, "position_m");
    }
    json_t *upright = json_pack("{s:s, s:s, s:s, s:O, s:i, s:i, s:i, s:i, s:i, s:i, s:i, s:s}", "name", "trunk_upright",
                                "parent", "pelvis", "child", "trunk", "parent_anchor_m", trunk_pos,
                                "k_compression_n_per_m", 0, "k_tension_n_per_m", 0, "k_shear_n_per_m", 0,
                                "k_flexion_nm_per_deg", 1, "k_extension_nm_per_deg", 1, "k_lateral_nm_per_deg", 1,
                                "k_axial_nm_per_deg", 0, "release_on", "head born");
    json_array_append_new(json_object_get(s, "bushings"), upright);
    json_object_set_new(json_object_get(s, "labour"), "fetal_position", json_string(position));
    char *text = json_dumps(s, 0);
    pt_model *m = scene_compile(text);
    free(text);
    json_decref(s);
    return m;
}

/* LOT and ROT are mirror images of each other in a pelvis and levator that are symmetric (to
 * 0.7 mm), so with the fetus free to turn their rotations must mirror each other (LOT's r is
 * ROT's 180 - r) and their stations agree. Over the first 56 s the head descends onto the
 * levator and presses into it. Here they agree to 0.15 degrees and 0.4 mm. While the tissue
 * contact pushed nodes out of the head along libccd's MPR directions, which are not mirror
 * images for mirrored nodes, ROT had turned to 227 degrees by then and LOT 77 degrees away from
 * its mirror image. */
static void lot_and_rot_run_as_mirror_images(void)
{
    pt_model *lot = free_to_turn("LOT"), *rot = free_to_turn("ROT");
    if (!lot || !rot) return;
    pt_data *a = pt_data_create(lot), *b = pt_data_create(rot);
    double worst_rot = 0, worst_station = 0, lot_station = 0, rot_rotation = 0;
    long n = (long)(56 / lot->dt + 0.5);
    for (long i = 0; i < n; i++) {
        pt_step(lot, a);
        pt_step(rot, b);
        if (i % 100) continue;
        pt_labour_metrics ma, mb;
        pt_labour_metrics_of(lot, a, &ma);
        pt_labour_metrics_of(rot, b, &mb);
        worst_rot = fmax(worst_rot, fabs(ma.rotation_deg - (180 - mb.rotation_deg)));
        worst_station = fmax(worst_station, fabs(ma.station_cm - mb.station_cm));
        lot_station = ma.station_cm, rot_rotation = mb.rotation_deg;
    }
    printf("LOT and ROT free to turn: rotations mirror within %.2f deg, stations agree within %.2f cm (LOT at "
           "%+.1f cm, ROT at %.1f deg after 56 s)\n", worst_rot, worst_station, lot_station, rot_rotation);
    CHECK(lot_station > 3.0); /* on the levator */
    CHECK(worst_rot < 2.0);
    CHECK(worst_station < 0.2);
    pt_data_free(a);
    pt_data_free(b);
    pt_model_free(lot);
    pt_model_free(rot);
}

/* The trunk forward of the head: labour-lot-forward-axis pushes along a uterine axis 30 degrees
 * anterior of the inlet axis, with the fetus free to turn and its trunk held upright, and
 * labour-rot-forward-axis is its mirror image. Pulled through the neck towards a trunk that
 * lies in front of it, the flexed head turns its occiput anterior as it reaches the pelvic
 * floor: LOT through LOA (rotation rising from 0), ROT through ROA (falling from 180), the two
 * directions of the thesis's 4.7.5, and each the other's mirror image within 2 degrees. The
 * same LOT scene with the force along the inlet axis, where the trunk stays behind the head,
 * is the control: after 80 s it has not turned 10 degrees, where the forward axis has turned
 * more than 45 (the internal rotation event). */
static void the_trunk_forward_of_the_head_turns_the_occiput_anterior_either_way(void)
{
    pt_model *lot = scene_file("assets/scenarios/labour-lot-forward-axis.json");
    pt_model *rot = scene_file("assets/scenarios/labour-rot-forward-axis.json");
    json_error_t je;
    json_t *s = json_load_file("assets/scenarios/labour-lot-forward-axis.json", 0, &je);
    CHECK_MSG(s != NULL, "%s", je.text);
    if (!lot || !rot || !s) return;
    CHECK_EQ_INT(json_object_del(json_object_get(s, "labour"), "expulsion_axis"), 0);
    char *text = json_dumps(s, 0);
    pt_model *axial = scene_compile(text);
    free(text);
    json_decref(s);
    if (!axial) return;
    pt_data *a = pt_data_create(lot), *b = pt_data_create(rot), *c = pt_data_create(axial);
    double worst_mirror = 0, lot_least = 0, rot_most = 180, axial_turn = 0;
    long n = (long)(120 / lot->dt + 0.5), control = (long)(80 / lot->dt + 0.5);
    for (long i = 0; i < n; i++) {
        pt_step(lot, a);
        pt_step(rot, b);
        if (i < control) pt_step(axial, c);
        if (i % 100) continue;
        pt_labour_metrics ma, mb;
        pt_labour_metrics_of(lot, a, &ma);
        pt_labour_metrics_of(rot, b, &mb);
        worst_mirror = fmax(worst_mirror, fabs(ma.rotation_deg - (180 - mb.rotation_deg)));
        lot_least = fmin(lot_least, ma.rotation_deg);
        rot_most = fmax(rot_most, mb.rotation_deg);
    }
    pt_labour_metrics ma, mb, mc;
    pt_labour_metrics_of(lot, a, &ma);
    pt_labour_metrics_of(rot, b, &mb);
    pt_labour_metrics_of(axial, c, &mc);
    axial_turn = fabs(mc.rotation_deg);
    double lot_turn = pt_event_time(lot, a, PT_EV_INTERNAL_ROTATION), rot_turn = pt_event_time(rot, b, PT_EV_INTERNAL_ROTATION);
    printf("trunk forward of the head, after 120 s: LOT at %.1f deg (internal rotation at %.1f s, engaged at %.1f s), ROT at "
           "%.1f deg (internal rotation at %.1f s), mirror within %.2f deg, stations %+.1f and %+.1f cm; the force along "
           "the inlet axis turned LOT %.1f deg in 80 s\n",
           ma.rotation_deg, lot_turn, pt_event_time(lot, a, PT_EV_ENGAGEMENT), mb.rotation_deg, rot_turn, worst_mirror,
           ma.station_cm, mb.station_cm, axial_turn);
    CHECK(lot_turn > pt_event_time(lot, a, PT_EV_ENGAGEMENT) && pt_event_time(lot, a, PT_EV_ENGAGEMENT) > 0);
    CHECK(rot_turn > pt_event_time(rot, b, PT_EV_ENGAGEMENT) && pt_event_time(rot, b, PT_EV_ENGAGEMENT) > 0);
    CHECK(ma.rotation_deg > 60 && ma.rotation_deg < 100);
    CHECK(mb.rotation_deg > 80 && mb.rotation_deg < 120);
    CHECK(lot_least > -2 && rot_most < 182); /* never towards occiput posterior */
    CHECK(worst_mirror < 2.0);
    CHECK(ma.station_cm > 3 && mb.station_cm > 3); /* on the levator */
    CHECK(pt_event_time(lot, a, PT_EV_HEAD_BORN) < 0 && pt_event_time(rot, b, PT_EV_HEAD_BORN) < 0);
    CHECK(axial_turn < 10 && pt_event_time(axial, c, PT_EV_INTERNAL_ROTATION) < 0);
    CHECK(a->warnings + b->warnings + c->warnings == 0);
    pt_data_free(a);
    pt_data_free(b);
    pt_data_free(c);
    pt_model_free(lot);
    pt_model_free(rot);
    pt_model_free(axial);
}

CHECK_MAIN("labour_scene", CASE(head_descends_onto_the_pelvic_floor_and_mass_scaling_keeps_the_outcome),
           CASE(the_step_keeps_the_outcome_through_the_birth),
           CASE(lot_and_rot_run_as_mirror_images), CASE(half_trunk_is_delivered),
           CASE(static_sacrum_arrests_where_the_mobile_one_is_born),
           CASE(the_trunk_forward_of_the_head_turns_the_occiput_anterior_either_way))
