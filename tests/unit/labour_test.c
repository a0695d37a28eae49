/* Labour: the expulsion profile, fetal positions, and the cardinal-movement detector against
 * scripted trajectories whose events are known by construction. */
#include "scene.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Head and trunk held (kinematic) so that a test moves them; NM03 neck between them. */
static const char *kinematic_json =
    "{\"time_step_s\": 0.01, \"bodies\": ["
    "{\"name\": \"trunk\", \"mass_kg\": 2.5, \"fixed\": true, \"position_m\": [0, -0.136, 0],"
    " \"shape\": {\"type\": \"ellipsoid\", \"size_m\": [0.06, 0.1, 0.045]}},"
    "{\"name\": \"head\", \"mass_kg\": 1.5, \"fixed\": true, \"position_m\": [0, 0, 0],"
    " \"shape\": {\"type\": \"ellipsoid\", \"size_m\": [0.047, 0.05, 0.0575]}}],"
    "\"neck\": {\"preset\": \"NM03-table-4.5\", \"parent_anchor_m\": [0, 0.1, 0]},"
    "\"labour\": {\"fetal_position\": \"%s\", \"head_position_m\": [0, 0.1, 0], \"interspinous_y_m\": -0.04,"
    " \"outlet_y_m\": -0.09, \"stall_s\": 5 %s}}";

static pt_model *kinematic(const char *position, const char *extra)
{
    char json[4096];
    snprintf(json, sizeof json, kinematic_json, position, extra);
    return scene_compile(json);
}

static void expulsion_profile(void)
{
    pt_model *m = kinematic("LOT", ", \"expulsion\": {\"base_n\": 30, \"peak_start_n\": 50, \"peak_max_n\": 150,"
                                   " \"ramp_s\": 100, \"period_s\": 20, \"duty\": 0.5}");
    if (!m) return;
    pt_data *d = pt_data_create(m);
    pt_labour_metrics x;
    /* mid-contraction of the cycle starting at t = 40: peak 50 + 100 * 45 / 100 = 95 N */
    scene_run(m, d, 45.0 - 0.01);
    pt_step(m, d);
    (void)x;
    CHECK_NEAR(d->labour_out[3], 30 + (50 + 100 * 44.99 / 100 - 30) * pow(sin(PT_PI * (4.99 / 20) / 0.5), 2), 1e-9);
    /* between contractions: the base */
    scene_run(m, d, 10);
    CHECK_NEAR(d->labour_out[3], 30, 1e-9);
    /* a manual override wins, and -1 gives the profile back */
    char err[256];
    CHECK_EQ_INT(pt_param_set(m, d, "expulsion.override_n", 80, err, sizeof err), PT_OK);
    pt_step(m, d);
    CHECK_NEAR(d->labour_out[3], 80, 0);
    CHECK_EQ_INT(pt_param_set(m, d, "expulsion.override_n", 2000, err, sizeof err), PT_ERANGE);
    CHECK_EQ_INT(pt_param_set(m, d, "expulsion.override_n", -1, err, sizeof err), PT_OK);
    /* after the ramp the peak is the maximum: t = 205 is mid-contraction */
    scene_run(m, d, 205 - d->time - 0.01);
    pt_step(m, d);
    CHECK_NEAR(d->labour_out[3], 150, 0.01); /* the force of a step is taken at its start, t = 204.99 */
    pt_data_free(d);
    pt_model_free(m);
}

/* The push turns from the expulsion axis to the fetal axis (trunk centre to head centre) between
 * two stations. A free trunk beside a fixed head, with no neck and nothing else acting on it,
 * takes the push alone: its change of velocity over a step is the push times dt over its mass,
 * so its direction is the push's. The head is placed at stations 0 (above the turn), 4 (half way
 * from 2 to 6) and 8 (beyond it); the trunk sits 10 cm beside and above it, so the fetal axis is
 * 45 degrees off the expulsion axis (straight down). */
static void the_push_turns_to_the_fetal_axis_as_the_head_descends(void)
{
    const double station[3] = {0, 4, 8}, weight[3] = {0, 0.5, 1};
    for (int k = 0; k < 3; k++) {
        double y = 0.05 - 0.04 - station[k] / 100; /* the leading point 5 cm below the centre */
        char json[2048];
        snprintf(json, sizeof json,
                 "{\"time_step_s\": 0.001, \"bodies\": ["
                 "{\"name\": \"head\", \"mass_kg\": 1.5, \"fixed\": true, \"position_m\": [0, %.17g, 0],"
                 " \"shape\": {\"type\": \"ellipsoid\", \"size_m\": [0.047, 0.05, 0.0575]}},"
                 "{\"name\": \"trunk\", \"mass_kg\": 2.5, \"inertia_kg_m2\": [0.01, 0.01, 0.01], \"position_m\": [0.1, %.17g, 0]}],"
                 "\"labour\": {\"head\": \"head\", \"trunk\": \"trunk\", \"interspinous_y_m\": -0.04, \"outlet_y_m\": -0.09,"
                 " \"expulsion\": {\"override_n\": 100, \"fetal_axis_from_station_cm\": 2, \"fetal_axis_to_station_cm\": 6}}}",
                 y, y + 0.1);
        pt_model *m = scene_compile(json);
        if (!m) return;
        pt_data *d = pt_data_create(m);
        int t = pt_body_index(m, "trunk");
        pt_step(m, d); /* the station of this step's update steers the next push */
        double v0[3] = {d->body_vel[3 * t], d->body_vel[3 * t + 1], d->body_vel[3 * t + 2]};
        /* the fetal axis from where the trunk is when the push is taken, at the step's start */
        double fetal[3] = {-d->body_pos[3 * t], y - d->body_pos[3 * t + 1], -d->body_pos[3 * t + 2]};
        double fn = sqrt(fetal[0] * fetal[0] + fetal[1] * fetal[1] + fetal[2] * fetal[2]), want[3], w = 0;
        for (int j = 0; j < 3; j++) {
            want[j] = (j == 1 ? -(1 - weight[k]) : 0) + weight[k] * fetal[j] / fn;
            w += want[j] * want[j];
        }
        w = sqrt(w);
        pt_step(m, d);
        double dv[3], n = 0;
        for (int j = 0; j < 3; j++) dv[j] = d->body_vel[3 * t + j] - v0[j], n += dv[j] * dv[j];
        n = sqrt(n);
        pt_labour_metrics lm;
        pt_labour_metrics_of(m, d, &lm);
        CHECK_NEAR(lm.station_cm, station[k], 1e-9);
        CHECK_NEAR(n, 100 * 0.001 / 2.5, 1e-9);
        for (int j = 0; j < 3; j++) CHECK_NEAR(dv[j] / n, want[j] / w, 1e-9);
        CHECK(k == 0 || fabs(dv[0] / n) > 0.3); /* turned off the expulsion axis */
        pt_data_free(d);
        pt_model_free(m);
    }
}

static void fetal_positions_set_the_initial_rotation(void)
{
    for (int p = 0; p < PT_NPOSITION; p++) {
        pt_model *m = kinematic(pt_position_name(p), "");
        if (!m) return;
        pt_data *d = pt_data_create(m);
        pt_labour_metrics x;
        pt_labour_metrics_of(m, d, &x);
        double want = pt_position_angle_deg(p);
        double diff = fmod(x.rotation_deg - want + 540.0, 360.0) - 180.0;
        CHECK_MSG(fabs(diff) < 1e-9, "%s: rotation %.6f deg, expected %.1f", pt_position_name(p), x.rotation_deg, want);
        CHECK_EQ_INT(pt_position_nearest(want + 10), p);
        /* vertex down, the trunk above the head, head and trunk aligned (no neck angle) */
        pt_quat q = ptu_q_load(&d->body_quat[4 * m->head_body]);
        pt_vec3 up = ptu_q_rotate(q, ptu_v3(0, 1, 0));
        CHECK_NEAR(up.y, -1, 1e-12);
        CHECK(d->body_pos[3 * m->trunk_body + 1] > d->body_pos[3 * m->head_body + 1]);
        CHECK_NEAR(x.leading_y, 0.1 + 0.0 - 0.05, 1e-9); /* head origin at y 0.1, semi-axis 5 cm */
        pt_data_free(d);
        pt_model_free(m);
    }
    /* a 10 degree pelvis tilt tips the vertex and the push by 10 degrees about x */
    pt_model *m = kinematic("OP", ", \"pelvis_tilt_deg\": 10");
    if (!m) return;
    pt_data *d = pt_data_create(m);
    pt_vec3 v = ptu_q_rotate(ptu_q_load(&d->body_quat[4 * m->head_body]), ptu_v3(0, 1, 0));
    CHECK_NEAR(acos(-v.y) / PT_DEG, 10, 1e-9);
    CHECK_NEAR(acos(-m->expulsion_axis[1]) / PT_DEG, 10, 1e-9);
    pt_data_free(d);
    pt_model_free(m);
}

/* The fetal position turns the whole fetus about the head: the head, the trunk and a shoulder
 * girdle the scene joins to the trunk by a bushing keep their poses relative to one another; the
 * fixed pelvis that holds the trunk upright by another bushing stays where it is. */
static void a_shoulder_girdle_turns_with_the_trunk(void)
{
    static const char *json =
        "{\"time_step_s\": 0.01, \"bodies\": ["
        "{\"name\": \"pelvis\", \"mass_kg\": 1, \"fixed\": true, \"inertia_kg_m2\": [0.01, 0.01, 0.01], \"position_m\": [0.01, 0.02, 0.03]},"
        "{\"name\": \"trunk\", \"mass_kg\": 2.1, \"position_m\": [0, -0.136, 0.01],"
        " \"shape\": {\"type\": \"ellipsoid\", \"size_m\": [0.05, 0.1, 0.045]}},"
        "{\"name\": \"shoulders\", \"mass_kg\": 0.4, \"position_m\": [0.004, -0.07, 0.012],"
        " \"shape\": {\"type\": \"ellipsoid\", \"size_m\": [0.062, 0.025, 0.0425]}},"
        "{\"name\": \"head\", \"mass_kg\": 1.5, \"position_m\": [0, 0, 0],"
        " \"shape\": {\"type\": \"ellipsoid\", \"size_m\": [0.047, 0.05, 0.0575]}}],"
        "\"neck\": {\"preset\": \"NM03-table-4.5\", \"parent_anchor_m\": [0, 0.1, 0]},"
        "\"bushings\": [{\"name\": \"girdle\", \"parent\": \"trunk\", \"child\": \"shoulders\", \"parent_anchor_m\": [0.004, 0.066, 0.002],"
        " \"k_shear_n_per_m\": 5000, \"k_compression_n_per_m\": 20000, \"k_tension_n_per_m\": 20000},"
        " {\"name\": \"upright\", \"parent\": \"pelvis\", \"child\": \"trunk\", \"release_on\": \"head born\"}],"
        "\"labour\": {\"fetal_position\": \"%s\", \"head_position_m\": [0, 0.1, 0], \"pelvis_tilt_deg\": 10}}";
    const char *positions[] = {"LOT", "ROT", "OP", "LOA"};
    for (size_t k = 0; k < sizeof positions / sizeof positions[0]; k++) {
        char text[2048];
        snprintf(text, sizeof text, json, positions[k]);
        pt_model *m = scene_compile(text);
        if (!m) return;
        pt_data *d = pt_data_create(m);
        int t = m->trunk_body, g = pt_body_index(m, "shoulders"), p = pt_body_index(m, "pelvis");
        pt_quat qt = ptu_q_load(&d->body_quat[4 * t]), qg = ptu_q_load(&d->body_quat[4 * g]);
        /* the girdle in the trunk's frame: where the scene put it, unturned */
        pt_vec3 rel = ptu_q_unrotate(qt, ptu_v3_sub(ptu_v3_load(&d->body_pos[3 * g]), ptu_v3_load(&d->body_pos[3 * t])));
        pt_quat qrel = ptu_q_mul(ptu_q_conj(qt), qg);
        CHECK_MSG(fabs(rel.x - 0.004) < 1e-12 && fabs(rel.y - 0.066) < 1e-12 && fabs(rel.z - 0.002) < 1e-12,
                  "%s: girdle at (%g, %g, %g) in the trunk's frame", positions[k], rel.x, rel.y, rel.z);
        CHECK_NEAR(fabs(qrel.w), 1, 1e-12);
        CHECK_NEAR(d->body_pos[3 * p], 0.01, 0);
        CHECK_NEAR(d->body_pos[3 * p + 2], 0.03, 0);
        CHECK_NEAR(d->body_quat[4 * p + 3], 1, 0);
        /* and at rest: the girdle's bushing carries nothing at the start */
        pt_step(m, d);
        for (int b = 0; b < m->nbushing; b++)
            if (!strcmp(m->bushing_name[b], "girdle")) CHECK(ptu_v3_norm(ptu_v3_load(&d->bushing_force[3 * b])) < 1e-9);
        pt_data_free(d);
        pt_model_free(m);
    }
}

/* Moves head and trunk together (head origin to y, rotated by rot about the pelvis y axis from
 * the start, flexed by flex about the head's own x axis at its origin); the trunk's rotation lags
 * the head's by lag, which twists the neck. */
static void pose(const pt_model *m, pt_data *d, const pt_quat q0h, const pt_quat q0t, pt_vec3 t_off,
                 double y, double rot_deg, double flex_deg, double trunk_y_extra, double lag_deg)
{
    pt_quat r = ptu_q_axis_angle(ptu_v3(0, 1, 0), -rot_deg * PT_DEG);
    pt_quat rt = ptu_q_axis_angle(ptu_v3(0, 1, 0), -(rot_deg - lag_deg) * PT_DEG);
    int h = m->head_body, t = m->trunk_body;
    pt_quat qt = ptu_q_mul(rt, q0t);
    pt_quat qh = ptu_q_mul(ptu_q_mul(r, q0h), ptu_q_axis_angle(ptu_v3(1, 0, 0), flex_deg * PT_DEG));
    pt_vec3 origin = ptu_v3(0, y, 0);
    ptu_v3_store(&d->body_pos[3 * h], ptu_v3_add(origin, ptu_q_rotate(qh, ptu_v3_load(&m->body_com[3 * h]))));
    ptu_q_store(&d->body_quat[4 * h], qh);
    ptu_v3_store(&d->body_pos[3 * t], ptu_v3_add(ptu_v3_add(origin, ptu_q_rotate(rt, t_off)), ptu_v3(0, trunk_y_extra, 0)));
    ptu_q_store(&d->body_quat[4 * t], qt);
}

typedef struct {
    double y, rot, flex, trunk_extra, lag;
} waypoint;

/* Plays a piecewise-linear script (one waypoint per second) and returns the data. */
static pt_data *play(const pt_model *m, const waypoint *w, int n, double hold_s)
{
    pt_data *d = pt_data_create(m);
    int h = m->head_body, t = m->trunk_body;
    pt_quat q0h = ptu_q_load(&d->body_quat[4 * h]), q0t = ptu_q_load(&d->body_quat[4 * t]);
    pt_vec3 t_off = ptu_v3_sub(ptu_v3_load(&d->body_pos[3 * t]), ptu_v3(0, 0.1, 0));
    pt_step(m, d);
    double total = (n - 1) + hold_s;
    while (d->time < total) {
        double s = d->time < n - 1 ? d->time : n - 1;
        int i = (int)s < n - 1 ? (int)s : n - 2;
        double f = s - i;
        const waypoint *a = &w[i], *b = &w[i + 1];
        pose(m, d, q0h, q0t, t_off, a->y + f * (b->y - a->y), a->rot + f * (b->rot - a->rot),
             a->flex + f * (b->flex - a->flex), a->trunk_extra + f * (b->trunk_extra - a->trunk_extra),
             a->lag + f * (b->lag - a->lag));
        pt_step(m, d);
    }
    return d;
}

static void cardinal_movements_in_order(void)
{
    pt_model *m = kinematic("LOT", "");
    if (!m) return;
    /* LOT: descend, flex, rotate to OA (+90) with the shoulders lagging 45 degrees, extend below
       +2, head out, restitute (untwist to LOA) and rotate externally (shoulders front-to-back,
       the occiput back to LOT), trunk out */
    const waypoint w[] = {
        {0.10, 0, 0, 0, 0},       /* t 0 */
        {0.06, 0, 0, 0, 0},       /* 1: descending */
        {0.02, 0, 20, 0, 0},      /* 2: flexed, engaged (centre below the inlet at ~t 2.3) */
        {-0.02, 60, 25, 0, 30},   /* 3: internal rotation */
        {-0.05, 90, 25, 0, 45},   /* 4: OA, station +6, shoulders oblique */
        {-0.08, 90, -20, 0, 45},  /* 5: extension */
        {-0.15, 90, -20, 0, 45},  /* 6: head born (centre below -0.09 - 0.05) */
        {-0.16, 45, 0, 0, 0},     /* 7: restitution, back in line with the shoulders */
        {-0.17, 0, 0, 0, 0},      /* 8: external rotation, the shoulders front-to-back */
        {-0.18, 0, 0, -0.3, 0},   /* 9: trunk out */
    };
    pt_data *d = play(m, w, 10, 1);
    const int order[] = {PT_EV_DESCENT, PT_EV_FLEXION, PT_EV_ENGAGEMENT, PT_EV_INTERNAL_ROTATION, PT_EV_EXTENSION,
                         PT_EV_HEAD_BORN, PT_EV_RESTITUTION, PT_EV_EXTERNAL_ROTATION, PT_EV_EXPULSION};
    double prev = 0;
    for (size_t i = 0; i < sizeof order / sizeof order[0]; i++) {
        double t = pt_event_time(m, d, order[i]);
        printf("    %-18s %6.2f s\n", pt_event_name(order[i]), t);
        CHECK_MSG(t >= prev, "%s at %g s, before the previous event (%g s)", pt_event_name(order[i]), t, prev);
        prev = t;
    }
    /* times from the script: descent of 1 cm at 0.25 s; flexion 10 degrees at t = 1.5 */
    CHECK_NEAR(pt_event_time(m, d, PT_EV_DESCENT), 0.25, 0.011);
    CHECK_NEAR(pt_event_time(m, d, PT_EV_FLEXION), 1.5, 0.011);
    CHECK_NEAR(pt_event_time(m, d, PT_EV_INTERNAL_ROTATION), 2.75, 0.011);
    CHECK(pt_event_time(m, d, PT_EV_ARREST) < 0);
    pt_labour_metrics x;
    pt_labour_metrics_of(m, d, &x);
    CHECK_NEAR(x.rotation_deg, 0, 1e-6);
    pt_data_free(d);
    pt_model_free(m);
}

/* Internal rotation is a turn of the occiput towards the symphysis. LOT turned 70 degrees the
 * other way, towards the sacrum, is none; ROT turned 70 degrees forward is one, on the way
 * (at 135, ROA); LOA turned 35 degrees forward reaches OA within 15 degrees and is one. The
 * event comes within two 10 ms steps of the crossing: a pose shows at the end of its step. */
static void internal_rotation_is_a_turn_towards_the_symphysis(void)
{
    const struct { const char *position; double turn, when; } cases[] = {
        {"LOT", -70, -1}, {"ROT", -70, 2 + 45.0 / 70.0}, {"LOA", 35, 2 + 30.0 / 35.0}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        pt_model *m = kinematic(cases[c].position, "");
        if (!m) return;
        const waypoint w[] = {{0.10, 0, 0, 0, 0}, {0.06, 0, 0, 0, 0}, {0.02, 0, 0, 0, 0}, {-0.02, cases[c].turn, 0, 0, 0}};
        pt_data *d = play(m, w, 4, 0.5);
        pt_labour_metrics x;
        pt_labour_metrics_of(m, d, &x);
        double start = pt_position_angle_deg(pt_position_nearest(x.rotation_deg - cases[c].turn));
        CHECK_MSG(fabs(x.rotation_deg - start - cases[c].turn) < 1e-6, "%s: rotation %.3f deg", cases[c].position,
                  x.rotation_deg);
        double t = pt_event_time(m, d, PT_EV_INTERNAL_ROTATION);
        if (cases[c].when < 0) CHECK_MSG(t < 0, "%s turned %+.0f: internal rotation at %g s", cases[c].position,
                                         cases[c].turn, t);
        else CHECK_MSG(t >= cases[c].when && t - cases[c].when < 0.021, "%s turned %+.0f: internal rotation at %g s, not %g s",
                       cases[c].position, cases[c].turn, t, cases[c].when);
        pt_data_free(d);
        pt_model_free(m);
    }
}

/* Restitution is the born head untwisting on its neck back into line with the shoulders, and
 * external rotation the shoulders turning front-to-back with the head following (1.2.5). LOT
 * turned to OA with its shoulders 45 degrees behind:
 * - the head turned back in line with them restitutes, but its shoulders stay oblique;
 * - head and shoulders turned together back to LOT (shoulders front-to-back) do both;
 * - head and shoulders turned on together by 60 degrees do neither (the shoulders go across);
 * and ROT mirrors the second. A head born with no twist: born transverse without internal
 * rotation, turned 60 degrees with its trunk, has neither; turned to OA as one with its trunk
 * and on to ROT with it, the shoulders come front-to-back again: external rotation alone. */
static void restitution_untwists_and_external_rotation_follows_the_shoulders(void)
{
    const struct { const char *position; double at_birth, lag, head_after, lag_after; int rotated, restitution, external; } cases[] = {
        {"LOT", 90, 45, 45, 0, 1, 1, 0},   {"LOT", 90, 45, 0, 0, 1, 1, 1},   {"LOT", 90, 45, 150, 45, 1, 0, 0},
        {"ROT", -90, -45, 0, 0, 1, 1, 1},  {"LOT", 0, 0, 60, 0, 0, 0, 0},    {"LOT", 90, 0, 180, 0, 1, 0, 1}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        pt_model *m = kinematic(cases[c].position, "");
        if (!m) return;
        double b = cases[c].at_birth, lag = cases[c].lag;
        /* rotations in the script are turns from the start (ROT's is 180, and its turn to OA -90) */
        const waypoint w[] = {{0.10, 0, 0, 0, 0},      {0.02, 0, 20, 0, 0},
                              {-0.05, b, 20, 0, lag},  {-0.15, b, 0, 0, lag},
                              {-0.16, cases[c].head_after, 0, 0, cases[c].lag_after}};
        pt_data *d = play(m, w, 5, 0.5);
        CHECK(pt_event_time(m, d, PT_EV_HEAD_BORN) > 0);
        CHECK_EQ_INT(pt_event_time(m, d, PT_EV_INTERNAL_ROTATION) >= 0, cases[c].rotated);
        CHECK_MSG((pt_event_time(m, d, PT_EV_RESTITUTION) >= 0) == cases[c].restitution,
                  "case %zu (%s born at %+g, lag %+g, then %+g lag %+g): restitution at %g s", c, cases[c].position, b, lag,
                  cases[c].head_after, cases[c].lag_after, pt_event_time(m, d, PT_EV_RESTITUTION));
        CHECK_MSG((pt_event_time(m, d, PT_EV_EXTERNAL_ROTATION) >= 0) == cases[c].external,
                  "case %zu (%s born at %+g, lag %+g, then %+g lag %+g): external rotation at %g s", c, cases[c].position, b,
                  lag, cases[c].head_after, cases[c].lag_after, pt_event_time(m, d, PT_EV_EXTERNAL_ROTATION));
        pt_data_free(d);
        pt_model_free(m);
    }
}

/* A trunk that drops below the outlet while the head is still above it (round the outside of the
 * pelvis, where no wall holds it) is not a delivery. */
static void expulsion_needs_the_head_born(void)
{
    pt_model *m = kinematic("LOT", "");
    if (!m) return;
    const waypoint w[] = {{0.10, 0, 0, 0, 0}, {0.02, 0, 0, 0, 0}, {0.02, 0, 0, -0.5, 0}};
    pt_data *d = play(m, w, 3, 1);
    CHECK(d->body_pos[3 * m->trunk_body + 1] < m->outlet_y);
    CHECK(pt_event_time(m, d, PT_EV_HEAD_BORN) < 0);
    CHECK(pt_event_time(m, d, PT_EV_EXPULSION) < 0);
    pt_data_free(d);
    pt_model_free(m);
}

/* A trunk already past the outlet when the head is born went round the outside of the pelvis
 * and dragged the head out: no expulsion, however low it goes. */
static void a_trunk_round_the_outside_is_no_delivery(void)
{
    pt_model *m = kinematic("LOT", "");
    if (!m) return;
    const waypoint w[] = {{0.10, 0, 0, 0, 0}, {0.02, 0, 0, -0.5, 0}, {-0.16, 0, 0, -0.5, 0}, {-0.16, 0, 0, -0.8, 0}};
    pt_data *d = play(m, w, 4, 1);
    CHECK(pt_event_time(m, d, PT_EV_HEAD_BORN) > 1);
    CHECK(d->body_pos[3 * m->trunk_body + 1] < m->outlet_y - 0.5);
    CHECK(pt_event_time(m, d, PT_EV_EXPULSION) < 0);
    pt_data_free(d);
    pt_model_free(m);
}

static void arrests_say_why(void)
{
    struct { const char *pos; double rot_end; int born; int reason; } cases[] = {
        {"LOT", 10, 0, PT_ARREST_TRANSVERSE},
        {"OP", 0, 0, PT_ARREST_PERSISTENT_OP},
        {"LOT", 90, 1, PT_ARREST_SHOULDER_DYSTOCIA},
        {"LOT", 80, 0, PT_ARREST_DESCENT},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        pt_model *m = kinematic(cases[c].pos, "");
        if (!m) return;
        double stop_y = cases[c].born ? -0.16 : -0.03;
        const waypoint w[] = {{0.10, 0, 0, 0, 0}, {0.03, 0, 15, 0, 0}, {stop_y, cases[c].rot_end, 15, 0, 0}};
        pt_data *d = play(m, w, 3, 8);
        double t = pt_event_time(m, d, PT_EV_ARREST);
        CHECK_MSG(t > 0, "case %zu: no arrest", c);
        /* descent stops at t = 2; the arrest comes stall_s = 5 s later */
        CHECK_NEAR(t, 7.0, 0.05);
        CHECK_MSG(pt_arrest_reason(m, d) == cases[c].reason, "case %zu: %s, expected %s", c,
                  pt_arrest_name(pt_arrest_reason(m, d)), pt_arrest_name(cases[c].reason));
        pt_data_free(d);
        pt_model_free(m);
    }
}

static void labour_errors_are_named(void)
{
    char err[4096];
    const char *j = "{\"bodies\": [{\"name\": \"trunk\", \"mass_kg\": 2, \"inertia_kg_m2\": [1, 1, 1]},"
                    "{\"name\": \"head\", \"mass_kg\": 1, \"inertia_kg_m2\": [1, 1, 1]}],"
                    "\"labour\": {\"fetal_position\": \"LOX\", \"outlet_y_m\": 0.05, \"expulsion\": {\"peak_max_n\": -5, \"pek\": 1,"
                    " \"fetal_axis_from_station_cm\": 6, \"fetal_axis_to_station_cm\": 2}}}";
    CHECK(pt_spec_parse(j, strlen(j), err, sizeof err) == NULL);
    CHECK_MSG(strstr(err, "labour.fetal_position: 'LOX' is not a position"), "%s", err);
    CHECK_MSG(strstr(err, "labour.head: the head needs an ellipsoid"), "%s", err);
    CHECK_MSG(strstr(err, "labour.expulsion.peak_max_n: -5 N is outside the allowed range 0 to 1000 N"), "%s", err);
    CHECK_MSG(strstr(err, "labour.expulsion.pek: unknown field"), "%s", err);
    CHECK_MSG(strstr(err, "labour.outlet_y_m: the outlet"), "%s", err);
    CHECK_MSG(strstr(err, "labour.expulsion.fetal_axis_to_station_cm: (2 cm) must not lie above"), "%s", err);
}

CHECK_MAIN("labour", CASE(expulsion_profile), CASE(the_push_turns_to_the_fetal_axis_as_the_head_descends), CASE(fetal_positions_set_the_initial_rotation), CASE(a_shoulder_girdle_turns_with_the_trunk),
           CASE(cardinal_movements_in_order), CASE(internal_rotation_is_a_turn_towards_the_symphysis),
           CASE(restitution_untwists_and_external_rotation_follows_the_shoulders), CASE(expulsion_needs_the_head_born),
           CASE(a_trunk_round_the_outside_is_no_delivery), CASE(arrests_say_why),
           CASE(labour_errors_are_named))
