/* Caldwell-Moloy pelvimetry presets, embedded (the default pelvis needs no file) and readable
 * from assets/anatomy/pelvimetry-presets.json, which carries their sources. */
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "partus/anatomy.h"
#include "fail.h"
#include "partus/error.h"

static const char *const type_names[PTT_PELVIS_NTYPE] = {"gynecoid", "android", "anthropoid", "platypelloid"};

/* cm and degrees, as in the JSON file. */
static const double presets[PTT_PELVIS_NTYPE][7] = {
    {11.5, 13.0, 10.5, 11.0, 11.5, 2.5, 95},
    {11.0, 12.5, 9.0, 9.0, 10.5, 1.0, 70},
    {12.5, 11.5, 10.0, 10.0, 12.0, 2.0, 85},
    {10.0, 14.0, 11.0, 11.5, 10.5, 2.0, 110},
};

static const char *const keys[7] = {"conjugate_cm", "inlet_transverse_cm", "interspinous_cm", "intertuberous_cm",
                                    "outlet_ap_cm", "sacral_depth_cm", "subpubic_angle_deg"};

static void fill(pt_pelvimetry *p, const double v[7])
{
    *p = (pt_pelvimetry){0.01 * v[0], 0.01 * v[1], 0.01 * v[2], 0.01 * v[3], 0.01 * v[4], 0.01 * v[5], v[6] * PT_DEG};
}

int pt_pelvimetry_preset(int type, pt_pelvimetry *p)
{
    if (type < 0 || type >= PTT_PELVIS_NTYPE) return PT_EINVAL;
    fill(p, presets[type]);
    return 0;
}

int pt_pelvis_type_from_name(const char *name)
{
    for (int i = 0; name && i < PTT_PELVIS_NTYPE; i++)
        if (!strcmp(name, type_names[i])) return i;
    return PT_ENOENT;
}

const char *pt_pelvis_type_name(int type) { return type >= 0 && type < PTT_PELVIS_NTYPE ? type_names[type] : NULL; }

int pt_pelvimetry_preset_load(const char *path, const char *name, pt_pelvimetry *p, char *err, size_t errsz)
{
    json_error_t je;
    json_t *root = json_load_file(path, 0, &je);
    if (!root) return ptu_fail(err, errsz, PT_EINVAL, "%s:%d: %s", path, je.line, je.text);
    json_t *pr = json_object_get(json_object_get(root, "presets"), name);
    int rc = 0;
    double v[7];
    if (!json_is_object(pr)) rc = ptu_fail(err, errsz, PT_ENOENT, "%s: no preset presets.%s", path, name);
    for (int i = 0; i < 7 && !rc; i++) {
        json_t *x = json_object_get(pr, keys[i]);
        if (!json_is_number(x) || !isfinite(json_number_value(x)))
            rc = ptu_fail(err, errsz, PT_EINVAL, "%s: presets.%s.%s is not a number", path, name, keys[i]);
        else v[i] = json_number_value(x);
    }
    json_decref(root);
    if (!rc) fill(p, v);
    return rc;
}
