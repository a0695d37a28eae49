/* Session commands, executed on the sim thread between steps. Every argument is validated
 * before anything changes; an error reply leaves the simulation as it was. */
#include "daemon.h"
#include "assessment.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ERR(code, ...) do { snprintf(err, sizeof err, __VA_ARGS__); *result = (code); return ptp_reply_error(id, code, err); } while (0)
#define TRY(expr) do { ptp_err rc_ = (expr); if (rc_ != PTP_OK) { *result = rc_; return ptp_reply_error(id, rc_, err); } } while (0)

#define TIME_SCALE_MIN 0.01
#define TIME_SCALE_MAX 10000.0
#define MAX_STEPS 100000
#define FORCE_BOUND_N 10000.0
#define POINT_BOUND_M 10.0
#define FORCE_DURATION_MAX_S 60.0

static json_t *vec(const double *v, int n)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++) json_array_append_new(a, json_real(v[i]));
    return a;
}

static json_t *hash_json(const pd_session *s)
{
    char h[32];
    snprintf(h, sizeof h, "%016llx", (unsigned long long)pt_state_hash(s->m, s->d));
    return json_string(h);
}

static json_t *state_json(pd_session *s)
{
    const pt_model *m = s->m;
    const pt_data *d = s->d;
    json_t *bodies = json_array();
    for (int i = 0; i < m->nbody; i++)
        json_array_append_new(bodies, json_pack("{s:s,s:o,s:o,s:o,s:o}", "name", m->body_name[i], "pos_m",
                                                vec(d->body_pos + 3 * i, 3), "quat_xyzw", vec(d->body_quat + 4 * i, 4),
                                                "vel_m_s", vec(d->body_vel + 3 * i, 3), "angvel_rad_s",
                                                vec(d->body_angvel + 3 * i, 3)));
    pthread_mutex_lock(&s->lock);
    json_t *o = json_pack("{s:I,s:s,s:f,s:I,s:b,s:f,s:f,s:f,s:I,s:o,s:o,s:o}", "session", (json_int_t)s->id,
                          "scenario", s->scenario, "time_s", d->time, "nstep", (json_int_t)d->nstep, "running",
                          s->running, "time_scale", s->time_scale, "rtf", s->rtf, "step_time_s", s->step_time_s,
                          "warnings", (json_int_t)d->warnings, "state_hash", hash_json(s), "bodies", bodies,
                          "events", pd_events_json(m, d));
    pthread_mutex_unlock(&s->lock);
    return o;
}

static json_t *metrics_json(pd_session *s)
{
    float v[PD_NMETRIC];
    pd_metric_values(s->m, s->d, pd_tissue_stretch(s->m, s->d), v);
    json_t *o = json_object();
    json_object_set_new(o, "time_s", json_real(s->d->time));
    for (int i = 0; i < PD_NMETRIC; i++)
        if (strcmp(pd_metric_names[i], "sim_time_s") != 0) json_object_set_new(o, pd_metric_names[i], json_real(v[i]));
    json_object_set_new(o, "events", pd_events_json(s->m, s->d));
    pthread_mutex_lock(&s->lock);
    json_object_set_new(o, "rtf", json_real(s->rtf));
    json_object_set_new(o, "step_time_s", json_real(s->step_time_s));
    pthread_mutex_unlock(&s->lock);
    return o;
}

static json_t *params_json(pd_session *s)
{
    json_t *a = json_array();
    pthread_mutex_lock(&s->lock);
    json_array_append_new(a, json_pack("{s:s,s:s,s:f,s:f,s:f,s:s}", "path", "time_scale", "unit", "1", "min",
                                       TIME_SCALE_MIN, "max", TIME_SCALE_MAX, "value", s->time_scale, "doc",
                                       "simulated seconds per wall-clock second"));
    pthread_mutex_unlock(&s->lock);
    for (int i = 0; i < pt_param_count(s->m); i++) {
        const pt_param_info *p = pt_param_info_at(s->m, i);
        json_array_append_new(a, json_pack("{s:s,s:s,s:f,s:f,s:f,s:s}", "path", p->path, "unit", p->unit, "min",
                                           p->min, "max", p->max, "value", pt_param_get(s->m, s->d, i), "doc",
                                           p->doc));
    }
    return json_pack("{s:o}", "params", a);
}

static void set_running(pd_session *s, int running)
{
    pthread_mutex_lock(&s->lock);
    s->running = running;
    pthread_mutex_unlock(&s->lock);
}

static int is_running(pd_session *s)
{
    pthread_mutex_lock(&s->lock);
    int r = s->running;
    pthread_mutex_unlock(&s->lock);
    return r;
}

static void state_event(pd_session *s, const char *what)
{
    pd_msg *m = pd_msg_take(0, ptp_event("state", s->id, s->d->time,
                                         json_pack("{s:s,s:b}", "change", what, "running", is_running(s))));
    if (!m) return;
    m->record_kind = 2;
    pthread_mutex_lock(&s->lock);
    pd_msgq_push(&s->out, m);
    pthread_mutex_unlock(&s->lock);
}

/* Compiles another scenario into this session; the old model keeps running unless it compiled. */
static char *swap_model(pd_session *s, pd_cmd *c, ptp_err *result)
{
    json_t *id = c->req.id;
    char err[2048];
    pt_spec *spec = pt_spec_load(c->path, err, sizeof err);
    pt_model *m = spec ? pt_compile(spec, err, sizeof err) : NULL;
    pt_data *d = m ? pt_data_create(m) : NULL;
    pd_model_out out;
    if (!d || pd_model_out_build(&out, s, c->scenario, m) < 0) {
        if (m) snprintf(err, sizeof err, "out of memory");
        pt_data_free(d);
        pt_model_free(m);
        pt_spec_free(spec);
        *result = PTP_ERR_ENGINE;
        return ptp_reply_error(id, PTP_ERR_ENGINE, err);
    }
    pthread_mutex_lock(&s->lock);
    pt_data_free(s->d);
    pt_model_free(s->m);
    pt_spec_free(s->spec);
    s->spec = spec;
    s->m = m;
    s->d = d;
    pd_model_out_install(s, &out);
    s->running = 0;
    snprintf(s->scenario, sizeof s->scenario, "%s", c->scenario);
    snprintf(s->scenario_path, sizeof s->scenario_path, "%s", c->path);
    pthread_mutex_unlock(&s->lock);
    for (int i = 0; i < PD_MAX_SNAPSHOTS; i++) {
        free(s->snap[i]);
        s->snap[i] = NULL;
    }
    return ptp_reply_ok(id, json_pack("{s:I,s:s,s:b}", "session", (json_int_t)s->id, "scenario", c->scenario,
                                      "running", 0));
}

char *pd_session_exec(pd_session *s, pd_cmd *c, ptp_err *result)
{
    *result = PTP_OK;
    json_t *id = c->req.id, *args = c->req.args;
    const char *op = c->req.op;
    char err[1024];
    static const char *const only_session[] = {"session", NULL};
    if (strcmp(op, "get_state") == 0) {
        TRY(ptp_args_only(args, only_session, err, sizeof err));
        return ptp_reply_ok(id, state_json(s));
    }
    if (strcmp(op, "get_metrics") == 0) {
        TRY(ptp_args_only(args, only_session, err, sizeof err));
        return ptp_reply_ok(id, metrics_json(s));
    }
    if (strcmp(op, "get_params") == 0) {
        TRY(ptp_args_only(args, only_session, err, sizeof err));
        return ptp_reply_ok(id, params_json(s));
    }
    if (strcmp(op, "start") == 0 || strcmp(op, "resume") == 0) {
        TRY(ptp_args_only(args, only_session, err, sizeof err));
        if (is_running(s)) ERR(PTP_ERR_CONFLICT, "session %u is already running", s->id);
        set_running(s, 1);
        state_event(s, op);
        return ptp_reply_ok(id, json_pack("{s:b,s:f}", "running", 1, "time_s", s->d->time));
    }
    if (strcmp(op, "pause") == 0) {
        TRY(ptp_args_only(args, only_session, err, sizeof err));
        if (!is_running(s)) ERR(PTP_ERR_CONFLICT, "session %u is already paused", s->id);
        set_running(s, 0);
        state_event(s, op);
        return ptp_reply_ok(id, json_pack("{s:b,s:f}", "running", 0, "time_s", s->d->time));
    }
    if (strcmp(op, "step") == 0) {
        static const char *const allowed[] = {"session", "n", NULL};
        long long n = 1;
        TRY(ptp_args_only(args, allowed, err, sizeof err));
        TRY(ptp_arg_int(args, "n", 0, 1, MAX_STEPS, &n, err, sizeof err));
        if (is_running(s)) ERR(PTP_ERR_CONFLICT, "step needs a paused session; pause session %u first", s->id);
        for (long long i = 0; i < n; i++) {
            pt_step(s->m, s->d);
            pd_assessment_track(s);
        }
        return ptp_reply_ok(id, json_pack("{s:I,s:f,s:I}", "steps", (json_int_t)n, "time_s", s->d->time,
                                          "nstep", (json_int_t)s->d->nstep));
    }
    if (strcmp(op, "reset") == 0) {
        TRY(ptp_args_only(args, only_session, err, sizeof err));
        pt_reset(s->m, s->d);
        pd_assessment_clear(s);
        state_event(s, op);
        return ptp_reply_ok(id, json_pack("{s:f,s:o}", "time_s", s->d->time, "state_hash", hash_json(s)));
    }
    if (strcmp(op, "assessment_record") == 0) return pd_assessment_record(s, id, args, result);
    if (strcmp(op, "set_param") == 0) {
        static const char *const allowed[] = {"session", "path", "value", NULL};
        const char *path = NULL;
        double value = 0;
        TRY(ptp_args_only(args, allowed, err, sizeof err));
        TRY(ptp_arg_string(args, "path", 1, 63, &path, err, sizeof err));
        if (strcmp(path, "time_scale") == 0) {
            TRY(ptp_arg_number(args, "value", 1, TIME_SCALE_MIN, TIME_SCALE_MAX, &value, err, sizeof err));
            pthread_mutex_lock(&s->lock);
            s->time_scale = value;
            pthread_mutex_unlock(&s->lock);
        } else {
            TRY(ptp_arg_number(args, "value", 1, -1e300, 1e300, &value, err, sizeof err));
            int rc = pt_param_set(s->m, s->d, path, value, err, sizeof err);
            if (rc < 0) {
                *result = rc == PT_ENOENT ? PTP_ERR_NOT_FOUND : PTP_ERR_OUT_OF_RANGE;
                return ptp_reply_error(id, *result, err);
            }
        }
        return ptp_reply_ok(id, json_pack("{s:s,s:f}", "path", path, "value", value));
    }
    if (strcmp(op, "apply_force") == 0) {
        static const char *const allowed[] = {"session", "body", "point", "force", "duration", NULL};
        double point[3], force[3], duration = 0;
        TRY(ptp_args_only(args, allowed, err, sizeof err));
        json_t *b = json_object_get(args, "body");
        int body = -1;
        if (json_is_string(b)) body = pt_body_index(s->m, json_string_value(b));
        else if (json_is_integer(b) && json_integer_value(b) >= 0 && json_integer_value(b) < s->m->nbody)
            body = (int)json_integer_value(b);
        else ERR(PTP_ERR_BAD_ARGS, "argument \"body\" must be a body name or index");
        if (body < 0) ERR(PTP_ERR_NOT_FOUND, "no body \"%.64s\" in %s", json_string_value(b), s->scenario);
        TRY(ptp_arg_vec3(args, "point", 1, POINT_BOUND_M, point, err, sizeof err));
        TRY(ptp_arg_vec3(args, "force", 1, FORCE_BOUND_N, force, err, sizeof err));
        TRY(ptp_arg_number(args, "duration", 1, 0, FORCE_DURATION_MAX_S, &duration, err, sizeof err));
        int rc = pt_apply_force(s->m, s->d, body, point, force, duration);
        if (rc == PT_EFULL) ERR(PTP_ERR_LIMIT, "%d forces are already queued", PT_MAX_APPLIED);
        if (rc < 0) ERR(PTP_ERR_OUT_OF_RANGE, "force refused: %s", pt_strerror(rc));
        return ptp_reply_ok(id, json_pack("{s:s,s:f}", "body", s->m->body_name[body], "from_s", s->d->time));
    }
    if (strcmp(op, "snapshot") == 0) {
        TRY(ptp_args_only(args, only_session, err, sizeof err));
        int k = 0;
        for (int i = 0; i < PD_MAX_SNAPSHOTS; i++)
            if (!s->snap[i] || s->snap_time[i] < s->snap_time[k]) { k = i; if (!s->snap[i]) break; }
        size_t n = pt_snapshot_size(s->m);
        void *buf = malloc(n);
        long w = buf ? pt_snapshot(s->m, s->d, buf, n) : PT_ENOMEM;
        if (w < 0) {
            free(buf);
            ERR(PTP_ERR_INTERNAL, "snapshot failed: %s", pt_strerror((int)w));
        }
        free(s->snap[k]);
        s->snap[k] = buf;
        s->snap_len[k] = (size_t)w;
        s->snap_time[k] = pd_now();
        return ptp_reply_ok(id, json_pack("{s:i,s:f,s:o}", "snapshot", k, "time_s", s->d->time, "state_hash",
                                          hash_json(s)));
    }
    if (strcmp(op, "restore") == 0) {
        static const char *const allowed[] = {"session", "snapshot", NULL};
        long long k = 0;
        TRY(ptp_args_only(args, allowed, err, sizeof err));
        TRY(ptp_arg_int(args, "snapshot", 1, 0, PD_MAX_SNAPSHOTS - 1, &k, err, sizeof err));
        if (!s->snap[k]) ERR(PTP_ERR_NOT_FOUND, "no snapshot %lld in session %u", k, s->id);
        int rc = pt_restore(s->m, s->d, s->snap[k], s->snap_len[k]);
        if (rc < 0) ERR(PTP_ERR_ENGINE, "restore refused: %s", pt_strerror(rc));
        state_event(s, op);
        return ptp_reply_ok(id, json_pack("{s:f,s:o}", "time_s", s->d->time, "state_hash", hash_json(s)));
    }
    if (strcmp(op, "load_scenario") == 0) return swap_model(s, c, result);
    ERR(PTP_ERR_INTERNAL, "op \"%s\" does not run on a session", op);
}
