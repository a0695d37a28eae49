/* set_view: the instructor's camera, checked, kept per session and pushed to its subscribers. */
#include "view.h"
#include "daemon.h"
#include "record.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define VIEW_BOUND 1000.0   /* m for the points; components of up share the bound */
#define VIEW_MIN_LEN 1e-6   /* shortest up vector and camera-to-target distance */
#define FOV_MIN_DEG 1.0
#define FOV_MAX_DEG 179.0

static double dist(const double a[3], const double b[3])
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

ptp_err pd_view_set(pd_session *s, json_t *args, json_t **result, char *err, size_t errsz)
{
    static const char *const allowed[] = {"session", "position_m", "target_m", "up", "fov_deg", NULL};
    static const double origin[3] = {0, 0, 0};
    double pos[3], target[3], up[3], fov = 0;
    ptp_err rc = ptp_args_only(args, allowed, err, errsz);
    if (rc == PTP_OK) rc = ptp_arg_vec3(args, "position_m", 1, VIEW_BOUND, pos, err, errsz);
    if (rc == PTP_OK) rc = ptp_arg_vec3(args, "target_m", 1, VIEW_BOUND, target, err, errsz);
    if (rc == PTP_OK) rc = ptp_arg_vec3(args, "up", 1, VIEW_BOUND, up, err, errsz);
    if (rc == PTP_OK) rc = ptp_arg_number(args, "fov_deg", 1, -INFINITY, INFINITY, &fov, err, errsz);
    if (rc != PTP_OK) return rc;
    if (!(fov > FOV_MIN_DEG && fov < FOV_MAX_DEG)) {
        snprintf(err, errsz, "argument \"fov_deg\" = %g is outside (%g, %g)", fov, FOV_MIN_DEG, FOV_MAX_DEG);
        return PTP_ERR_OUT_OF_RANGE;
    }
    if (!(dist(up, origin) >= VIEW_MIN_LEN)) {
        snprintf(err, errsz, "argument \"up\" = [%g, %g, %g] must not be zero: it is the camera's up direction",
                 up[0], up[1], up[2]);
        return PTP_ERR_OUT_OF_RANGE;
    }
    if (!(dist(pos, target) >= VIEW_MIN_LEN)) {
        snprintf(err, errsz, "arguments \"position_m\" and \"target_m\" are the same point: the camera needs a "
                 "direction to look in");
        return PTP_ERR_OUT_OF_RANGE;
    }
    json_t *data = json_pack("{s:[fff],s:[fff],s:[fff],s:f}", "position_m", pos[0], pos[1], pos[2], "target_m",
                             target[0], target[1], target[2], "up", up[0], up[1], up[2], "fov_deg", fov);
    char *ev = data ? ptp_event("view", s->id, s->net_time, json_incref(data)) : NULL;
    pd_msg *m = ev ? pd_msg_new(0, ev, strlen(ev)) : NULL;
    if (!m) {
        free(ev);
        json_decref(data);
        snprintf(err, errsz, "out of memory");
        return PTP_ERR_INTERNAL;
    }
    free(s->view);
    s->view = ev;
    /* queued like the sim thread's events, so the fan-out and the recording treat it the same */
    m->record_kind = PD_REC_PUSH;
    pthread_mutex_lock(&s->lock);
    pd_msgq_push(&s->out, m);
    pthread_mutex_unlock(&s->lock);
    lws_cancel_service(pd.ctx);
    *result = data;
    return PTP_OK;
}
