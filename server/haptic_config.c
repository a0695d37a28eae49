#include "haptic_config.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

void pd_haptic_config_defaults(pd_haptic_config *h)
{
    memset(h, 0, sizeof *h);
    snprintf(h->body, sizeof h->body, "head");
    h->grasp_m[0][1] = h->grasp_m[1][1] = 0.1;
    h->coupling_b_ns_per_m = -1;
    h->model_rate_hz = 500;
}

/* An array of n finite numbers. */
static int numbers(json_t *a, double *out, size_t n)
{
    if (!json_is_array(a) || json_array_size(a) != n) return -1;
    for (size_t i = 0; i < n; i++) {
        json_t *v = json_array_get(a, i);
        if (!json_is_number(v) || !isfinite(json_number_value(v))) return -1;
        out[i] = json_number_value(v);
    }
    return 0;
}

int pd_haptic_config_parse(pd_haptic_config *h, const void *json_object, char *err, size_t errsz)
{
    json_t *o = (json_t *)json_object;
    if (!o) return 0;
    if (!json_is_object(o)) {
        snprintf(err, errsz, "config: \"haptic\" must be an object");
        return -1;
    }
    static const char *const known[] = {"socket", "session", "body", "grasp_m", "scene_box_m", "coupling_k_n_per_m",
                                        "coupling_b_ns_per_m", "model_rate_hz", NULL};
    const char *key;
    json_t *v;
    json_object_foreach(o, key, v) {
        int ok = 0;
        for (int i = 0; known[i]; i++) ok |= strcmp(key, known[i]) == 0;
        if (!ok) {
            snprintf(err, errsz, "config: haptic.%s: unknown key", key);
            return -1;
        }
    }
    if ((v = json_object_get(o, "socket"))) {
        if (!json_is_string(v) || json_string_length(v) == 0 || json_string_length(v) >= sizeof h->socket) {
            snprintf(err, errsz, "config: \"haptic.socket\" must be a path of 1 to %zu characters", sizeof h->socket - 1);
            return -1;
        }
        snprintf(h->socket, sizeof h->socket, "%s", json_string_value(v));
    }
    if ((v = json_object_get(o, "session"))) {
        if (!json_is_integer(v) || json_integer_value(v) < 0 || json_integer_value(v) > 1000000) {
            snprintf(err, errsz, "config: \"haptic.session\" must be a session id (0 = the first session)");
            return -1;
        }
        h->session = (unsigned)json_integer_value(v);
    }
    if ((v = json_object_get(o, "body"))) {
        if (!json_is_string(v) || json_string_length(v) == 0 || json_string_length(v) >= sizeof h->body) {
            snprintf(err, errsz, "config: \"haptic.body\" must be a body name");
            return -1;
        }
        snprintf(h->body, sizeof h->body, "%s", json_string_value(v));
    }
    if ((v = json_object_get(o, "grasp_m"))) {
        int bad = !json_is_array(v) || json_array_size(v) < 1 || json_array_size(v) > 2;
        for (size_t i = 0; !bad && i < json_array_size(v); i++) bad = numbers(json_array_get(v, i), h->grasp_m[i], 3) < 0;
        if (bad) {
            snprintf(err, errsz, "config: \"haptic.grasp_m\" must be one or two [x, y, z] points in metres");
            return -1;
        }
        if (json_array_size(v) == 1) memcpy(h->grasp_m[1], h->grasp_m[0], sizeof h->grasp_m[0]);
    }
    if ((v = json_object_get(o, "scene_box_m"))) {
        int bad = numbers(v, h->scene_box_m, 6) < 0;
        for (int i = 0; !bad && i < 3; i++) bad = !(h->scene_box_m[3 + i] > h->scene_box_m[i]);
        if (bad) {
            snprintf(err, errsz, "config: \"haptic.scene_box_m\" must be [x0, y0, z0, x1, y1, z1] with x1 > x0 ...");
            return -1;
        }
        h->have_scene_box = 1;
    }
    struct { const char *key; double *dst, min, max; } nums[] = {
        {"coupling_k_n_per_m", &h->coupling_k_n_per_m, 0, 1e5},
        {"coupling_b_ns_per_m", &h->coupling_b_ns_per_m, 0, 1e3},
        {"model_rate_hz", &h->model_rate_hz, 200, 1000},
    };
    for (size_t i = 0; i < sizeof nums / sizeof nums[0]; i++) {
        if (!(v = json_object_get(o, nums[i].key))) continue;
        if (!json_is_number(v) || !(json_number_value(v) >= nums[i].min && json_number_value(v) <= nums[i].max)) {
            snprintf(err, errsz, "config: \"haptic.%s\" must be a number in [%g, %g]", nums[i].key, nums[i].min,
                     nums[i].max);
            return -1;
        }
        *nums[i].dst = json_number_value(v);
    }
    return 0;
}
