/* Soft tissue inside pt_step: a rigid sphere released onto a Neo-Hookean block (a scenario's
 * "tissues" entry) comes to rest on it, checked against a second method and against itself.
 *
 * Second method: the sphere-on-block loop written out by hand, as tests/validation/
 * contact_sphere_cube_test.c runs it (TLED advance, projection, inelastic sharing of the
 * sphere's vertical momentum with the nodes it touches), on the same mesh and material. The two
 * couple the sphere to the tissue differently (pt_step carries last step's tissue force with the
 * contact nodes' mass; the loop shares momentum within the step), so they agree only at rest,
 * where both must carry the sphere's weight on the same discrete tissue: the test compares the
 * rest depth (within 2% of the indentation) and the force (within 0.5% of the weight).
 * Also: the rest is quiet (kinetic energy below 1e-6 J), mass scaling leaves the rest depth
 * unchanged, results are bit-identical on 1 and 2 threads, a snapshot resumes bit-identically,
 * a softer tissue set at run time lets the sphere sink deeper, a step that would invert an
 * element is rolled back without NaN, a sphere stopped while it crushed the block is pushed back
 * out by it, a sphere on a bone plate flattens the element held there without stalling the
 * scene, a layer pinched against bone yields and recovers, a failed tissue advance is undone by the step's backup, and a block left with
 * elements inverted recovers. */
#include <math.h>
#include <omp.h>
#include <stdlib.h>

#include "scene.h"
#include "contact_tissue.h"
#include "tissue_model.h"
#include "tled_internal.h"

static const double R = 0.03, MASS = 1.0, TOP = 0.04, G = 9.81;

static char *scenario(int cells, double target_dt)
{
    static char buf[4096];
    snprintf(buf, sizeof buf,
             "{\"name\": \"sphere on block\", \"time_step_s\": 0.001, \"gravity\": true,"
             " \"bodies\": [{\"name\": \"ball\", \"mass_kg\": %g, \"linear_damping_ns_per_m\": 40,"
             "  \"position_m\": [0, %.17g, 0], \"shape\": {\"type\": \"sphere\", \"size_m\": [%g, 0, 0]}}],"
             " \"tissues\": [{\"name\": \"block\", \"box\": {\"lo_m\": [-0.06, 0, -0.06], \"hi_m\": [0.06, %g, 0.06],"
             "  \"cells\": [%d, %d, %d]}, \"damping_per_s\": 60, \"target_dt_s\": %g, \"friction\": 0,"
             "  \"fix_plane\": {\"normal\": [0, 1, 0], \"offset_m\": 0}}]}",
             MASS, TOP + R, R, TOP, cells, (cells + 2) / 3, cells, target_dt);
    return buf;
}

typedef struct {
    double depth, speed, force, kinetic;
    uint64_t hash;
    long warnings;
} rest;

static rest settle(const pt_model *m, pt_data *d, double seconds)
{
    scene_run(m, d, seconds);
    rest r;
    pt_tissue_status st;
    CHECK_EQ_INT(pt_tissue_status_get(m, d, 0, &st), PT_OK);
    r.depth = TOP + R - d->body_pos[1];
    r.speed = fabs(d->body_vel[1]);
    r.force = st.force[1];
    r.kinetic = 0.5 * MASS * (d->body_vel[0] * d->body_vel[0] + d->body_vel[1] * d->body_vel[1] +
                              d->body_vel[2] * d->body_vel[2]);
    r.hash = pt_state_hash(m, d);
    r.warnings = (long)d->warnings;
    return r;
}

/* The hand-written loop: vertical sphere, one TLED advance per step, projection, momentum shared
 * within the step (contact_sphere_cube_test.c's scheme). */
static double second_method(const pt_model *pm, double seconds)
{
    pt_tled_model m = pm->tissues->tissue[0].tled;
    pt_tled_state s;
    pt_tled_scratch w;
    CHECK(pt_tled_state_init(&m, &s) == 0);
    CHECK(pt_tled_scratch_init(&m, &w, &s) == 0);
    size_t n3 = 3 * (size_t)m.nnode;
    double *x = malloc(sizeof(double) * n3), *xp = malloc(sizeof(double) * n3);
    double h = pm->dt, y = TOP + R, v = 0, c = 40.0;
    pt_convex sphere = {.type = PTT_CONVEX_SPHERE, .size = {R}};
    pt_tissue_contact_params p = {0.0};
    for (long step = 0; step < (long)(seconds / h + 0.5); step++) {
        double yold = y, vpred = v + h * (-G - c * v / MASS), ypred = y + h * vpred;
        CHECK_EQ_INT(pt_tled_advance(&m, &s, &w, h), 0);
        for (size_t i = 0; i < n3; i++) x[i] = m.x0[i] + s.u[i], xp[i] = m.x0[i] + s.u_prev[i];
        pt_vec3 ctr = {0, ypred, 0};
        pt_tissue_body b = {&sphere, NULL, NULL, NULL, ctr, ptu_q_identity(), {ctr, {0, vpred, 0}, {0, 0, 0}}};
        pt_wrench wr = {{0, 0, 0}, {0, 0, 0}};
        ptu_tissue_project(&p, &b, m.nnode, x, xp, m.mass, m.dmask, h, &wr);
        double P = 0, mt = 0;
        for (int n = 0; n < m.nnode; n++) {
            double dy = x[3 * n + 1] - (m.x0[3 * n + 1] + s.u[3 * n + 1]);
            if (dy != 0) P += m.mass[n] * dy, mt += m.mass[n];
        }
        double d = -P / (MASS + mt);
        for (int n = 0; n < m.nnode; n++)
            if (x[3 * n + 1] != m.x0[3 * n + 1] + s.u[3 * n + 1]) x[3 * n + 1] += d;
        for (size_t i = 0; i < n3; i++) s.u[i] = x[i] - m.x0[i];
        y = ypred + d;
        v = (y - yold) / h;
    }
    free(x);
    free(xp);
    pt_tled_scratch_free(&w);
    pt_tled_state_free(&s);
    return TOP + R - y;
}

static void rests_on_the_tissue_like_the_second_method(void)
{
    pt_model *m = scene_compile(scenario(8, 1e-3));
    if (!m) return;
    pt_data *d = pt_data_create(m);
    rest r = settle(m, d, 3.0);
    double other = second_method(m, 3.0);
    printf("sphere %.0f g, R %.0f mm on a %d-element block: depth %.4f mm (second method %.4f mm), "
           "tissue force %.4f N, weight %.4f N, KE %.2e J\n",
           1000 * MASS, 1000 * R, m->tissues->nelem, 1000 * r.depth, 1000 * other, r.force, MASS * G, r.kinetic);
    CHECK(r.depth > 0);
    CHECK_REL(r.force, MASS * G, 0.005);
    CHECK_NEAR(r.depth, other, 0.02 * other);
    CHECK(r.kinetic < 1e-6);
    CHECK_EQ_INT(r.warnings, 0);
    pt_data_free(d);
    pt_model_free(m);
}

static void mass_scaling_keeps_the_rest(void)
{
    pt_model *a = scene_compile(scenario(5, 1e-3)), *b = scene_compile(scenario(5, 0));
    if (!a || !b) return;
    pt_tissue_info ia, ib;
    pt_tissue_get(a, 0, &ia);
    pt_tissue_get(b, 0, &ib);
    pt_data *da = pt_data_create(a), *db = pt_data_create(b);
    rest ra = settle(a, da, 3.0), rb = settle(b, db, 3.0);
    printf("mass scale %.1f: depth %.4f mm; unscaled (substep %.1f us): %.4f mm\n", ia.mass_scale,
           1000 * ra.depth, 1e6 * ib.dt_substep, 1000 * rb.depth);
    CHECK(ia.mass_scale > 10 && ib.mass_scale == 1.0);
    CHECK_NEAR(ra.depth, rb.depth, 0.02 * rb.depth);
    CHECK_REL(rb.force, MASS * G, 0.005);
    pt_data_free(da);
    pt_data_free(db);
    pt_model_free(a);
    pt_model_free(b);
}

static void threads_snapshot_and_runtime_material(void)
{
    pt_model *m = scene_compile(scenario(20, 1e-3));
    if (!m) return;
    CHECK(m->tissues->nelem >= m->tissues->tissue[0].tled.parallel_min_elems);
    pt_data *d1 = pt_data_create(m), *d2 = pt_data_create(m);
    omp_set_num_threads(1);
    rest r1 = settle(m, d1, 0.5);
    omp_set_num_threads(2);
    rest r2 = settle(m, d2, 0.5);
    CHECK(r1.hash == r2.hash);

    size_t sz = pt_snapshot_size(m);
    void *snap = malloc(sz);
    CHECK(pt_snapshot(m, d1, snap, sz) > 0);
    scene_run(m, d1, 0.2);
    uint64_t ahead = pt_state_hash(m, d1);
    CHECK_EQ_INT(pt_restore(m, d2, snap, sz), PT_OK);
    scene_run(m, d2, 0.2);
    CHECK(pt_state_hash(m, d2) == ahead);
    free(snap);

    rest stiff = settle(m, d1, 2.0);
    char err[256];
    CHECK_EQ_INT(pt_param_set(m, d1, "block.shear_pa", 33e3, err, sizeof err), PT_OK);
    CHECK(pt_param_set(m, d1, "block.shear_pa", 1e9, err, sizeof err) != PT_OK);
    rest soft = settle(m, d1, 2.0);
    printf("G 66 kPa: depth %.4f mm; G 33 kPa at run time: %.4f mm\n", 1000 * stiff.depth, 1000 * soft.depth);
    CHECK(soft.depth > 1.1 * stiff.depth);
    CHECK_REL(soft.force, MASS * G, 0.005);
    pt_data_free(d1);
    pt_data_free(d2);
    pt_model_free(m);
}

/* A 3 kN blow for 3 ms drives the sphere through the elements under it: the step that would
 * invert one is rolled back, the sphere and the tissue stop, and the scene settles again. */
static void an_inverting_step_is_rolled_back(void)
{
    pt_model *m = scene_compile(scenario(8, 1e-3));
    if (!m) return;
    pt_data *d = pt_data_create(m);
    settle(m, d, 0.5);
    const double at[3] = {0, TOP, 0}, push[3] = {0, -3000, 0};
    CHECK_EQ_INT(pt_apply_force(m, d, 0, at, push, 0.003), PT_OK);
    scene_run(m, d, 0.02);
    CHECK(d->warnings > 0);
    const double *u = pt_tissue_displacement(m, d, 0);
    int finite = 1;
    for (int i = 0; i < 3 * m->tissues->nnode; i++) finite &= isfinite(u[i]);
    CHECK(finite);
    rest r = settle(m, d, 3.0);
    printf("after the blow: %ld rolled-back steps; at rest again with depth %.4f mm, force %.4f N\n", r.warnings,
           1000 * r.depth, r.force);
    CHECK_REL(r.force, MASS * G, 0.01);
    CHECK(r.kinetic < 1e-6);
    pt_data_free(d);
    pt_model_free(m);
}

/* A 400 N push held for a quarter of a second (40 times the sphere's weight, as a scripted
 * client's "apply_force" may give) drives the sphere 26 mm into the 40 mm block, where the
 * projection would crush the elements under it. The refused step stops the sphere, and the
 * tissue relaxes against it, so that the tissue's push carries the sphere from the next step
 * on: it rests in the block with one step refused, and once the push ends the tissue lifts it
 * back out to rest on the block under its own weight. When the refused step let the tissue
 * relax on its own, it flowed into the stopped sphere, and the next projection crushed it again:
 * from 22 ms into the push every step was refused (228 of 250), and after the release too, the
 * sphere held 32 mm deep with no tissue force on it. */
static void a_sphere_stopped_by_a_crushing_push_is_pushed_back_out(void)
{
    pt_model *m = scene_compile(scenario(8, 1e-3));
    if (!m) return;
    pt_data *d = pt_data_create(m);
    rest before = settle(m, d, 0.5);
    const double at[3] = {0, TOP, 0}, push[3] = {0, -400, 0};
    CHECK_EQ_INT(pt_apply_force(m, d, 0, at, push, 0.25), PT_OK);
    rest pushed = settle(m, d, 0.25);
    rest after = settle(m, d, 2.0);
    printf("under 400 N: depth %.2f mm, %ld steps refused, tissue force %.1f N; released: %ld more refused, at rest "
           "with depth %.4f mm (before %.4f mm), force %.4f N, KE %.2g J\n",
           1000 * pushed.depth, pushed.warnings - before.warnings, pushed.force, after.warnings - pushed.warnings,
           1000 * after.depth, 1000 * before.depth, after.force, after.kinetic);
    CHECK(pushed.warnings > before.warnings);
    CHECK(pushed.warnings - before.warnings <= 10);
    CHECK(pushed.depth > 0.015);
    CHECK_REL(pushed.force, 400 + MASS * G, 0.1);
    CHECK_EQ_INT(after.warnings, pushed.warnings);
    CHECK(after.depth < 0.005);
    CHECK_REL(after.force, MASS * G, 0.01);
    CHECK(after.kinetic < 1e-6);
    pt_data_free(d);
    pt_model_free(m);
}

/* A layer 3 mm thick held to a bone plate at its underside, every element with a corner on the
 * plate, and a 1 cm sphere pushed onto it with 60 N, more than the layer can bear under it. The
 * plate's contact stops the sphere, which pinches the layer against the bone. The first crush
 * is refused and the sphere stopped, but the push brings it straight back: a crush of elements
 * held to bone that comes back within a few steps stands, and elements flattened before a step
 * are not counted as crushed by it. The sphere reaches the plate with 27 of the 500 steps
 * refused. Refused at every step, the crush had 359 of them refused, the sphere held 0.7 mm
 * off the plate, and every step of the second after the push refused. Released, the layer lets
 * the sphere go and stands upright again. */
static void a_layer_pinched_against_bone_yields_and_recovers(void)
{
    const char *json =
        "{\"name\": \"pinched layer\", \"time_step_s\": 0.001, \"gravity\": false,"
        " \"bodies\": [{\"name\": \"bone\", \"mass_kg\": 1, \"fixed\": true, \"inertia_kg_m2\": [1, 1, 1]},"
        "  {\"name\": \"ball\", \"mass_kg\": 0.1, \"linear_damping_ns_per_m\": 20,"
        "   \"position_m\": [0, 0.0135, 0], \"shape\": {\"type\": \"sphere\", \"size_m\": [0.01, 0, 0]}}],"
        " \"loads\": [{\"body\": \"ball\", \"force_n\": [0, -60, 0], \"start_s\": 0, \"end_s\": 0.5},"
        "  {\"body\": \"ball\", \"force_n\": [0, 0.5, 0], \"start_s\": 0.5, \"end_s\": 10}],"
        " \"contact\": {\"stiffness_n_per_m\": 100000, \"damping_ns_per_m\": 50, \"friction\": 0,"
        "  \"meshes\": [{\"body\": \"bone\", \"grid\": {\"size_m\": [0.06, 0, 0.06], \"cells\": [2, 0, 2]}}],"
        "  \"bodies\": [\"ball\"]},"
        " \"tissues\": [{\"name\": \"layer\", \"box\": {\"lo_m\": [-0.02, 0, -0.02], \"hi_m\": [0.02, 0.003, 0.02],"
        "  \"cells\": [8, 1, 8]}, \"damping_per_s\": 60, \"target_dt_s\": 0.001, \"friction\": 0,"
        "  \"contact_bodies\": [\"ball\"], \"fix_plane\": {\"normal\": [0, 1, 0], \"offset_m\": 0}}]}";
    pt_model *m = scene_compile(json);
    if (!m) return;
    pt_data *d = pt_data_create(m);
    const int ball = pt_body_index(m, "ball");
    scene_run(m, d, 0.5);
    long pushed = (long)d->warnings;
    double bottom = d->body_pos[3 * ball + 1] - 0.01;
    scene_run(m, d, 1.0);
    printf("under 60 N: %ld steps refused of 500, the sphere's lowest point %.3f mm from the plate; released: %ld more "
           "refused, the sphere %.3f mm above the plate, %d elements inverted\n",
           pushed, 1000 * bottom, (long)d->warnings - pushed, 1000 * (d->body_pos[3 * ball + 1] - 0.01),
           pt_tissue_inverted_elements(m, d, 0));
    CHECK(pushed <= 60);
    CHECK(bottom < 0.0003);
    CHECK((long)d->warnings - pushed <= 10);
    CHECK(d->body_pos[3 * ball + 1] - 0.01 > 0.002);
    CHECK_EQ_INT(pt_tissue_inverted_elements(m, d, 0), 0);
    pt_data_free(d);
    pt_model_free(m);
}

/* A 30 kg ball sinking slowly (20 kN s/m of damping) into the block, which is compiled at the
 * edge of its stable substep at rest (safety 1): the block under the ball stiffens past that
 * substep, which alone blows up within the first seconds (a run of this scene before the
 * substep followed the stiffening counted 1481 refused steps and a stretch of 14). Stepped at
 * 1 ms the ball sinks as it does at 0.25 ms, where the rest substep keeps its room: the same
 * height to 0.2 mm (of 19 mm) each second, the same largest stretch to 2%, no step refused. The
 * estimate at the end shows that the compiled substep could not have held this state. */
static char *heavy_ball(double dt)
{
    static char buf[2048];
    snprintf(buf, sizeof buf,
             "{\"name\": \"heavy ball\", \"time_step_s\": %g, \"gravity\": true,"
             " \"bodies\": [{\"name\": \"ball\", \"mass_kg\": 30, \"linear_damping_ns_per_m\": 20000,"
             "  \"position_m\": [0, 0.0701, 0], \"shape\": {\"type\": \"sphere\", \"size_m\": [0.03, 0, 0]}}],"
             " \"tissues\": [{\"name\": \"block\", \"box\": {\"lo_m\": [-0.06, 0, -0.06], \"hi_m\": [0.06, 0.04, 0.06],"
             "  \"cells\": [12, 4, 12]}, \"damping_per_s\": 60, \"target_dt_s\": 0.001, \"safety\": 1, \"friction\": 0,"
             "  \"fix_plane\": {\"normal\": [0, 1, 0], \"offset_m\": 0}}]}",
             dt);
    return buf;
}

static void a_stiffening_block_keeps_a_stable_substep(void)
{
    pt_model *m[2] = {scene_compile(heavy_ball(1e-3)), scene_compile(heavy_ball(2.5e-4))};
    if (!m[0] || !m[1]) return;
    pt_data *d[2] = {pt_data_create(m[0]), pt_data_create(m[1])};
    double stretch[2] = {0, 0};
    for (int second = 1; second <= 4; second++) {
        for (int k = 0; k < 2; k++) {
            long n = (long)(1.0 / m[k]->dt + 0.5);
            for (long i = 0; i < n; i++) {
                pt_step(m[k], d[k]);
                pt_tissue_strain st;
                CHECK_EQ_INT(pt_tissue_strain_get(m[k], d[k], 0, &st), PT_OK);
                stretch[k] = fmax(stretch[k], st.max_stretch);
            }
        }
        printf("%d s: ball at %.3f mm (%.3f mm at 0.25 ms)\n", second, 1000 * d[0]->body_pos[1], 1000 * d[1]->body_pos[1]);
        CHECK_NEAR(d[0]->body_pos[1], d[1]->body_pos[1], 2e-4);
    }
    pt_tissue_info info;
    pt_tissue_status st;
    CHECK_EQ_INT(pt_tissue_get(m[0], 0, &info), PT_OK);
    CHECK_EQ_INT(pt_tissue_status_get(m[0], d[0], 0, &st), PT_OK);
    printf("largest stretch %.3f (%.3f at 0.25 ms); %ld substeps in %ld steps, the last %.0f us; largest frequency "
           "%.0f rad/s, so the compiled substep %.0f us is %.2f of 2/omega\n",
           stretch[0], stretch[1], st.substeps, (long)d[0]->nstep, 1e6 * st.substep, st.max_frequency,
           1e6 * info.dt_substep, info.dt_substep * st.max_frequency / 2);
    CHECK(0.07 - d[0]->body_pos[1] > 0.015);
    CHECK_REL(stretch[0], stretch[1], 0.02);
    CHECK_EQ_INT(d[0]->warnings, 0);
    CHECK_EQ_INT(d[1]->warnings, 0);
    CHECK(st.substeps > d[0]->nstep);
    CHECK(info.dt_substep * st.max_frequency > 2.0);
    CHECK(st.substep * st.max_frequency <= 1.8 + 1e-12);
    for (int k = 0; k < 2; k++) {
        pt_data_free(d[k]);
        pt_model_free(m[k]);
    }
}

/* A non-finite tissue force fails the tissue's advance inside pt_step. The TLED keeps no copy
 * of its own there: pt_step's backup of the whole state puts the tissue back where the step
 * found it, at rest, and counts the step. With the force gone the next step passes. */
static void a_failed_tissue_advance_is_restored_by_the_step(void)
{
    pt_model *m = scene_compile(scenario(8, 1e-3));
    if (!m) return;
    pt_data *d = pt_data_create(m);
    settle(m, d, 0.2);
    const int n3 = 3 * m->tissues->nnode;
    double *before = malloc(sizeof(double) * (size_t)n3);
    memcpy(before, d->tissue_u, sizeof(double) * (size_t)n3);
    const double ball_y = d->body_pos[1];
    const long warnings = (long)d->warnings;
    d->tissue_f_ext[3 * (m->tissues->nnode - 1)] = NAN;
    pt_step(m, d);
    CHECK_EQ_INT((long)d->warnings, warnings + 1);
    CHECK(memcmp(before, d->tissue_u, sizeof(double) * (size_t)n3) == 0);
    CHECK(memcmp(d->tissue_u, d->tissue_u_prev, sizeof(double) * (size_t)n3) == 0);
    CHECK(d->body_pos[1] == ball_y);
    d->tissue_f_ext[3 * (m->tissues->nnode - 1)] = 0;
    pt_step(m, d);
    CHECK_EQ_INT((long)d->warnings, warnings + 1);
    int finite = 1;
    for (int i = 0; i < n3; i++) finite &= isfinite(d->tissue_u[i]);
    CHECK(finite);
    free(before);
    pt_data_free(d);
    pt_model_free(m);
}

/* A step can end with an element inverted: the explicit update of its last substep is not
 * checked (checking every element after every step costs 14% of the step). Here one free node
 * away from the sphere is thrown 1.3 layers up through the elements above it, as that update
 * would leave it. Every following step must pass: refusing them would return to the same state
 * and refuse again, for ever. The elements push back out and the sphere comes to rest again.
 * (The wave the throw sends lets the frictionless sphere slide some millimetres off the
 * centre, where the nodes under it carry it at another depth; so the depth is not compared.) */
static void a_block_left_inverted_recovers(void)
{
    pt_model *m = scene_compile(scenario(8, 1e-3));
    if (!m) return;
    pt_data *d = pt_data_create(m);
    rest before = settle(m, d, 0.5);
    const pt_tled_model *tl = &m->tissues->tissue[0].tled;
    int node = -1;
    const double layer = TOP / ((8 + 2) / 3);
    for (int n = 0; n < tl->nnode && node < 0; n++) {
        const double *x = tl->x0 + 3 * n;
        if (fabs(x[0] - 0.045) < 1e-9 && fabs(x[1] - layer) < 1e-9 && fabs(x[2] - 0.045) < 1e-9) node = n;
    }
    CHECK(node >= 0);
    if (node < 0) return;
    d->tissue_u[3 * node + 1] += 1.3 * layer;
    d->tissue_u_prev[3 * node + 1] += 1.3 * layer;
    int inverted = pt_tissue_inverted_elements(m, d, 0);
    CHECK(inverted > 0);
    rest after = settle(m, d, 2.0);
    const double *u = pt_tissue_displacement(m, d, 0);
    double back = sqrt(u[3 * node] * u[3 * node] + u[3 * node + 1] * u[3 * node + 1] + u[3 * node + 2] * u[3 * node + 2]);
    printf("%d elements inverted; after 2 s: %ld steps rolled back, %d inverted, the node %.3f mm from its place, "
           "depth %.4f mm (before %.4f mm), force %.4f N, KE %.2g J\n",
           inverted, after.warnings - before.warnings, pt_tissue_inverted_elements(m, d, 0), 1000 * back,
           1000 * after.depth, 1000 * before.depth, after.force, after.kinetic);
    CHECK_EQ_INT(after.warnings, before.warnings);
    CHECK_EQ_INT(pt_tissue_inverted_elements(m, d, 0), 0);
    CHECK(back < 1e-3);
    CHECK_REL(after.force, MASS * G, 0.01);
    CHECK(after.kinetic < 1e-6);
    pt_data_free(d);
    pt_model_free(m);
}

/* A layer on bone: one small tetrahedron with three corners held on a bone plate, under a 1 cm
 * sphere pushed onto the plate with 60 N, far more than the element can bear (its bulk modulus
 * over its 8 mm^2 base is about 8 N). The plate's contact stops the sphere, whose surface then
 * lies below the element's free corner's place: the projection presses that corner onto the
 * other three and flattens the element, and no stopping of the sphere can undo it, since the
 * push brings the sphere back at the next step. That step is let through: the sphere rests on
 * the plate, which carries the push less the element's bounded force, and no step is refused.
 * Refused as a crush, every step from the first contact on was refused: the scene stood still
 * for good, as the trunk did on the levator's attachment to the Visible Human Female's pubis. */
static void a_body_on_bone_flattens_the_tissue_held_there_without_stalling(void)
{
    char path[] = "/tmp/partus-layer-XXXXXX.inp";
    int fd = mkstemps(path, 4);
    CHECK(fd >= 0);
    if (fd < 0) return;
    FILE *f = fdopen(fd, "w");
    fputs("*NODE\n1, -0.002, 0, -0.002\n2, 0, 0, 0.002\n3, 0.002, 0, -0.002\n4, 0, 0.004, 0\n"
          "*ELEMENT, TYPE=C3D4\n1, 1, 2, 3, 4\n",
          f);
    fclose(f);
    char json[2048];
    snprintf(json, sizeof json,
             "{\"name\": \"layer on bone\", \"time_step_s\": 0.001, \"gravity\": false,"
             " \"bodies\": [{\"name\": \"bone\", \"mass_kg\": 1, \"fixed\": true, \"inertia_kg_m2\": [1, 1, 1]},"
             "  {\"name\": \"ball\", \"mass_kg\": 0.1, \"linear_damping_ns_per_m\": 20,"
             "   \"position_m\": [0, 0.0145, 0], \"shape\": {\"type\": \"sphere\", \"size_m\": [0.01, 0, 0]}}],"
             " \"loads\": [{\"body\": \"ball\", \"force_n\": [0, -60, 0], \"start_s\": 0, \"end_s\": 10}],"
             " \"contact\": {\"stiffness_n_per_m\": 100000, \"damping_ns_per_m\": 50, \"friction\": 0,"
             "  \"meshes\": [{\"body\": \"bone\", \"grid\": {\"size_m\": [0.04, 0, 0.04], \"cells\": [2, 0, 2]}}],"
             "  \"bodies\": [\"ball\"]},"
             " \"tissues\": [{\"name\": \"layer\", \"mesh\": \"%s\", \"damping_per_s\": 60, \"target_dt_s\": 0.001,"
             "  \"friction\": 0, \"contact_bodies\": [\"ball\"], \"fix_plane\": {\"normal\": [0, 1, 0], \"offset_m\": 0}}]}",
             path);
    pt_model *m = scene_compile(json);
    remove(path);
    if (!m) return;
    pt_data *d = pt_data_create(m);
    const int ball = pt_body_index(m, "ball");
    scene_run(m, d, 0.5);
    const pt_tled_model *tl = &m->tissues->tissue[0].tled;
    int held = 0;
    for (int n = 0; n < tl->nnode; n++) held += tl->dmask[n] == 7;
    const double *u = pt_tissue_displacement(m, d, 0);
    double J = ptu_tled_element_J(tl, 0, u), bottom = d->body_pos[3 * ball + 1] - 0.01;
    pt_tissue_status st;
    CHECK_EQ_INT(pt_tissue_status_get(m, d, 0, &st), PT_OK);
    printf("after 0.5 s under 60 N: %ld steps refused; the sphere's lowest point %.3f mm from the plate, the element "
           "at volume ratio %.3f, its force on the sphere %.2f N\n",
           (long)d->warnings, 1000 * bottom, J, st.force[1]);
    CHECK_EQ_INT(held, 3);
    CHECK_EQ_INT((int)d->warnings, 0);
    CHECK(J < 0.01);
    /* On the plate: 60 N into 100 kN/m is 0.6 mm, less what the element carries. */
    CHECK(bottom < 0 && bottom > -0.0007);
    CHECK(st.force[1] > 0 && st.force[1] < 20);
    CHECK(fabs(d->body_vel[3 * ball + 1]) < 1e-3);
    pt_data_free(d);
    pt_model_free(m);
}

/* The shipped demo scene, struck from above for a quarter of a second at 2 s with 3 and 10 kN
 * (the "apply_force" limit), then left to run on through its 15 N load from 3 to 6 s. The
 * blow is refused where it would crush the block, and the block, relaxing against the stopped
 * head, crushes elements under it on its own: that relaxation stands, so the block throws the
 * head back up and it settles where it settles unstruck. Checked against the same scene without
 * the blow: at 6.5 s the head rests within 0.05 mm of it, no step is refused after 2.5 s and no
 * element is left inverted. When the relaxation was refused as a crush too, the head stayed
 * 37 mm deep in the 40 mm block and every step from the blow on was refused (9,975 and 9,992 of the
 * 10,000). */
static void a_blow_on_the_demo_block_leaves_it_running(void)
{
    pt_model *m = scene_file("assets/scenarios/tissue-demo.json");
    if (!m) return;
    const int head = pt_body_index(m, "head");
    pt_data *d = pt_data_create(m);
    scene_run(m, d, 6.5);
    const double unstruck = d->body_pos[3 * head + 1];
    pt_data_free(d);
    const double blows[] = {3000, 10000};
    for (int k = 0; k < 2; k++) {
        d = pt_data_create(m);
        scene_run(m, d, 2.0);
        const double at[3] = {0, d->body_pos[3 * head + 1], 0}, push[3] = {0, -blows[k], 0};
        CHECK_EQ_INT(pt_apply_force(m, d, head, at, push, 0.25), PT_OK);
        scene_run(m, d, 0.5);
        long struck = (long)d->warnings;
        scene_run(m, d, 4.0);
        double y = d->body_pos[3 * head + 1];
        int inverted = pt_tissue_inverted_elements(m, d, 0);
        printf("%.0f N for 0.25 s: %ld steps refused, %ld after 2.5 s; at 6.5 s the head at %.4f mm (unstruck %.4f "
               "mm), %d elements inverted\n",
               blows[k], struck, (long)d->warnings - struck, 1000 * y, 1000 * unstruck, inverted);
        CHECK(struck > 0);
        CHECK_EQ_INT((int)(d->warnings - struck), 0);
        CHECK(fabs(y - unstruck) < 5e-5);
        CHECK_EQ_INT(inverted, 0);
        pt_data_free(d);
    }
    pt_model_free(m);
}

/* A tissue that starts inside a body it touches is refused when the scene is compiled, with the
 * body, the nodes and the depth: projected out all at once in the first step, the cervix ring
 * generated around the gynecoid inlet, 13 mm into the default fetal head, was stretched 79 times
 * over with 26 elements inverted, and every later step was refused. The sphere on the block
 * started 10 mm into it is refused; 0.5 mm into it, within the millimetre the first step may
 * move a node, it compiles; so does the labour scene with the sacrospinous ligaments. */
static void a_tissue_that_starts_inside_a_body_is_refused(void)
{
    const double depth[2] = {0.010, 0.0005};
    for (int k = 0; k < 2; k++) {
        char json[2048], err[1024] = "";
        snprintf(json, sizeof json,
                 "{\"name\": \"overlap\", \"time_step_s\": 0.001, \"gravity\": true,"
                 " \"bodies\": [{\"name\": \"ball\", \"mass_kg\": 1, \"position_m\": [0, %.6f, 0],"
                 "  \"shape\": {\"type\": \"sphere\", \"size_m\": [%g, 0, 0]}}],"
                 " \"tissues\": [{\"name\": \"block\", \"box\": {\"lo_m\": [-0.06, 0, -0.06], \"hi_m\": [0.06, %g, 0.06],"
                 "  \"cells\": [8, 3, 8]}, \"fix_plane\": {\"normal\": [0, 1, 0], \"offset_m\": 0}}]}",
                 TOP + R - depth[k], R, TOP);
        pt_spec *sp = pt_spec_parse(json, strlen(json), err, sizeof err);
        pt_model *m = sp ? pt_compile(sp, err, sizeof err) : NULL;
        pt_spec_free(sp);
        printf("the sphere %.1f mm into the block: %s\n", 1000 * depth[k], m ? "compiled" : err);
        if (k == 0) {
            CHECK(m == NULL);
            CHECK_MSG(strstr(err, "tissue 'block'") && strstr(err, "inside body 'ball'") && strstr(err, "10.0 mm deep"),
                      "%s", err);
        } else {
            CHECK_MSG(m != NULL, "%s", err);
        }
        pt_model_free(m);
    }
    const char *kinds[2] = {"cervix", "sacrospinous"};
    for (int k = 0; k < 2; k++) {
        char *text = scene_text("assets/scenarios/labour-lot.json"), err[1024] = "";
        if (!text) return;
        static char json[1 << 16];
        const char *at = strstr(text, "\"tissues\": [");
        CHECK(at != NULL);
        if (!at) return;
        int head = (int)(at - text) + (int)strlen("\"tissues\": [");
        snprintf(json, sizeof json,
                 "%.*s{\"name\": \"%s\", \"anatomy\": {\"kind\": \"%s\", \"pelvis\": \"gynecoid\", \"resolution\": "
                 "\"coarse\"}, \"target_dt_s\": 0.002, \"mass_scaling\": \"selective\", \"contact_bodies\": [\"head\", "
                 "\"trunk\"]}, %s",
                 head, text, kinds[k], kinds[k], text + head);
        pt_spec *sp = pt_spec_parse(json, strlen(json), err, sizeof err);
        pt_model *m = sp ? pt_compile(sp, err, sizeof err) : NULL;
        pt_spec_free(sp);
        printf("labour-lot with the %s: %s\n", kinds[k], m ? "compiled" : err);
        if (k == 0) {
            CHECK(m == NULL);
            CHECK_MSG(strstr(err, "tissue 'cervix'") && strstr(err, "inside body 'head'"), "%s", err);
        } else {
            CHECK_MSG(m != NULL, "%s", err);
        }
        pt_model_free(m);
    }
}

CHECK_MAIN("tissue_scene", CASE(rests_on_the_tissue_like_the_second_method), CASE(mass_scaling_keeps_the_rest),
           CASE(threads_snapshot_and_runtime_material), CASE(an_inverting_step_is_rolled_back),
           CASE(a_sphere_stopped_by_a_crushing_push_is_pushed_back_out),
           CASE(a_body_on_bone_flattens_the_tissue_held_there_without_stalling),
           CASE(a_layer_pinched_against_bone_yields_and_recovers),
           CASE(a_failed_tissue_advance_is_restored_by_the_step),
           CASE(a_block_left_inverted_recovers), CASE(a_stiffening_block_keeps_a_stable_substep),
           CASE(a_blow_on_the_demo_block_leaves_it_running), CASE(a_tissue_that_starts_inside_a_body_is_refused))
