#include "haptic.h"

#include <stdatomic.h>
#include <stdio.h>
#include <string.h>

#include "bridge/clock.h"
#include "bridge/coupling.h"
#include "bridge/link_server.h"
#include "daemon.h"
#include "partus/proto_cmd.h"

/* A pause longer than this between steps means the session was stopped and started again. */
#define RESTART_GAP_S 0.2
/* Steps between looks at the link's device list (it takes the link's lock). */
#define INFO_EVERY 256

static struct {
    ptb_link_server *link;
    atomic_uint owner;  /* the session driving the devices */
    /* ---- the owner's sim thread only ---- */
    const pt_model *model; /* body index resolved for this model */
    int body;
    uint32_t link_session;
    int ndev;
    ptb_workspace ws[PTB_MAX_DEVICES];
    ptb_coupling cp[PTB_MAX_DEVICES];
    double last_step, last_model[PTB_MAX_DEVICES];
    unsigned steps;
} H;

static const char *bridge_token(void)
{
    for (int i = 0; i < pd.cfg.ntokens; i++)
        if (pd.cfg.tokens[i].role == PTP_ROLE_BRIDGE) return pd.cfg.tokens[i].token;
    return NULL;
}

int pd_haptic_start(char *err, size_t errsz)
{
    const pd_haptic_config *h = &pd.cfg.haptic;
    if (!h->socket[0]) return 0;
    const char *token = bridge_token();
    if (!token) {
        snprintf(err, errsz, "config: \"haptic.socket\" is set but no token has the bridge role");
        return -1;
    }
    ptb_link_server_def def = ptb_link_server_default_def();
    def.socket_path = h->socket;
    def.token = token;
    def.model_rate_hz = (uint32_t)h->model_rate_hz;
    H.link = ptb_link_server_open(&def, err, errsz);
    atomic_init(&H.owner, h->session);
    return H.link ? 0 : -1;
}

void pd_haptic_stop(void)
{
    ptb_link_server_close(H.link);
    H.link = NULL;
}

/* Grasp point of device dev and its velocity, world frame. */
static void grasp_point(const pt_model *m, const pt_data *d, int dev, double p[3], double v[3])
{
    int b = H.body;
    pt_quat q = ptu_q_load(d->body_quat + 4 * b);
    pt_vec3 local = ptu_v3_sub(ptu_v3_load(pd.cfg.haptic.grasp_m[dev]), ptu_v3_load(m->body_com + 3 * b));
    pt_vec3 r = ptu_q_rotate(q, local);
    ptu_v3_store(p, ptu_v3_add(ptu_v3_load(d->body_pos + 3 * b), r));
    ptu_v3_store(v, ptu_v3_add(ptu_v3_load(d->body_vel + 3 * b), ptu_v3_cross(ptu_v3_load(d->body_angvel + 3 * b), r)));
}

/* Workspace and coupling of each device of a newly connected bridge. */
static void setup_devices(const pt_model *m, const pt_data *d, const ptb_link_server_info *info)
{
    const pd_haptic_config *h = &pd.cfg.haptic;
    H.ndev = 0;
    for (int dev = 0; dev < info->ndevices; dev++) {
        double lo[3], hi[3], p[3], v[3];
        grasp_point(m, d, dev, p, v);
        for (int i = 0; i < 3; i++) {
            double half = 0.5 * (info->caps[dev].workspace_max_m[i] - info->caps[dev].workspace_min_m[i]);
            lo[i] = h->have_scene_box ? h->scene_box_m[i] : p[i] - half;
            hi[i] = h->have_scene_box ? h->scene_box_m[3 + i] : p[i] + half;
        }
        char err[128];
        if (ptb_workspace_fit(&H.ws[dev], &info->caps[dev], lo, hi, ptu_m3_identity(), err, sizeof err) < 0) {
            fprintf(stderr, "partusd: haptic device %d: %s\n", dev, err);
            return;
        }
        H.cp[dev] = ptb_coupling_for_device(&H.ws[dev], &info->caps[dev]);
        if (h->coupling_k_n_per_m > 0) H.cp[dev].k_n_per_m = h->coupling_k_n_per_m;
        if (h->coupling_b_ns_per_m >= 0) H.cp[dev].b_ns_per_m = h->coupling_b_ns_per_m;
    }
    H.ndev = info->ndevices;
}

void pd_haptic_step(pd_session *s)
{
    if (!H.link) return;
    unsigned owner = 0;
    /* Session 0 in the configuration: the first session that steps takes the devices. */
    if (!atomic_compare_exchange_strong(&H.owner, &owner, s->id) && owner != s->id) return;
    const pt_model *m = s->m;
    pt_data *d = s->d;
    if (m != H.model) {
        H.model = m;
        H.body = -1;
        for (int i = 0; i < m->nbody; i++)
            if (strcmp(m->body_name[i], pd.cfg.haptic.body) == 0) H.body = i;
        if (H.body < 0) fprintf(stderr, "partusd: haptic: no body \"%s\" in %s\n", pd.cfg.haptic.body, m->name);
        H.link_session = 0;
    }
    if (H.body < 0) return;
    if (H.steps++ % INFO_EVERY == 0) {
        ptb_link_server_info info;
        ptb_link_server_get_info(H.link, &info);
        if (!info.connected) H.link_session = 0, H.ndev = 0;
        else if (info.session != H.link_session) {
            H.link_session = info.session;
            setup_devices(m, d, &info);
        }
    }
    double now = ptb_now_s();
    if (H.ndev > 0 && now - H.last_step > RESTART_GAP_S) ptb_link_server_arm(H.link);
    H.last_step = now;
    for (int dev = 0; dev < H.ndev; dev++) {
        double p[3], v[3];
        grasp_point(m, d, dev, p, v);
        ptb_state st;
        uint32_t have = ptb_link_server_state(H.link, dev, &st);
        if (have && !st.latch) {
            /* The head gets the reaction to the coupling force as the servo rendered it (with the
             * device's clamp, passivity controller and watchdog), so it feels what the hand feels. */
            double f_dev[3] = {-st.force_n[0], -st.force_n[1], -st.force_n[2]}, f[3];
            ptb_workspace_force_to_scene(&H.ws[dev], f_dev, f);
            /* For this one step; a full queue (scripted loads) drops it, the next step retries. */
            pt_apply_force(m, d, H.body, p, f, m->dt);
        }
        if (now - H.last_model[dev] < 1.0 / pd.cfg.haptic.model_rate_hz - 1e-4) continue;
        H.last_model[dev] = now;
        ptb_model model;
        ptb_coupling_model(&H.cp[dev], &H.ws[dev], p, v, &model);
        model.t_ns = 0;
        model.state_t_ns = have ? st.t_ns : 0;
        ptb_link_server_publish(H.link, dev, &model);
    }
}
