/* Printing results for people (tables, "key: value") and for programs (--json, --csv). */
#include "ctl.h"

#include "partus/proto_frame.h"

#include <stdlib.h>
#include <string.h>

static void dump_line(json_t *v, FILE *f)
{
    char *s = json_dumps(v, JSON_COMPACT | JSON_ENCODE_ANY);
    fprintf(f, "%s\n", s ? s : "null");
    free(s);
}

/* A scalar plainly, anything else as compact JSON. */
static void value(json_t *v, FILE *f)
{
    if (json_is_string(v)) fputs(json_string_value(v), f);
    else if (json_is_integer(v)) fprintf(f, "%lld", (long long)json_integer_value(v));
    else if (json_is_real(v)) fprintf(f, "%.9g", json_real_value(v));
    else if (json_is_true(v)) fputs("yes", f);
    else if (json_is_false(v)) fputs("no", f);
    else {
        char *s = json_dumps(v, JSON_COMPACT | JSON_ENCODE_ANY);
        fputs(s ? s : "null", f);
        free(s);
    }
}

static void generic(json_t *o, FILE *f)
{
    const char *k;
    json_t *v;
    json_object_foreach(o, k, v) {
        fprintf(f, "%s: ", k);
        value(v, f);
        fputc('\n', f);
    }
}

static const char *numbers(json_t *a, char *buf, size_t n)
{
    size_t i, at = 0;
    json_t *v;
    buf[0] = 0;
    json_array_foreach(a, i, v) {
        int w = snprintf(buf + at, n - at, "%s%.6g", i ? " " : "", json_number_value(v));
        if (w < 0 || (size_t)w >= n - at) break;
        at += (size_t)w;
    }
    return buf;
}

static void state(json_t *r, FILE *f)
{
    fprintf(f, "session %lld  %s  %s  t = %.6g s  (%lld steps, time scale %g, real-time factor %.3g)\n",
            (long long)json_integer_value(json_object_get(r, "session")),
            json_string_value(json_object_get(r, "scenario")),
            json_is_true(json_object_get(r, "running")) ? "running" : "paused",
            json_number_value(json_object_get(r, "time_s")), (long long)json_integer_value(json_object_get(r, "nstep")),
            json_number_value(json_object_get(r, "time_scale")), json_number_value(json_object_get(r, "rtf")));
    fprintf(f, "state hash %s, %lld warnings\n", json_string_value(json_object_get(r, "state_hash")),
            (long long)json_integer_value(json_object_get(r, "warnings")));
    json_t *ev = json_object_get(r, "events");
    if (json_array_size(ev)) {
        fputs("movements:", f);
        size_t k;
        json_t *e;
        json_array_foreach(ev, k, e) {
            const char *arrest = json_string_value(json_object_get(e, "arrest"));
            fprintf(f, "%s %s at %.6g s%s%s", k ? "," : "", json_string_value(json_object_get(e, "movement")),
                    json_number_value(json_object_get(e, "time_s")), arrest ? " " : "", arrest ? arrest : "");
        }
        fputc('\n', f);
    }
    fprintf(f, "%-16s %-34s %s\n", "body", "position (m)", "orientation (x y z w)");
    size_t i;
    json_t *b;
    json_array_foreach(json_object_get(r, "bodies"), i, b) {
        char pos[160], quat[160];
        fprintf(f, "%-16s %-34s %s\n", json_string_value(json_object_get(b, "name")),
                numbers(json_object_get(b, "pos_m"), pos, sizeof pos),
                numbers(json_object_get(b, "quat_xyzw"), quat, sizeof quat));
    }
}

static void param_line(json_t *p, FILE *f)
{
    fprintf(f, "%-40s %12.6g %-10s %g to %g  %s\n", json_string_value(json_object_get(p, "path")),
            json_number_value(json_object_get(p, "value")), json_string_value(json_object_get(p, "unit")),
            json_number_value(json_object_get(p, "min")), json_number_value(json_object_get(p, "max")),
            json_string_value(json_object_get(p, "doc")));
}

/* The numeric members of o as a header and one row; others (lists of events) do not fit a row. */
static void csv(json_t *o, FILE *f)
{
    const char *k;
    json_t *v;
    int first = 1;
    json_object_foreach(o, k, v) {
        if (!json_is_number(v)) continue;
        fprintf(f, "%s%s", first ? "" : ",", k);
        first = 0;
    }
    fputc('\n', f);
    first = 1;
    json_object_foreach(o, k, v) {
        if (!json_is_number(v)) continue;
        fprintf(f, "%s%.9g", first ? "" : ",", json_number_value(v));
        first = 0;
    }
    fputc('\n', f);
}

static void table_sessions(json_t *a, FILE *f)
{
    fprintf(f, "%-8s %-28s %-8s %-8s %12s %8s %s\n", "session", "scenario", "state", "running", "time (s)", "viewers",
            "recording");
    size_t i;
    json_t *s;
    json_array_foreach(a, i, s)
        fprintf(f, "%-8lld %-28s %-8s %-8s %12.6g %8lld %s\n", (long long)json_integer_value(json_object_get(s, "session")),
                json_string_value(json_object_get(s, "scenario")), json_string_value(json_object_get(s, "state")),
                json_is_true(json_object_get(s, "running")) ? "yes" : "no",
                json_number_value(json_object_get(s, "time_s")),
                (long long)json_integer_value(json_object_get(s, "viewers")),
                json_is_true(json_object_get(s, "recording")) ? "yes" : "no");
}

void ctl_show(const ctl_cmd *c, const ctl_opts *o, json_t *r, FILE *f)
{
    size_t i;
    json_t *v;
    if (c->view == CTL_VIEW_PARAM) {
        json_array_foreach(json_object_get(r, "params"), i, v) {
            if (strcmp(json_string_value(json_object_get(v, "path")), c->param) != 0) continue;
            if (o->json) dump_line(v, f);
            else param_line(v, f);
            return;
        }
        return;
    }
    if (c->view == CTL_VIEW_METRICS && c->csv) {
        csv(r, f);
        return;
    }
    if (o->json) {
        dump_line(r, f);
        return;
    }
    switch (c->view) {
    case CTL_VIEW_STATE: state(r, f); break;
    case CTL_VIEW_PARAMS:
        json_array_foreach(json_object_get(r, "params"), i, v) param_line(v, f);
        break;
    case CTL_VIEW_SESSIONS: table_sessions(json_object_get(r, "sessions"), f); break;
    case CTL_VIEW_SCENARIOS:
        json_array_foreach(json_object_get(r, "scenarios"), i, v)
            fprintf(f, "%s\n", json_string_value(json_object_get(v, "name")));
        break;
    case CTL_VIEW_HELLO:
        fprintf(f, "%s %s, server %s, role %s\nops: ", json_string_value(json_object_get(r, "protocol")),
                "partusd", json_string_value(json_object_get(r, "server")), json_string_value(json_object_get(r, "role")));
        json_array_foreach(json_object_get(r, "ops"), i, v) fprintf(f, "%s%s", i ? " " : "", json_string_value(v));
        fputc('\n', f);
        table_sessions(json_object_get(r, "sessions"), f);
        break;
    default: generic(r, f); break;
    }
}

void ctl_show_event(const ctl_opts *o, json_t *e, FILE *f)
{
    if (o->json) {
        dump_line(e, f);
    } else {
        fprintf(f, "t=%.6g s  session %lld  %s  ", json_number_value(json_object_get(e, "t")),
                (long long)json_integer_value(json_object_get(e, "session")), json_string_value(json_object_get(e, "event")));
        value(json_object_get(e, "data"), f);
        fputc('\n', f);
    }
    fflush(f);
}

void ctl_show_frame(const ctl_cmd *c, const ctl_opts *o, const ctl_msg *m, json_t *names, long long nframe, FILE *f)
{
    ptp_frame_view fv;
    if (ptp_parse_payload(m->raw, m->raw_len, &fv) != 0) {
        fprintf(stderr, "partusctl: frame %llu: malformed payload, skipped\n", (unsigned long long)m->head.seq);
        return;
    }
    if (c->view == CTL_VIEW_WATCH_METRICS) {
        if (c->csv || !o->json) {
            if (nframe == 0) {
                for (uint32_t i = 0; i < fv.nmetric; i++) {
                    const char *n = json_string_value(json_array_get(names, i));
                    if (n) fprintf(f, "%s%s", i ? "," : "", n);
                    else fprintf(f, "%smetric_%u", i ? "," : "", i);
                }
                fputc('\n', f);
            }
            for (uint32_t i = 0; i < fv.nmetric; i++) fprintf(f, "%s%.9g", i ? "," : "", ptp_f32_at(fv.metrics, i));
            fputc('\n', f);
        } else {
            json_t *row = json_pack("{s:I,s:f}", "seq", (json_int_t)m->head.seq, "t", m->head.sim_time);
            for (uint32_t i = 0; i < fv.nmetric; i++) {
                const char *n = json_string_value(json_array_get(names, i));
                char key[32];
                snprintf(key, sizeof key, "metric_%u", i);
                json_object_set_new(row, n ? n : key, json_real(ptp_f32_at(fv.metrics, i)));
            }
            dump_line(row, f);
            json_decref(row);
        }
    } else if (o->json) {
        json_t *poses = json_array();
        for (uint32_t b = 0; b < fv.nbody; b++) {
            json_t *p = json_array();
            for (int k = 0; k < PTP_POSE_FLOATS; k++)
                json_array_append_new(p, json_real(ptp_f32_at(fv.poses, (size_t)b * PTP_POSE_FLOATS + (size_t)k)));
            json_array_append_new(poses, p);
        }
        json_t *row = json_pack("{s:I,s:I,s:f,s:b,s:o}", "session", (json_int_t)m->head.session, "seq",
                                (json_int_t)m->head.seq, "t", m->head.sim_time,
                                "keyframe", (m->head.flags & PTP_F_KEYFRAME) != 0, "poses", poses);
        dump_line(row, f);
        json_decref(row);
    } else {
        fprintf(f, "frame %llu  t=%.6g s  session %u  %u bodies  %u tissues  %u metrics  %u bytes%s\n",
                (unsigned long long)m->head.seq, m->head.sim_time, m->head.session, fv.nbody, fv.ntissue, fv.nmetric,
                m->head.total_len, m->head.flags & PTP_F_ZLIB ? " (zlib)" : "");
    }
    fflush(f);
}
