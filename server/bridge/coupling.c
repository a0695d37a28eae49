#include "coupling.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int ptb_workspace_fit(ptb_workspace *w, const ptb_caps *caps, const double scene_min[3], const double scene_max[3],
                      pt_mat3 rot, char *err, size_t errsz)
{
    pt_mat3 rtr = ptu_m3_mul(ptu_m3_transpose(rot), rot);
    for (int i = 0; i < 9; i++) {
        if (!(fabs(rtr.m[i] - (i % 4 == 0 ? 1.0 : 0.0)) < 1e-9)) {
            snprintf(err, errsz, "workspace: the device-to-scene axes are not a rotation");
            return -1;
        }
    }
    if (!(ptu_m3_det(rot) > 0)) {
        snprintf(err, errsz, "workspace: the device-to-scene axes are a reflection, not a rotation");
        return -1;
    }
    memset(w, 0, sizeof *w);
    w->rot = rot;
    for (int i = 0; i < 3; i++) {
        double lo = scene_min[i], hi = scene_max[i];
        if (!(isfinite(lo) && isfinite(hi) && hi > lo)) {
            snprintf(err, errsz, "workspace: scene box axis %d [%g, %g] m is empty", i, lo, hi);
            return -1;
        }
        w->scene_centre[i] = 0.5 * (lo + hi);
        w->dev_centre[i] = 0.5 * (caps->workspace_min_m[i] + caps->workspace_max_m[i]);
    }
    for (int i = 0; i < 3; i++) {
        /* Extent of the scene box along the scene direction device axis i is turned onto. */
        double extent = 0;
        for (int j = 0; j < 3; j++) extent += fabs(rot.m[3 * j + i]) * (scene_max[j] - scene_min[j]);
        double size = caps->workspace_max_m[i] - caps->workspace_min_m[i];
        if (!(size > 0)) {
            snprintf(err, errsz, "workspace: device box axis %d is empty", i);
            return -1;
        }
        w->scale[i] = extent / size;
    }
    return 0;
}

void ptb_workspace_vel_to_scene(const ptb_workspace *w, const double dev[3], double scene[3])
{
    pt_vec3 v = ptu_m3_mulv(w->rot, ptu_v3(w->scale[0] * dev[0], w->scale[1] * dev[1], w->scale[2] * dev[2]));
    ptu_v3_store(scene, v);
}

void ptb_workspace_to_scene(const ptb_workspace *w, const double dev[3], double scene[3])
{
    double d[3] = {dev[0] - w->dev_centre[0], dev[1] - w->dev_centre[1], dev[2] - w->dev_centre[2]};
    ptb_workspace_vel_to_scene(w, d, scene);
    for (int i = 0; i < 3; i++) scene[i] += w->scene_centre[i];
}

void ptb_workspace_vel_to_device(const ptb_workspace *w, const double scene[3], double dev[3])
{
    pt_vec3 v = ptu_m3_tmulv(w->rot, ptu_v3_load(scene));
    dev[0] = v.x / w->scale[0];
    dev[1] = v.y / w->scale[1];
    dev[2] = v.z / w->scale[2];
}

void ptb_workspace_to_device(const ptb_workspace *w, const double scene[3], double dev[3])
{
    double d[3] = {scene[0] - w->scene_centre[0], scene[1] - w->scene_centre[1], scene[2] - w->scene_centre[2]};
    ptb_workspace_vel_to_device(w, d, dev);
    for (int i = 0; i < 3; i++) dev[i] += w->dev_centre[i];
}

void ptb_workspace_force_to_device(const ptb_workspace *w, const double f_scene[3], double f_dev[3])
{
    pt_vec3 v = ptu_m3_tmulv(w->rot, ptu_v3_load(f_scene));
    f_dev[0] = w->scale[0] * v.x;
    f_dev[1] = w->scale[1] * v.y;
    f_dev[2] = w->scale[2] * v.z;
}

ptb_coupling ptb_coupling_for_device(const ptb_workspace *w, const ptb_caps *caps)
{
    /* Seen from the device, K_dev = k S^2 and F_dev = S F: use the stiffest axis for the
     * limit so that no axis exceeds it, and the largest scale for the force bound. */
    double smax = fmax(w->scale[0], fmax(w->scale[1], w->scale[2]));
    double smin = fmin(w->scale[0], fmin(w->scale[1], w->scale[2]));
    return (ptb_coupling){
        .k_n_per_m = caps->max_stiffness_n_per_m / (smax * smax),
        .b_ns_per_m = caps->max_damping_ns_per_m / (smax * smax),
        .max_force_n = caps->max_force_n / smin,
    };
}

void ptb_coupling_force(const ptb_coupling *c, const double proxy[3], const double proxy_vel[3],
                        const double grasp[3], const double grasp_vel[3], double f_body[3])
{
    double n2 = 0;
    for (int i = 0; i < 3; i++) {
        f_body[i] = c->k_n_per_m * (proxy[i] - grasp[i]) + c->b_ns_per_m * (proxy_vel[i] - grasp_vel[i]);
        n2 += f_body[i] * f_body[i];
    }
    double n = sqrt(n2);
    if (n > c->max_force_n) {
        for (int i = 0; i < 3; i++) f_body[i] *= c->max_force_n / n;
    }
}

void ptb_coupling_model(const ptb_coupling *c, const ptb_workspace *w, const double grasp[3],
                        const double grasp_vel[3], ptb_model *out)
{
    memset(out->force_n, 0, sizeof out->force_n);
    ptb_workspace_to_device(w, grasp, out->anchor_m);
    ptb_workspace_vel_to_device(w, grasp_vel, out->anchor_vel_m_s);
    for (int i = 0; i < 3; i++) {
        double s2 = w->scale[i] * w->scale[i];
        out->k_n_per_m[i] = c->k_n_per_m * s2;
        out->b_ns_per_m[i] = c->b_ns_per_m * s2;
        out->k_n_per_m[3 + i] = 0;
        out->b_ns_per_m[3 + i] = 0;
    }
}
