#include "script.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int ptb_caps_preset(const char *model, ptb_caps *out)
{
    /* DESIGN.md section 6 and thesis Table 3.4 (160 x 120 x 70 mm workspace, 3.3 N peak). */
    memset(out, 0, sizeof *out);
    double half[3] = {0.080, 0.060, 0.035};
    for (int i = 0; i < 3; i++) {
        out->workspace_min_m[i] = -half[i];
        out->workspace_max_m[i] = half[i];
    }
    out->max_force_n = 3.3;
    if (strcmp(model, "touch") == 0) {
        out->max_stiffness_n_per_m = 400;
        out->max_damping_ns_per_m = 4;
    } else if (strcmp(model, "omni") == 0) {
        out->max_stiffness_n_per_m = 700;
        out->max_damping_ns_per_m = 5;
    } else {
        return -1;
    }
    snprintf(out->name, sizeof out->name, "sim-%s", model);
    return 0;
}

/* Parses exactly n numbers from the rest of a line. */
static int numbers(const char *p, double *v, int n)
{
    for (int i = 0; i < n; i++) {
        char *end;
        errno = 0;
        v[i] = strtod(p, &end);
        if (end == p || errno != 0 || !isfinite(v[i])) return -1;
        p = end;
    }
    while (*p == ' ' || *p == '\t' || *p == '\r') p++;
    return *p == 0 ? 0 : -1;
}

int ptb_script_parse(ptb_script *s, const char *text, const char *name, char *err, size_t errsz)
{
    memset(s, 0, sizeof *s);
    ptb_caps_preset("touch", &s->caps);
    s->mass_kg = 0.2;
    s->damping_ns_per_m = 2.0;
    s->tail_s = 0.5;
    s->fault_t = INFINITY;
    int line = 0;
    const char *p = text;
    while (*p) {
        line++;
        const char *eol = strchr(p, '\n');
        size_t n = eol ? (size_t)(eol - p) : strlen(p);
        char buf[256];
        if (n >= sizeof buf) {
            snprintf(err, errsz, "%s:%d: line longer than %zu characters", name, line, sizeof buf - 1);
            return -1;
        }
        memcpy(buf, p, n);
        buf[n] = 0;
        p = eol ? eol + 1 : p + n;
        char *hash = strchr(buf, '#');
        if (hash) *hash = 0;
        char word[32];
        int used = 0;
        if (sscanf(buf, " %31s%n", word, &used) != 1) continue;
        const char *rest = buf + used;
        double v[4];
        int bad = 0;
        if (strcmp(word, "mode") == 0) {
            char m[16];
            if (sscanf(rest, " %15s", m) == 1 && strcmp(m, "path") == 0) s->mode = PTT_SCRIPT_PATH;
            else if (sscanf(rest, " %15s", m) == 1 && strcmp(m, "force") == 0) s->mode = PTT_SCRIPT_FORCE;
            else {
                snprintf(err, errsz, "%s:%d: mode must be path or force", name, line);
                return -1;
            }
        } else if (strcmp(word, "caps") == 0) {
            char m[16];
            if (sscanf(rest, " %15s", m) != 1 || ptb_caps_preset(m, &s->caps) < 0) {
                snprintf(err, errsz, "%s:%d: caps must be touch or omni", name, line);
                return -1;
            }
        } else if (strcmp(word, "max_force") == 0) {
            bad = numbers(rest, v, 1) < 0 || !(v[0] > 0);
            s->caps.max_force_n = v[0];
        } else if (strcmp(word, "max_stiffness") == 0) {
            bad = numbers(rest, v, 1) < 0 || v[0] < 0;
            s->caps.max_stiffness_n_per_m = v[0];
        } else if (strcmp(word, "max_damping") == 0) {
            bad = numbers(rest, v, 1) < 0 || v[0] < 0;
            s->caps.max_damping_ns_per_m = v[0];
        } else if (strcmp(word, "mass") == 0) {
            bad = numbers(rest, v, 1) < 0 || !(v[0] > 0);
            s->mass_kg = v[0];
        } else if (strcmp(word, "damping") == 0) {
            bad = numbers(rest, v, 1) < 0 || v[0] < 0;
            s->damping_ns_per_m = v[0];
        } else if (strcmp(word, "start") == 0) {
            bad = numbers(rest, s->start_m, 3) < 0;
        } else if (strcmp(word, "tail") == 0) {
            bad = numbers(rest, v, 1) < 0 || v[0] < 0;
            s->tail_s = v[0];
        } else if (strcmp(word, "fault") == 0) {
            bad = numbers(rest, v, 1) < 0 || v[0] < 0;
            s->fault_t = v[0];
        } else if (strcmp(word, "buttons") == 0) {
            if (s->nbuttons >= PTB_SCRIPT_MAX_BUTTONS) {
                snprintf(err, errsz, "%s:%d: more than %d button changes", name, line, PTB_SCRIPT_MAX_BUTTONS);
                return -1;
            }
            bad = numbers(rest, v, 2) < 0 || v[1] < 0 || v[1] > 255 || v[1] != floor(v[1]) ||
                  (s->nbuttons > 0 && v[0] < s->button_t[s->nbuttons - 1]);
            s->button_t[s->nbuttons] = v[0];
            s->button_mask[s->nbuttons++] = (uint32_t)v[1];
        } else if (strcmp(word, "key") == 0) {
            if (s->nkeys >= PTB_SCRIPT_MAX_KEYS) {
                snprintf(err, errsz, "%s:%d: more than %d keys", name, line, PTB_SCRIPT_MAX_KEYS);
                return -1;
            }
            if (numbers(rest, v, 4) < 0) {
                snprintf(err, errsz, "%s:%d: key needs four numbers: t a b c", name, line);
                return -1;
            }
            if (v[0] < 0 || (s->nkeys > 0 && !(v[0] > s->key_t[s->nkeys - 1]))) {
                snprintf(err, errsz, "%s:%d: key times must be >= 0 and increasing", name, line);
                return -1;
            }
            s->key_t[s->nkeys] = v[0];
            memcpy(s->key_v[s->nkeys], v + 1, 3 * sizeof(double));
            s->nkeys++;
        } else {
            snprintf(err, errsz, "%s:%d: unknown item \"%s\"", name, line, word);
            return -1;
        }
        if (bad) {
            snprintf(err, errsz, "%s:%d: bad value for %s", name, line, word);
            return -1;
        }
    }
    if (s->nkeys == 0) {
        snprintf(err, errsz, "%s: no keys", name);
        return -1;
    }
    return ptb_caps_check(&s->caps, err, errsz);
}

int ptb_script_load(ptb_script *s, const char *path, char *err, size_t errsz)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errsz, "%s: %s", path, strerror(errno));
        return -1;
    }
    /* Scripts are small: 4096 keys of a short line each. */
    size_t cap = 1 << 20, n;
    char *text = malloc(cap + 1);
    if (!text) {
        fclose(f);
        snprintf(err, errsz, "%s: out of memory", path);
        return -1;
    }
    n = fread(text, 1, cap, f);
    int too_long = n == cap && fgetc(f) != EOF;
    fclose(f);
    text[n] = 0;
    int rc;
    if (too_long) {
        snprintf(err, errsz, "%s: larger than %zu bytes", path, cap);
        rc = -1;
    } else {
        rc = ptb_script_parse(s, text, path, err, errsz);
    }
    free(text);
    return rc;
}

/* Index i with key_t[i] <= t < key_t[i+1], clamped to the ends. */
static int segment(const ptb_script *s, double t)
{
    int lo = 0, hi = s->nkeys - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (s->key_t[mid] <= t) lo = mid;
        else hi = mid;
    }
    return lo;
}

/* Tangent at key i (central difference over neighbours; zero at the ends). */
static double tangent(const ptb_script *s, int i, int axis)
{
    if (i <= 0 || i >= s->nkeys - 1) return 0;
    return (s->key_v[i + 1][axis] - s->key_v[i - 1][axis]) / (s->key_t[i + 1] - s->key_t[i - 1]);
}

void ptb_script_path(const ptb_script *s, double t, double pos[3], double vel[3])
{
    if (s->nkeys == 1 || t <= s->key_t[0] || t >= s->key_t[s->nkeys - 1]) {
        int i = t <= s->key_t[0] ? 0 : s->nkeys - 1;
        for (int a = 0; a < 3; a++) {
            pos[a] = s->key_v[i][a];
            vel[a] = 0;
        }
        return;
    }
    int i = segment(s, t);
    double h = s->key_t[i + 1] - s->key_t[i];
    double u = (t - s->key_t[i]) / h;
    double u2 = u * u, u3 = u2 * u;
    /* Cubic Hermite basis and its derivative with respect to u. */
    double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
    double d00 = 6 * u2 - 6 * u, d10 = 3 * u2 - 4 * u + 1, d01 = -6 * u2 + 6 * u, d11 = 3 * u2 - 2 * u;
    for (int a = 0; a < 3; a++) {
        double p0 = s->key_v[i][a], p1 = s->key_v[i + 1][a];
        double m0 = tangent(s, i, a) * h, m1 = tangent(s, i + 1, a) * h;
        pos[a] = h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1;
        vel[a] = (d00 * p0 + d10 * m0 + d01 * p1 + d11 * m1) / h;
    }
}

void ptb_script_force(const ptb_script *s, double t, double f[3])
{
    if (s->nkeys == 1 || t <= s->key_t[0] || t >= s->key_t[s->nkeys - 1]) {
        int i = t <= s->key_t[0] ? 0 : s->nkeys - 1;
        memcpy(f, s->key_v[i], 3 * sizeof(double));
        return;
    }
    int i = segment(s, t);
    double w = (t - s->key_t[i]) / (s->key_t[i + 1] - s->key_t[i]);
    for (int a = 0; a < 3; a++) f[a] = (1 - w) * s->key_v[i][a] + w * s->key_v[i + 1][a];
}

uint32_t ptb_script_buttons(const ptb_script *s, double t)
{
    uint32_t m = 0;
    for (int i = 0; i < s->nbuttons && s->button_t[i] <= t; i++) m = s->button_mask[i];
    return m;
}

double ptb_script_end(const ptb_script *s) { return s->key_t[s->nkeys - 1] + s->tail_s; }
