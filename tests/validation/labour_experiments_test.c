/* The thesis's experiments on the labour scene, stepped side by side with what they are
 * compared with: static against mobile sacrum (4.2), LOT against its mirror image ROT with the
 * fetus free to turn, and the trunk in front of the head (labour-lot-forward-axis and its ROT)
 * against the same scene with the force along the inlet axis, and what holds that head up. */
#include <jansson.h>
#include <math.h>
#include <stdlib.h>

#include "partus/anatomy.h"
#include "scene.h"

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

/* What holds the forward-axis head up on the levator: the trunk, pushed forward with it, rests
 * on the top of the pubic symphysis and carries more of the fetus along the inlet axis than the
 * levator does under the head. The force is summed over the trunk's contact points with the
 * hip bones; where they act is their force-weighted centroid, on the pubic crest beside the
 * symphysis of the scene's gynecoid pelvis (built here on its own). */
static void trunk_rests_on_the_symphysis(const pt_model *m, const pt_data *d)
{
    int trunk = pt_body_index(m, "trunk"), pelvis = pt_body_index(m, "pelvis");
    double f[3], at[3] = {0, 0, 0}, w = 0;
    int n = pt_contact_force_between(m, d, trunk, pelvis, f);
    for (int i = 0; i < pt_contact_count(m, d); i++) {
        pt_contact c;
        pt_contact_get(m, d, i, &c);
        if (c.body_a != trunk || c.body_b != pelvis) continue;
        double fm = sqrt(c.force[0] * c.force[0] + c.force[1] * c.force[1] + c.force[2] * c.force[2]);
        for (int j = 0; j < 3; j++) at[j] += fm * c.pos[j];
        w += fm;
    }
    pt_tissue_status st;
    CHECK_EQ_INT(pt_tissue_status_get(m, d, 0, &st), PT_OK);
    pt_pelvimetry pm;
    pt_pelvis pv;
    char err[512];
    CHECK_EQ_INT(pt_pelvimetry_preset(PTT_GYNECOID, &pm), 0);
    if (pt_anatomy_pelvis_procedural(&pm, &pv, err, sizeof err) != 0) {
        CHECK_MSG(0, "%s", err);
        return;
    }
    pt_vec3 top = pv.lm.symph_top;
    pt_anatomy_pelvis_free(&pv);
    double off = w > 0 ? sqrt(pow(at[0] / w - top.x, 2) + pow(at[1] / w - top.y, 2) + pow(at[2] / w - top.z, 2)) : INFINITY;
    printf("at %.0f s the trunk rests on the pelvis with %.1f N along the inlet axis (%d points, %.1f cm from the top of the "
           "symphysis); the levator holds the head with %.1f N along it\n",
           d->time, f[1], n, 100 * off, st.force[1]);
    CHECK(n > 0 && f[1] > 10);
    CHECK(off < 0.03);
    CHECK(f[1] > 2 * st.force[1]);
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
    trunk_rests_on_the_symphysis(lot, a);
    /* Run on, the LOT head is born occiput anterior (303 s) and the trunk follows (322 s), with
     * no step refused: the levator stretched five to six times by the right ischial spine from
     * 270 s stiffens past its compiled substep, which the step follows. */
    double born_rotation = NAN;
    for (long i = n; i < (long)(325 / lot->dt + 0.5); i++) {
        pt_step(lot, a);
        if (isnan(born_rotation) && pt_event_time(lot, a, PT_EV_HEAD_BORN) > 0) {
            pt_labour_metrics_of(lot, a, &ma);
            born_rotation = ma.rotation_deg;
        }
    }
    pt_tissue_status floor;
    CHECK_EQ_INT(pt_tissue_status_get(lot, a, 0, &floor), PT_OK);
    printf("run on to 325 s: head born at %.1f s at %.1f deg, trunk delivered at %.1f s, %ld refused steps, %ld "
           "levator substeps in %ld steps\n",
           pt_event_time(lot, a, PT_EV_HEAD_BORN), born_rotation, pt_event_time(lot, a, PT_EV_EXPULSION),
           (long)a->warnings, floor.substeps, (long)a->nstep);
    CHECK(pt_event_time(lot, a, PT_EV_HEAD_BORN) > 240);
    CHECK(fabs(born_rotation - 90) < 15);
    CHECK(pt_event_time(lot, a, PT_EV_EXPULSION) > pt_event_time(lot, a, PT_EV_HEAD_BORN));
    CHECK_EQ_INT(a->warnings, 0);
    pt_data_free(a);
    pt_data_free(b);
    pt_data_free(c);
    pt_model_free(lot);
    pt_model_free(rot);
    pt_model_free(axial);
}

CHECK_MAIN("labour_experiments", CASE(static_sacrum_arrests_where_the_mobile_one_is_born),
           CASE(lot_and_rot_run_as_mirror_images),
           CASE(the_trunk_forward_of_the_head_turns_the_occiput_anterior_either_way))
