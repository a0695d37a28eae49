#include "assessment.h"
#include "daemon.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

void pd_assessment_clear(pd_session *s) { memset(s->rom, 0, sizeof s->rom); }

void pd_assessment_track(pd_session *s)
{
    if (s->m->neck_bushing < 0) return;
    pt_metrics_t x;
    pt_metrics(s->m, s->d, &x);
    double axial = fabs(x.neck_axial);
    if (axial > s->rom[0]) s->rom[0] = axial;
    if (x.neck_flexion > s->rom[1]) s->rom[1] = x.neck_flexion;
    if (-x.neck_flexion > s->rom[2]) s->rom[2] = -x.neck_flexion;
}

/* A parameter in its own unit, or NAN when the scene has none of that name. */
static double param(const pd_session *s, const char *path)
{
    int i = pt_param_find(s->m, path);
    return i < 0 ? NAN : pt_param_get(s->m, s->d, i);
}

/* CSV text field: quoted, with quotes doubled. */
static void csv_text(FILE *f, const char *t)
{
    fputc('"', f);
    for (; *t; t++) {
        if (*t == '"') fputc('"', f);
        fputc(*t == '\n' || *t == '\r' ? ' ' : *t, f);
    }
    fputc('"', f);
}

char *pd_assessment_record(pd_session *s, json_t *id, json_t *args, ptp_err *result)
{
    static const char *const allowed[] = {"session", "position", "comments", NULL};
    char err[1400];
    const char *position = NULL, *comments = "";
    ptp_err rc = ptp_args_only(args, allowed, err, sizeof err);
    if (rc == PTP_OK) rc = ptp_arg_string(args, "position", 1, 63, &position, err, sizeof err);
    if (rc == PTP_OK && json_object_get(args, "comments"))
        rc = ptp_arg_string(args, "comments", 0, 255, &comments, err, sizeof err);
    if (rc == PTP_OK && s->m->neck_bushing < 0) {
        snprintf(err, sizeof err, "session %u's scene has no neck to assess", s->id);
        rc = PTP_ERR_CONFLICT;
    }
    if (rc != PTP_OK) {
        *result = rc;
        return ptp_reply_error(id, rc, err);
    }
    const char *neck = s->m->bushing_name[s->m->neck_bushing];
    char key[96];
    /* the thesis's columns: RD (head), kT and cT (axial rotation), kB and cB (bending: flexion) */
    const char *head = s->m->has_labour ? s->m->body_name[s->m->head_body] : "head";
    snprintf(key, sizeof key, "%s.rotational_damping_nms_per_deg", head);
    double rd = param(s, key);
    double v[4];
    const char *keys[4] = {"k_axial_nm_per_deg", "c_axial_nms_per_deg", "k_flexion_nm_per_deg", "c_flexion_nms_per_deg"};
    for (int i = 0; i < 4; i++) {
        snprintf(key, sizeof key, "%s.%s", neck, keys[i]);
        v[i] = param(s, key);
    }
    double rom[3] = {s->rom[0] / PT_DEG, s->rom[1] / PT_DEG, s->rom[2] / PT_DEG};
    char path[1100];
    snprintf(path, sizeof path, "%s/assessment-%u.csv", pd.cfg.record_dir, s->id);
    mkdir(pd.cfg.record_dir, 0755);
    struct stat st;
    int fresh = stat(path, &st) != 0;
    FILE *f = fopen(path, "a");
    if (!f) {
        snprintf(err, sizeof err, "cannot write %s: %s", path, strerror(errno));
        *result = PTP_ERR_INTERNAL;
        return ptp_reply_error(id, *result, err);
    }
    if (fresh)
        fprintf(f, "position,rotational_damping_nms_per_deg,torsion_stiffness_nm_per_deg,torsion_damping_nms_per_deg,"
                   "side_rotation_rom_deg,bending_stiffness_nm_per_deg,bending_damping_nms_per_deg,flexion_rom_deg,"
                   "extension_rom_deg,comments\n");
    csv_text(f, position);
    fprintf(f, ",%.6g,%.6g,%.6g,%.3f,%.6g,%.6g,%.3f,%.3f,", rd, v[0], v[1], rom[0], v[2], v[3], rom[1], rom[2]);
    csv_text(f, comments);
    fputc('\n', f);
    if (fclose(f) != 0) {
        snprintf(err, sizeof err, "writing %s failed", path);
        *result = PTP_ERR_INTERNAL;
        return ptp_reply_error(id, *result, err);
    }
    pd_assessment_clear(s);
    return ptp_reply_ok(id, json_pack("{s:s,s:s,s:f,s:f,s:f,s:f,s:f,s:f,s:f,s:f}", "file", path, "position", position,
                                      "rotational_damping_nms_per_deg", rd, "torsion_stiffness_nm_per_deg", v[0],
                                      "torsion_damping_nms_per_deg", v[1], "side_rotation_rom_deg", rom[0],
                                      "bending_stiffness_nm_per_deg", v[2], "bending_damping_nms_per_deg", v[3],
                                      "flexion_rom_deg", rom[1], "extension_rom_deg", rom[2]));
}
