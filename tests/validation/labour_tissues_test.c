/* The labour scene with the three soft tissues of the thesis's simulator (labour-lot-all-tissues:
 * the levator ani, the sacrospinous ligaments and the fully dilated cervix) stepped beside the
 * same scene with the levator alone, the second method here: the same fetus from the same start
 * 3 cm above labour-lot's, where it clears the cervix. The head goes through the cervix above
 * the inlet before it meets the levator or the ligaments below it, and each of the three pushes
 * on the fetus; it descends, flexes, engages and is born with no step refused, and later than
 * with the levator alone, since the other two tissues hold it back too. */
#include <jansson.h>
#include <math.h>
#include <stdlib.h>

#include "scene.h"

#define SCENE "assets/scenarios/labour-lot-all-tissues.json"

/* The scene with its levator alone. */
static pt_model *levator_alone(void)
{
    json_error_t je;
    json_t *s = json_load_file(SCENE, 0, &je);
    CHECK_MSG(s != NULL, "%s", je.text);
    if (!s) return NULL;
    json_t *tissues = json_object_get(s, "tissues");
    while (json_array_size(tissues) > 1) json_array_remove(tissues, 1);
    char *text = json_dumps(s, 0);
    json_decref(s);
    pt_model *m = text ? scene_compile(text) : NULL;
    free(text);
    return m;
}

/* When the tissue first pushed on the fetus with more than 1 N, and the most it pushed. */
typedef struct {
    double first, most;
} push;

static void track(const pt_model *m, const pt_data *d, int i, push *p)
{
    pt_tissue_status st;
    if (pt_tissue_status_get(m, d, i, &st) != PT_OK) return;
    double f = sqrt(st.force[0] * st.force[0] + st.force[1] * st.force[1] + st.force[2] * st.force[2]);
    if (f > 1 && p->first < 0) p->first = d->time;
    p->most = fmax(p->most, f);
}

static void the_head_passes_the_cervix_then_the_levator_and_ligaments(void)
{
    pt_model *all = scene_file(SCENE), *one = levator_alone();
    if (!all || !one) return;
    const char *names[3] = {"pelvic_floor", "sacrospinous_ligaments", "cervix"};
    int idx[3];
    for (int k = 0; k < 3; k++) {
        idx[k] = pt_tissue_index(all, names[k]);
        CHECK_MSG(idx[k] >= 0, "no tissue %s", names[k]);
        if (idx[k] < 0) return;
    }
    pt_data *a = pt_data_create(all), *b = pt_data_create(one);
    push p[3] = {{-1, 0}, {-1, 0}, {-1, 0}};
    long n = (long)(240 / all->dt + 0.5);
    for (long i = 0; i < n; i++) {
        int born_a = pt_event_time(all, a, PT_EV_HEAD_BORN) >= 0, born_b = pt_event_time(one, b, PT_EV_HEAD_BORN) >= 0;
        if (born_a && born_b) break;
        if (!born_a) {
            pt_step(all, a);
            for (int k = 0; k < 3; k++) track(all, a, idx[k], &p[k]);
        }
        if (!born_b) pt_step(one, b);
    }
    const int order[] = {PT_EV_DESCENT, PT_EV_FLEXION, PT_EV_ENGAGEMENT, PT_EV_HEAD_BORN};
    printf("all three tissues:");
    for (size_t k = 0; k < sizeof order / sizeof order[0]; k++)
        printf(" %s %.1f s", pt_event_name(order[k]), pt_event_time(all, a, order[k]));
    printf("; %ld steps refused\n", (long)a->warnings);
    for (int k = 0; k < 3; k++)
        printf("  %s: pushes on the fetus from %.1f s, up to %.1f N\n", names[k], p[k].first, p[k].most);
    printf("the levator alone: head born at %.1f s; %ld steps refused\n", pt_event_time(one, b, PT_EV_HEAD_BORN),
           (long)b->warnings);
    for (size_t k = 0; k < sizeof order / sizeof order[0]; k++) {
        CHECK_MSG(pt_event_time(all, a, order[k]) >= 0, "no %s", pt_event_name(order[k]));
        if (k > 0)
            CHECK_MSG(pt_event_time(all, a, order[k]) > pt_event_time(all, a, order[k - 1]), "%s before %s",
                      pt_event_name(order[k]), pt_event_name(order[k - 1]));
    }
    CHECK(pt_event_time(all, a, PT_EV_ARREST) < 0);
    CHECK_EQ_INT((int)a->warnings, 0);
    for (int k = 0; k < 3; k++) CHECK_MSG(p[k].most > 5, "%s pushed at most %.2f N", names[k], p[k].most);
    CHECK(p[2].first >= 0 && p[2].first < p[0].first && p[2].first < p[1].first);
    CHECK(pt_event_time(one, b, PT_EV_HEAD_BORN) > 0);
    CHECK(pt_event_time(all, a, PT_EV_HEAD_BORN) > pt_event_time(one, b, PT_EV_HEAD_BORN));
    pt_data_free(a);
    pt_data_free(b);
    pt_model_free(all);
    pt_model_free(one);
}

CHECK_MAIN("labour_tissues", CASE(the_head_passes_the_cervix_then_the_levator_and_ligaments))
