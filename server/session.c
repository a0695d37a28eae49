/* Session lifetime and the command queue into the sim thread. */
#include "session.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

pd_session *pd_session_new(unsigned id, const char *scenario, const char *scenario_path)
{
    pd_session *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    s->id = id;
    snprintf(s->scenario, sizeof s->scenario, "%s", scenario);
    snprintf(s->scenario_path, sizeof s->scenario_path, "%s", scenario_path);
    pthread_mutex_init(&s->lock, NULL);
    pthread_condattr_t ca;
    pthread_condattr_init(&ca);
    pthread_condattr_setclock(&ca, CLOCK_MONOTONIC); /* the sim loop's deadlines are monotonic */
    pthread_cond_init(&s->wake, &ca);
    pthread_condattr_destroy(&ca);
    s->state = PD_LOADING;
    s->time_scale = 1.0;
    return s;
}

int pd_session_start(pd_session *s)
{
    void *(*fn)(void *) = s->replay_path[0] ? pd_session_replay_main : pd_session_sim_main;
    if (pthread_create(&s->thread, NULL, fn, s) != 0) return -1;
    s->thread_started = 1;
    return 0;
}

void pd_session_stop(pd_session *s)
{
    pthread_mutex_lock(&s->lock);
    s->stop = 1;
    pthread_cond_signal(&s->wake);
    pthread_mutex_unlock(&s->lock);
    if (s->thread_started) pthread_join(s->thread, NULL);
    s->thread_started = 0;
}

void pd_session_free(pd_session *s)
{
    if (!s) return;
    for (pd_cmd *c = s->cmd_head, *n; c; c = n) {
        n = c->next;
        ptp_request_free(&c->req);
        free(c);
    }
    pd_msgq_clear(&s->out);
    for (int i = 0; i < PD_NMASK; i++) pd_frame_unref(s->latest[i]);
    for (int i = 0; i < PD_MAX_SNAPSHOTS; i++) free(s->snap[i]);
    if (s->slot_has_packed) ptp_packed_free(&s->slot_packed);
    free(s->slot_pose);
    free(s->net_pose);
    free(s->net_scene);
    free(s->view);
    free(s->replay_view);
    json_decref(s->load_id);
    free(s->scene);
    for (int i = 0; i < PD_MAX_DOCS; i++) free(s->mesh[i]);
    for (int i = 0; i < PD_MAX_DOCS; i++) free(s->net_mesh[i]);
    pd_tissue_frame_free(&s->slot_tissue);
    pd_tissue_frame_free(&s->net_tissue);
    pd_tissue_stream_free(&s->tissue);
    free(s->resume_ckpt);
    pt_data_free(s->d);
    pt_model_free(s->m);
    pt_spec_free(s->spec);
    pthread_mutex_destroy(&s->lock);
    pthread_cond_destroy(&s->wake);
    free(s);
}

ptp_err pd_session_post(pd_session *s, pd_cmd *cmd)
{
    pthread_mutex_lock(&s->lock);
    if (s->ncmd >= PD_MAX_QUEUED_CMDS) {
        pthread_mutex_unlock(&s->lock);
        return PTP_ERR_LIMIT;
    }
    cmd->next = NULL;
    if (s->cmd_tail) s->cmd_tail->next = cmd;
    else s->cmd_head = cmd;
    s->cmd_tail = cmd;
    s->ncmd++;
    pthread_cond_signal(&s->wake);
    pthread_mutex_unlock(&s->lock);
    return PTP_OK;
}
