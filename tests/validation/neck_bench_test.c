/* The neck bench (thesis 3.2.3 without the devices): the trunk held, a known torque on the
 * head about one anatomical axis; the steady angle gives the stiffness the neck model
 * actually has, which must equal the configured one (within 1%) beyond the dead zone, and the
 * range-of-motion limits must hold. */
#include "scene.h"
#include "partus/stiffness.h"

#include <math.h>
#include <stdio.h>

/* A bench scene: fixed trunk, free head (centre of mass at the foramen magnum so that pure
 * torques do not load the translational springs), light damping so that it settles quickly. */
static pt_model *bench(const char *neck_json, const double torque[3])
{
    char json[4096];
    snprintf(json, sizeof json,
             "{\"name\": \"bench\", \"time_step_s\": 0.002, \"bodies\": ["
             "{\"name\": \"trunk\", \"mass_kg\": 2.5, \"fixed\": true, \"shape\": {\"type\": \"ellipsoid\", \"size_m\": [0.06, 0.1, 0.045]}},"
             "{\"name\": \"head\", \"mass_kg\": 1.5, \"linear_damping_ns_per_m\": 200, \"rotational_damping_nms_per_deg\": 0.02,"
             " \"position_m\": [0, 0.136, 0], \"shape\": {\"type\": \"ellipsoid\", \"size_m\": [0.047, 0.05, 0.0575]}}],"
             "\"neck\": %s,"
             "\"loads\": [{\"body\": \"head\", \"frame\": \"neck\", \"torque_nm\": [%.17g, %.17g, %.17g]}]}",
             neck_json, torque[0], torque[1], torque[2]);
    return scene_compile(json);
}

/* Steady neck angles [bend, twist, lateral] (rad) under a constant torque in the neck frame. */
static int steady_angles(const char *neck_json, const double torque[3], double seconds, double out[3])
{
    out[0] = out[1] = out[2] = 0;
    pt_model *m = bench(neck_json, torque);
    if (!m) return -1;
    pt_data *d = pt_data_create(m);
    scene_run(m, d, seconds);
    pt_metrics_t x;
    pt_metrics(m, d, &x);
    out[0] = x.neck_flexion;
    out[1] = x.neck_axial;
    out[2] = x.neck_lateral;
    CHECK_EQ_INT(d->warnings, 0);
    CHECK_MSG(x.kinetic_energy < 1e-12, "not at rest after %g s: kinetic energy %g J", seconds, x.kinetic_energy);
    pt_data_free(d);
    pt_model_free(m);
    return 0;
}

typedef struct {
    int axis;           /* 0 bend, 1 twist, 2 lateral */
    double sign;        /* +1 flexion / left, -1 extension */
    double k;           /* expected stiffness, N m/rad */
    double dead;        /* rad */
    double t1, t2;      /* two torques beyond the dead zone, N m */
    const char *what;
} axis_case;

static void measure(const char *neck_json, const axis_case *c, double seconds)
{
    double a1[3], a2[3], tq[3] = {0, 0, 0};
    tq[c->axis] = c->sign * c->t1;
    if (steady_angles(neck_json, tq, seconds, a1) < 0) return;
    tq[c->axis] = c->sign * c->t2;
    if (steady_angles(neck_json, tq, seconds, a2) < 0) return;
    double th1 = c->sign * a1[c->axis], th2 = c->sign * a2[c->axis];
    double k_slope = (c->t2 - c->t1) / (th2 - th1);
    double k_point = c->t2 / (th2 - c->dead);
    printf("    %-28s k %.6g N m/deg measured (slope) %.6g, (point) %.6g; angle %.4f deg at %.4g N m\n", c->what,
           c->k * PT_DEG, k_slope * PT_DEG, k_point * PT_DEG, th2 / PT_DEG, c->t2);
    CHECK_REL(k_slope, c->k, 0.01);
    CHECK_REL(k_point, c->k, 0.01);
    for (int other = 0; other < 3; other++)
        if (other != c->axis) CHECK_NEAR(a2[other], 0, 1e-6);
}

static void nm03_table_4_5_every_axis(void)
{
    const char *neck = "{\"preset\": \"NM03-table-4.5\", \"parent_anchor_m\": [0, 0.1, 0]}";
    const double r = 180.0 / PT_PI; /* N m/deg -> N m/rad */
    axis_case cases[] = {
        {0, +1, 0.01 * r, 0, 0.05, 0.1, "NM03 flexion"},
        {0, -1, 0.04 * r, 0, 0.2, 0.4, "NM03 extension"},
        {2, +1, 2.0 * r, 0, 2.0, 5.0, "NM03 lateral bending"},
        {1, +1, 0.1 * r, 0, 0.5, 1.0, "NM03 axial rotation"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) measure(neck, &cases[i], 30);
}

static void flexion_and_extension_are_distinct(void)
{
    const char *neck = "{\"preset\": \"NM03-table-4.5\", \"parent_anchor_m\": [0, 0.1, 0]}";
    double f[3], e[3];
    const double tf[3] = {0.1, 0, 0}, te[3] = {-0.1, 0, 0};
    steady_angles(neck, tf, 30, f);
    steady_angles(neck, te, 30, e);
    /* 0.1 N m gives 10 degrees of flexion (0.01 N m/deg) but 2.5 of extension (0.04) */
    CHECK_NEAR(f[0] / PT_DEG, 10.0, 0.1);
    CHECK_NEAR(e[0] / PT_DEG, -2.5, 0.025);
}

static void nm01_torsion_beyond_its_active_angle(void)
{
    const char *neck = "{\"preset\": \"NM01-table-3.7\", \"parent_anchor_m\": [0, 0.1, 0]}";
    axis_case c = {1, +1, 100.0, 45 * PT_DEG, 5.0, 10.0, "NM01 axial rotation"};
    measure(neck, &c, 20);
    /* inside the 45 degree active angle the torsional spring does nothing: a small torque
       turns the head until the active angle and no further than the spring allows */
    double a[3];
    const double tq[3] = {0, 0.5, 0};
    steady_angles(neck, tq, 20, a);
    CHECK_NEAR(a[1], 45 * PT_DEG + 0.5 / 100.0, 1e-3 * PT_DEG);
}

static void nm02_bending_beyond_its_active_angle(void)
{
    const char *neck = "{\"preset\": \"NM02-table-3.7\", \"parent_anchor_m\": [0, 0.1, 0]}";
    axis_case cases[] = {
        {0, +1, 100.0, 45 * PT_DEG, 5.0, 10.0, "NM02 flexion"},
        {0, -1, 100.0, 45 * PT_DEG, 5.0, 10.0, "NM02 extension"},
        {1, +1, 100.0, 45 * PT_DEG, 5.0, 10.0, "NM02 axial rotation"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) measure(neck, &cases[i], 20);
}

static void nm02_luck_range_of_motion_limits(void)
{
    const char *neck = "{\"preset\": \"NM02-luck-07P\", \"parent_anchor_m\": [0, 0.1, 0]}";
    const double r = 180.0 / PT_PI;
    axis_case flex = {0, +1, 0.0245 * r, 0, 0.2, 0.4, "NM02-luck flexion"};
    measure(neck, &flex, 30);
    axis_case ext = {0, -1, 0.1271 * r, 0, 1.0, 2.0, "NM02-luck extension"};
    measure(neck, &ext, 30);
    /* no rotational stiffness, but a stop at 52.6 degrees that is 1000 x 0.0245 N m/deg stiff */
    double a[3];
    const double tq[3] = {0, 2.0, 0};
    steady_angles(neck, tq, 30, a);
    double expect = 52.6 + 2.0 / (1000 * 0.0245);
    printf("    NM02-luck axial rotation under 2 N m: %.4f deg (limit 52.6, expected %.4f)\n", a[1] / PT_DEG, expect);
    CHECK_NEAR(a[1] / PT_DEG, expect, 0.01);
    const double tl[3] = {0, 0, -2.0};
    steady_angles(neck, tl, 30, a);
    CHECK_NEAR(a[2] / PT_DEG, -(34.05 + 2.0 / (1000 * 0.0245)), 0.01);
    /* flexion beyond its 74 degree limit */
    const double tf[3] = {3.0, 0, 0};
    steady_angles(neck, tf, 60, a);
    double kf = 0.0245;
    CHECK_NEAR(a[0] / PT_DEG, 74 + (3.0 - kf * 74) / (1000 * kf), 0.01);
}

static void nm03_table_3_11_uses_the_combined_segments(void)
{
    const char *neck = "{\"preset\": \"NM03-table-3.11\", \"parent_anchor_m\": [0, 0.1, 0]}";
    const double r = 180.0 / PT_PI;
    double kf[6] = {0.3130, 0.3130, 0.0319, 0.0319, 0.3110, 0.3110};
    axis_case c = {0, +1, ptu_series_stiffness(kf, 6) * r, 0, 0.05, 0.1, "NM03-3.11 flexion"};
    measure(neck, &c, 40);
    CHECK_NEAR(round(ptu_series_stiffness(kf, 6) * 100) / 100, 0.01, 1e-12); /* Table 3.11 prints 0.01 */
}

static void nm04_two_pivots_in_series(void)
{
    const char *neck = "{\"preset\": \"NM04-tables-3.12-3.13\", \"parent_anchor_m\": [0, 0.1, 0]}";
    const double r = 180.0 / PT_PI;
    /* the two bushings act in series: upper (Table 3.12) and lower (Table 3.13) combined */
    double flex[2] = {0.1565, 0.0145}, ext[2] = {0.1833, 0.0532}, lat[2] = {0.0402, 0.0463}, ax[2] = {0.1130, 0.0104};
    double up[6] = {0.3130, 0.3130}, lo[4] = {0.0319, 0.0319, 0.3110, 0.3110};
    flex[0] = ptu_series_stiffness(up, 2);
    flex[1] = ptu_series_stiffness(lo, 4);
    axis_case cases[] = {
        {0, +1, ptu_series_stiffness(flex, 2) * r, 0, 0.05, 0.1, "NM04 flexion"},
        {0, -1, ptu_series_stiffness(ext, 2) * r, 0, 0.2, 0.4, "NM04 extension"},
        {2, +1, ptu_series_stiffness(lat, 2) * r, 0, 0.2, 0.4, "NM04 lateral bending"},
        {1, +1, ptu_series_stiffness(ax, 2) * r, 0, 0.05, 0.1, "NM04 axial rotation"},
    };
    /* the printed table values are rounded; the measured stiffness follows the unrounded ones,
       which agree with them within 1% */
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) measure(neck, &cases[i], 60);
}

static void turned_ninety_degrees_then_bent(void)
{
    /* 9 N m of axial torque turns the head 90 degrees (0.1 N m/deg); a further 0.1 N m about
       the turned head's own flexion axis (the trunk's -z after the turn) flexes it by 10
       degrees. Projecting the head's x axis on the trunk's would see no bend here at all. */
    const char *neck = "{\"preset\": \"NM03-table-4.5\", \"parent_anchor_m\": [0, 0.1, 0]}";
    double a[3];
    const double tq[3] = {0, 9.0, -0.1};
    steady_angles(neck, tq, 40, a);
    printf("    turned and bent: twist %.4f deg, bend %.4f deg, lateral %.2e deg\n", a[1] / PT_DEG, a[0] / PT_DEG,
           a[2] / PT_DEG);
    CHECK_NEAR(a[1] / PT_DEG, 90.0, 0.01);
    CHECK_NEAR(a[0] / PT_DEG, 10.0, 0.1);
    CHECK_NEAR(a[2] / PT_DEG, 0.0, 1e-4);
}

CHECK_MAIN("neck_bench", CASE(nm03_table_4_5_every_axis), CASE(flexion_and_extension_are_distinct),
           CASE(nm01_torsion_beyond_its_active_angle), CASE(nm02_bending_beyond_its_active_angle),
           CASE(nm02_luck_range_of_motion_limits), CASE(nm03_table_3_11_uses_the_combined_segments),
           CASE(nm04_two_pivots_in_series), CASE(turned_ninety_degrees_then_bent))
