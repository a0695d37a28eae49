/* Scripts of the simulated device: what the parser refuses (naming file and line), and the
 * path and force profiles it produces, against hand values and finite differences. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "script.h"

static ptb_script s;

static int refuses(const char *text, const char *expect)
{
    char err[256] = "";
    if (ptb_script_parse(&s, text, "t.txt", err, sizeof err) == 0) return 0;
    CHECK_MSG(strstr(err, expect) != NULL, "error \"%s\" does not mention \"%s\"", err, expect);
    return 1;
}

static void bad_scripts_refused(void)
{
    CHECK(refuses("mode path\n", "t.txt: no keys"));
    CHECK(refuses("key 0 1 2\n", "t.txt:1: key needs four numbers"));
    CHECK(refuses("key 0 1 2 3\nkey 0 1 2 3\n", "t.txt:2: key times"));
    CHECK(refuses("# c\nkey 1 0 0 0\nkey 0.5 0 0 0\n", "t.txt:3: key times"));
    CHECK(refuses("key 0 0 0 nan\n", "t.txt:1: key needs four numbers"));
    CHECK(refuses("mode drift\n", "t.txt:1: mode must be path or force"));
    CHECK(refuses("caps phantom9\n", "t.txt:1: caps must be touch or omni"));
    CHECK(refuses("mass 0\nkey 0 0 0 0\n", "t.txt:1: bad value for mass"));
    CHECK(refuses("wiggle 3\n", "t.txt:1: unknown item \"wiggle\""));
    CHECK(refuses("key 0 0 0 0 extra\n", "t.txt:1: key needs four numbers"));
    CHECK(refuses("max_force 80\nkey 0 0 0 0\n", "max force 80 N"));
    char err[256];
    CHECK(ptb_script_load(&s, "/nonexistent/script.txt", err, sizeof err) < 0 && strstr(err, "No such file"));
}

static void path_passes_through_keys_with_continuous_velocity(void)
{
    char err[256] = "";
    const char *text = "mode path  # comment\ncaps omni\nkey 0 0 0 0\nkey 0.5 0.02 0.01 0\n"
                       "key 1.0 0 0.02 0\nkey 2.0 -0.01 0 0.005\ntail 0.25\n";
    CHECK_MSG(ptb_script_parse(&s, text, "t.txt", err, sizeof err) == 0, "%s", err);
    CHECK_NEAR(s.caps.max_stiffness_n_per_m, 700, 0);
    CHECK_NEAR(ptb_script_end(&s), 2.25, 1e-12);
    double p[3], v[3];
    for (int k = 0; k < s.nkeys; k++) {
        ptb_script_path(&s, s.key_t[k], p, v);
        for (int a = 0; a < 3; a++) CHECK_NEAR(p[a], s.key_v[k][a], 1e-12);
    }
    ptb_script_path(&s, 0, p, v);
    CHECK_NEAR(v[0], 0, 1e-12);
    ptb_script_path(&s, 3.0, p, v);
    CHECK_NEAR(p[0], -0.01, 0);
    CHECK_NEAR(v[0], 0, 0);
    /* Velocity: equal either side of an inner key, and the derivative of the position. */
    double h = 1e-7, pl[3], vl[3], pr[3], vr[3];
    ptb_script_path(&s, 0.5 - 1e-9, pl, vl);
    ptb_script_path(&s, 0.5 + 1e-9, pr, vr);
    for (int a = 0; a < 3; a++) CHECK_NEAR(vl[a], vr[a], 1e-6);
    /* Tangent at key 1: central difference over its neighbours. */
    CHECK_NEAR(vr[0], (0.0 - 0.0) / 1.0, 1e-6);
    CHECK_NEAR(vr[1], (0.02 - 0.0) / 1.0, 1e-6);
    for (double t = 0.05; t < 2.0; t += 0.173) {
        double a[3], b[3], va[3];
        ptb_script_path(&s, t - h, a, va);
        ptb_script_path(&s, t + h, b, va);
        ptb_script_path(&s, t, p, v);
        for (int k = 0; k < 3; k++) CHECK_NEAR(v[k], (b[k] - a[k]) / (2 * h), 1e-6);
    }
}

static void force_profile_and_buttons(void)
{
    char err[256] = "";
    const char *text = "mode force\nmass 0.3\ndamping 1.5\nstart 0.01 0 0\nfault 2.5\n"
                       "buttons 0.5 1\nbuttons 1.0 3\nkey 0 0 0 0\nkey 1 2 -1 0\nkey 3 2 -1 0\n";
    CHECK_MSG(ptb_script_parse(&s, text, "t.txt", err, sizeof err) == 0, "%s", err);
    CHECK_EQ_INT(s.mode, PTT_SCRIPT_FORCE);
    CHECK_NEAR(s.mass_kg, 0.3, 0);
    CHECK_NEAR(s.start_m[0], 0.01, 0);
    CHECK_NEAR(s.fault_t, 2.5, 0);
    double f[3];
    ptb_script_force(&s, 0.25, f);
    CHECK_NEAR(f[0], 0.5, 1e-12);
    CHECK_NEAR(f[1], -0.25, 1e-12);
    ptb_script_force(&s, 10, f);
    CHECK_NEAR(f[0], 2, 0);
    CHECK_EQ_INT(ptb_script_buttons(&s, 0.4), 0);
    CHECK_EQ_INT(ptb_script_buttons(&s, 0.5), 1);
    CHECK_EQ_INT(ptb_script_buttons(&s, 7), 3);
}

CHECK_MAIN("bridge_script", CASE(bad_scripts_refused), CASE(path_passes_through_keys_with_continuous_velocity),
           CASE(force_profile_and_buttons))
