/* The cardinal movements in one run: labour-lot-fetal-axis (and its mirror, labour-rot-fetal-axis)
 * against the same scene without the plate that closes the outlet behind the hiatus. What the
 * events and metrics must show is the thesis's sequence (1.2.4, Figure 4.35) up to the birth:
 * internal rotation on the pelvic floor, then extension with the head forward under the pubic
 * arch, then the birth of the head; the control shows that the plate is what turns the head
 * forward: without it the head leaves behind the levator, still flexed. Once born, the head of
 * this scene does not restitute: the rigid trunk's widest section is still at the inlet, and it
 * turns into the inlet's transverse diameter, taking the head on towards OA with it (the neck
 * hardly twists). A turn on is not a restitution, and the events must say so. The trunk stays in
 * the inlet; labour-lot-shoulder-girdle, the same scene with the shoulders by the neck, delivers
 * it. */
#include <jansson.h>
#include <math.h>
#include <stdlib.h>

#include "scene.h"

/* The LOT scene with its one grid mesh, the plate, taken out. */
static pt_model *without_the_plate(void)
{
    json_error_t je;
    json_t *s = json_load_file("assets/scenarios/labour-lot-fetal-axis.json", 0, &je);
    CHECK_MSG(s != NULL, "%s", je.text);
    if (!s) return NULL;
    json_t *meshes = json_object_get(json_object_get(s, "contact"), "meshes");
    size_t before = json_array_size(meshes);
    for (size_t i = json_array_size(meshes); i-- > 0;)
        if (json_object_get(json_array_get(meshes, i), "grid")) json_array_remove(meshes, i);
    CHECK_EQ_INT((int)json_array_size(meshes), (int)before - 1);
    char *text = json_dumps(s, 0);
    json_decref(s);
    pt_model *m = scene_compile(text);
    free(text);
    return m;
}

static double ev(const pt_model *m, const pt_data *d, int e) { return pt_event_time(m, d, e); }

/* Prints the events of order after the scene's name and checks that each happened, after the
 * one before it. */
static void check_in_order(const char *scene, const pt_model *m, const pt_data *d, const int *order, size_t n)
{
    printf("%s:", scene);
    for (size_t k = 0; k < n; k++) printf(" %s %.1f s", pt_event_name(order[k]), ev(m, d, order[k]));
    for (size_t k = 0; k < n; k++) {
        CHECK_MSG(ev(m, d, order[k]) >= 0, "%s: no %s", scene, pt_event_name(order[k]));
        if (k > 0) CHECK_MSG(ev(m, d, order[k]) > ev(m, d, order[k - 1]), "%s: %s before %s", scene, pt_event_name(order[k]),
                             pt_event_name(order[k - 1]));
    }
}

static void the_head_turns_extends_and_is_born(void)
{
    pt_model *lot = scene_file("assets/scenarios/labour-lot-fetal-axis.json");
    pt_model *rot = scene_file("assets/scenarios/labour-rot-fetal-axis.json");
    if (!lot || !rot) return;
    pt_data *a = pt_data_create(lot), *b = pt_data_create(rot);
    int head = lot->head_body;
    long n = (long)(320 / lot->dt + 0.5), mirror_until = (long)(120 / lot->dt + 0.5);
    double worst_mirror = 0, most_turned = 0, z_born = NAN, rot_born = NAN, turned_on = 0, twist_after = 0;
    for (long i = 0; i < n; i++) {
        pt_step(lot, a);
        if (i < mirror_until) pt_step(rot, b);
        if (isnan(z_born) && ev(lot, a, PT_EV_HEAD_BORN) >= 0) {
            pt_labour_metrics mb;
            pt_labour_metrics_of(lot, a, &mb);
            z_born = a->body_pos[3 * head + 2];
            rot_born = mb.rotation_deg;
        }
        if (i % 100) continue;
        pt_labour_metrics ma, mb;
        pt_labour_metrics_of(lot, a, &ma);
        if (ev(lot, a, PT_EV_EXTENSION) < 0) most_turned = fmax(most_turned, ma.rotation_deg);
        if (!isnan(rot_born)) {
            pt_metrics_t mt;
            pt_metrics(lot, a, &mt);
            turned_on = fmax(turned_on, ma.rotation_deg - rot_born);
            twist_after = fmax(twist_after, fabs(mt.neck_axial) / PT_DEG);
        }
        if (i < mirror_until) {
            pt_labour_metrics_of(rot, b, &mb);
            worst_mirror = fmax(worst_mirror, fabs(ma.rotation_deg - (180 - mb.rotation_deg)));
        }
    }
    const int order[] = {PT_EV_ENGAGEMENT, PT_EV_INTERNAL_ROTATION, PT_EV_EXTENSION, PT_EV_HEAD_BORN};
    check_in_order("labour-lot-fetal-axis", lot, a, order, sizeof order / sizeof order[0]);
    printf("; turned %.1f deg before extending, head centre %.1f cm in front of the inlet axis when born; ROT mirror within "
           "%.2f deg over 120 s (internal rotation at %.1f s); born at %.1f deg, then turned on %.1f deg towards OA with the "
           "neck twisted at most %.1f deg\n",
           most_turned, 100 * z_born, worst_mirror, ev(rot, b, PT_EV_INTERNAL_ROTATION), rot_born, turned_on, twist_after);
    /* descent and flexion first, then each movement after the one before it */
    CHECK(ev(lot, a, PT_EV_DESCENT) >= 0 && ev(lot, a, PT_EV_DESCENT) < ev(lot, a, PT_EV_INTERNAL_ROTATION));
    CHECK(ev(lot, a, PT_EV_FLEXION) >= 0 && ev(lot, a, PT_EV_FLEXION) < ev(lot, a, PT_EV_INTERNAL_ROTATION));
    CHECK(ev(lot, a, PT_EV_ARREST) < 0);
    CHECK(ev(lot, a, PT_EV_EXPULSION) < 0);
    /* once born, head and trunk turn on together towards OA: no restitution, no external rotation */
    CHECK(turned_on > 30);
    CHECK(twist_after < 10);
    CHECK(ev(lot, a, PT_EV_RESTITUTION) < 0);
    CHECK(ev(lot, a, PT_EV_EXTERNAL_ROTATION) < 0);
    /* internal rotation through LOA, the ROT scene through ROA as its mirror image */
    CHECK(most_turned > 45 && most_turned < 100);
    CHECK(worst_mirror < 2.0);
    CHECK(ev(rot, b, PT_EV_INTERNAL_ROTATION) > 0);
    /* extended forward under the pubic arch: the born head's centre in front of the inlet axis */
    CHECK(z_born > 0.02);
    CHECK(a->warnings + b->warnings == 0);
    pt_data_free(a);
    pt_data_free(b);
    pt_model_free(lot);
    pt_model_free(rot);
}

/* The control: without the plate the head leaves behind the levator, born behind the inlet axis
 * and still flexed, with no extension before it. */
static void without_the_plate_the_head_is_born_behind_and_flexed(void)
{
    pt_model *open = without_the_plate();
    if (!open) return;
    pt_data *c = pt_data_create(open);
    int head = open->head_body;
    long n = (long)(130 / open->dt + 0.5);
    double z_born = NAN, flexion_born = NAN;
    for (long i = 0; i < n && isnan(z_born); i++) {
        pt_step(open, c);
        if (ev(open, c, PT_EV_HEAD_BORN) < 0) continue;
        pt_metrics_t mt;
        pt_metrics(open, c, &mt);
        z_born = c->body_pos[3 * head + 2];
        flexion_born = mt.neck_flexion / PT_DEG;
    }
    printf("without the plate: born at %.1f s, %.1f cm behind the inlet axis, flexed %.1f deg\n",
           ev(open, c, PT_EV_HEAD_BORN), -100 * z_born, flexion_born);
    CHECK(ev(open, c, PT_EV_HEAD_BORN) > 0);
    CHECK(z_born < -0.01);
    CHECK(flexion_born > 30);
    CHECK(ev(open, c, PT_EV_EXTENSION) < 0 || ev(open, c, PT_EV_EXTENSION) > ev(open, c, PT_EV_HEAD_BORN));
    CHECK(c->warnings == 0);
    pt_data_free(c);
    pt_model_free(open);
}

/* The same scene with a shoulder girdle 3.5 cm below the neck on a compliant joint, where the
 * one-piece trunk had its widest section 11 cm below it: the head goes through the same
 * movements and the whole trunk follows it out, shoulders first. */
static void a_shoulder_girdle_lets_the_whole_trunk_out(void)
{
    pt_model *m = scene_file("assets/scenarios/labour-lot-shoulder-girdle.json");
    if (!m) return;
    pt_data *d = pt_data_create(m);
    int girdle = pt_body_index(m, "shoulders");
    CHECK(girdle >= 0);
    if (girdle < 0) {
        pt_data_free(d);
        pt_model_free(m);
        return;
    }
    double most_turned = 0, girdle_out = -1;
    long n = (long)(300 / m->dt + 0.5);
    for (long i = 0; i < n && ev(m, d, PT_EV_EXPULSION) < 0; i++) {
        pt_step(m, d);
        if (girdle_out < 0 && d->body_pos[3 * girdle + 1] < m->outlet_y) girdle_out = d->time;
        if (i % 100 || ev(m, d, PT_EV_EXTENSION) >= 0) continue;
        pt_labour_metrics x;
        pt_labour_metrics_of(m, d, &x);
        most_turned = fmax(most_turned, x.rotation_deg);
    }
    const int order[] = {PT_EV_ENGAGEMENT, PT_EV_INTERNAL_ROTATION, PT_EV_EXTENSION, PT_EV_HEAD_BORN, PT_EV_EXPULSION};
    check_in_order("labour-lot-shoulder-girdle", m, d, order, sizeof order / sizeof order[0]);
    printf("; turned %.1f deg before extending; shoulders past the outlet at %.1f s\n", most_turned, girdle_out);
    CHECK(most_turned > 40);
    CHECK(girdle_out > ev(m, d, PT_EV_HEAD_BORN) && girdle_out <= ev(m, d, PT_EV_EXPULSION));
    CHECK(ev(m, d, PT_EV_ARREST) < 0);
    CHECK(d->warnings == 0);
    pt_data_free(d);
    pt_model_free(m);
}

CHECK_MAIN("labour_cardinal", CASE(the_head_turns_extends_and_is_born),
           CASE(without_the_plate_the_head_is_born_behind_and_flexed), CASE(a_shoulder_girdle_lets_the_whole_trunk_out))
