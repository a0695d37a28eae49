/* The sim thread: loads the scenario, then steps in real time (times the session's time scale),
 * applies commands between steps, publishes the latest state at the frame rate, writes
 * checkpoints, and measures its achieved real-time factor. It never waits on the network. */
#include "daemon.h"
#include "assessment.h"
#include "haptic.h"
#include "stats.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define SLICE_S 0.005      /* longest run of steps between looks at the command queue */
#define MAX_LAG_S 0.1      /* wall seconds behind schedule before the schedule is re-based */
#define RTF_WINDOW_S 0.5

static void push_out(pd_session *s, pd_msg *m)
{
    if (!m) return;
    pthread_mutex_lock(&s->lock);
    pd_msgq_push(&s->out, m);
    pthread_mutex_unlock(&s->lock);
}

static void push_event(pd_session *s, const char *name, json_t *data)
{
    pd_msg *m = pd_msg_take(0, ptp_event(name, s->id, s->d ? s->d->time : 0, data));
    if (m) m->record_kind = 2;
    push_out(s, m);
}

#define STRETCH_EVERY_S 0.25 /* wall seconds between refreshes of the O(elements) stretch metric */

/* Copies the current state into the frame slot (latest wins) and wakes the network thread.
 * `fresh`: the state changed by a command, so the slow metrics are refreshed too. */
static void publish(pd_session *s, int fresh)
{
    const pt_model *m = s->m;
    const pt_data *d = s->d;
    double now = pd_now();
    if (fresh || now - s->stretch_wall >= STRETCH_EVERY_S) {
        s->stretch = pd_tissue_stretch(m, d);
        s->stretch_wall = now;
    }
    float metric[PD_NMETRIC];
    pd_metric_values(m, d, s->stretch, metric);
    pd_contact_frame contact;
    pd_contact_frame_fill(&contact, m, d);
    pthread_mutex_lock(&s->lock);
    for (int i = 0; i < m->nbody; i++) {
        float *p = s->slot_pose + 7 * i;
        for (int k = 0; k < 3; k++) p[k] = (float)d->body_pos[3 * i + k];
        for (int k = 0; k < 4; k++) p[3 + k] = (float)d->body_quat[4 * i + k];
    }
    s->slot_nbody = m->nbody;
    memcpy(s->slot_metric, metric, sizeof metric);
    s->slot_contact = contact;
    pd_tissue_frame_fill(&s->slot_tissue, m, d);
    s->slot_time = d->time;
    s->slot_seq++;
    pthread_mutex_unlock(&s->lock);
    lws_cancel_service(pd.ctx);
}

static int load(pd_session *s)
{
    char err[2048] = "";
    pt_spec *spec = pt_spec_load(s->scenario_path, err, sizeof err);
    pt_model *m = spec ? pt_compile(spec, err, sizeof err) : NULL;
    pt_data *d = m ? pt_data_create(m) : NULL;
    pd_model_out out = {0};
    int ok = d && pd_model_out_build(&out, s, s->scenario, m) == 0;
    if (m && !ok) snprintf(err, sizeof err, "out of memory");
    if (ok && s->resume_ckpt) {
        int rc = pt_checkpoint_decode(m, d, s->resume_ckpt, s->resume_ckpt_len);
        if (rc < 0) {
            snprintf(err, sizeof err, "checkpoint of session %u does not restore into %s: %s", s->id,
                     s->scenario, pt_strerror(rc));
            ok = 0;
        }
    }
    pthread_mutex_lock(&s->lock);
    if (!ok) {
        s->state = PD_FAILED;
        snprintf(s->error, sizeof s->error, "%s", err);
    } else {
        s->spec = spec;
        s->m = m;
        s->d = d;
        pd_model_out_install(s, &out);
        s->state = PD_READY;
        s->running = s->resume_running;
        s->sim_time = d->time;
    }
    pthread_mutex_unlock(&s->lock);
    if (!ok) {
        pd_model_out_free(&out);
        pt_data_free(d);
        pt_model_free(m);
        pt_spec_free(spec);
        lws_cancel_service(pd.ctx);
        return -1;
    }
    return 0;
}

static void wait_until(pd_session *s, double deadline)
{
    struct timespec ts;
    double whole = floor(deadline);
    ts.tv_sec = (time_t)whole;
    ts.tv_nsec = (long)((deadline - whole) * 1e9);
    pthread_mutex_lock(&s->lock);
    if (!s->stop && !s->cmd_head) pthread_cond_timedwait(&s->wake, &s->lock, &ts);
    pthread_mutex_unlock(&s->lock);
}

void *pd_session_sim_main(void *arg)
{
    pd_session *s = arg;
    if (load(s) < 0) {
        /* a session that failed to load waits to be removed; the error is in s->error */
        pthread_mutex_lock(&s->lock);
        while (!s->stop) pthread_cond_wait(&s->wake, &s->lock);
        pthread_mutex_unlock(&s->lock);
        return NULL;
    }
    const double frame_dt = 1.0 / pd.cfg.frame_rate_hz;
    double t = pd_now();
    double wall0 = t, sim0 = s->d->time;
    double next_pub = t, next_ckpt = t + pd.cfg.checkpoint_s;
    double rtf_wall = t, rtf_sim = s->d->time, step_wall = 0;
    int64_t rtf_steps = s->d->nstep, warnings = s->d->warnings;
    int running = s->running;
    double time_scale = s->time_scale;
    int dirty = 1; /* publish at once, whatever the run state */
    int reported[PT_NEVENT]; /* cardinal movements already announced */
    for (int i = 0; i < PT_NEVENT; i++) reported[i] = pt_event_time(s->m, s->d, i) >= 0;
    for (;;) {
        pthread_mutex_lock(&s->lock);
        int stop = s->stop;
        pd_cmd *cmds = s->cmd_head;
        s->cmd_head = s->cmd_tail = NULL;
        s->ncmd = 0;
        pthread_mutex_unlock(&s->lock);
        if (stop) {
            for (pd_cmd *c = cmds, *n; c; c = n) {
                n = c->next;
                ptp_request_free(&c->req);
                free(c);
            }
            break;
        }
        if (cmds) {
            for (pd_cmd *c = cmds, *n; c; c = n) {
                n = c->next;
                ptp_err result;
                pd_msg *reply = pd_msg_take(c->conn, pd_session_exec(s, c, &result));
                atomic_fetch_add(&pd_stat.commands[result], 1);
                if (reply) reply->record_kind = 4;
                push_out(s, reply);
                ptp_request_free(&c->req);
                free(c);
            }
            pthread_mutex_lock(&s->lock);
            running = s->running;
            time_scale = s->time_scale;
            pthread_mutex_unlock(&s->lock);
            /* a command may have changed the state or the schedule: restart the clock from here */
            wall0 = pd_now();
            sim0 = s->d->time;
            dirty = 1;
            /* after reset, restore or a new model, announce what happens from this state on */
            for (int i = 0; i < PT_NEVENT; i++) reported[i] = pt_event_time(s->m, s->d, i) >= 0;
            lws_cancel_service(pd.ctx);
        }
        t = pd_now();
        if (running) {
            double target = sim0 + (t - wall0) * time_scale, slice_end = t + SLICE_S;
            const double dt = s->m->dt;
            double ts0 = t;
            int n = 0;
            while (s->d->time + 0.5 * dt < target) {
                pd_haptic_step(s);
                pt_step(s->m, s->d);
                pd_assessment_track(s);
                if ((++n & 15) == 0 && pd_now() > slice_end) break;
            }
            t = pd_now();
            step_wall += t - ts0;
            if (target - s->d->time > MAX_LAG_S * time_scale) {
                wall0 = t;
                sim0 = s->d->time;
            }
        }
        for (int i = 0; i < PT_NEVENT; i++)
            if (!reported[i] && pt_event_time(s->m, s->d, i) >= 0) {
                reported[i] = 1;
                push_event(s, "cardinal", pd_event_json(s->m, s->d, i));
                lws_cancel_service(pd.ctx);
            }
        if (s->d->warnings != warnings) {
            push_event(s, "warning", json_pack("{s:I,s:s}", "count", (json_int_t)s->d->warnings, "message",
                                               "numerical trouble: a step was rolled back"));
            warnings = s->d->warnings;
            lws_cancel_service(pd.ctx);
        }
        if ((running && t >= next_pub) || dirty) {
            publish(s, dirty);
            next_pub = t - next_pub > frame_dt ? t + frame_dt : next_pub + frame_dt;
            dirty = 0;
        }
        if (pd.cfg.checkpoint_s > 0 && pd.cfg.state_dir[0] && t >= next_ckpt) {
            char err[512];
            if (pd_checkpoint_write(s, pd.cfg.state_dir, err, sizeof err) < 0) fprintf(stderr, "partusd: %s\n", err);
            next_ckpt = t + pd.cfg.checkpoint_s;
        }
        if (t - rtf_wall >= RTF_WINDOW_S) {
            int64_t steps = s->d->nstep - rtf_steps;
            pthread_mutex_lock(&s->lock);
            s->rtf = (s->d->time - rtf_sim) / (t - rtf_wall);
            if (steps > 0) s->step_time_s = step_wall / (double)steps;
            pthread_mutex_unlock(&s->lock);
            rtf_wall = t;
            rtf_sim = s->d->time;
            rtf_steps = s->d->nstep;
            step_wall = 0;
        }
        pthread_mutex_lock(&s->lock);
        s->sim_time = s->d->time;
        s->nstep = s->d->nstep;
        s->warnings = s->d->warnings;
        pthread_mutex_unlock(&s->lock);
        double deadline = t + 0.5; /* paused: only commands or stop wake it */
        if (running) {
            double due = wall0 + (s->d->time + s->m->dt - sim0) / time_scale;
            deadline = due < next_pub ? due : next_pub;
        }
        if (pd.cfg.checkpoint_s > 0 && pd.cfg.state_dir[0] && next_ckpt < deadline) deadline = next_ckpt;
        if (deadline > pd_now()) wait_until(s, deadline);
    }
    if (pd.cfg.state_dir[0]) {
        char err[512];
        if (pd_checkpoint_write(s, pd.cfg.state_dir, err, sizeof err) < 0) fprintf(stderr, "partusd: %s\n", err);
    }
    return NULL;
}
