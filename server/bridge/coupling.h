/* The server side of a haptic grasp: the workspace mapping from a device's box into a box of
 * the scene, the virtual coupling (a spring-damper from a grasp point on a body to the device's
 * proxy, whose force the simulation applies to the body), and the local linear model of that
 * coupling sent back to the device. Pure; SI units; scene quantities in the scene frame. */
#ifndef PTB_COUPLING_H
#define PTB_COUPLING_H

#include "partus/math.h"
#include "protocol.h"

/* x_scene = scene_centre + R S (x_dev - dev_centre), S = diag(scale). Forces go back as
 * F_dev = S R^T F_scene, so that power is the same on both sides. */
typedef struct {
    double dev_centre[3];
    double scene_centre[3];
    double scale[3];
    pt_mat3 rot; /* device axes to scene axes; a rotation */
} ptb_workspace;

/* The device's workspace box onto the scene box [scene_min, scene_max]: centre onto centre,
 * each device axis scaled to the extent of the scene box along the axis it is turned onto.
 * Returns 0, or -1 with a message when a box is empty or rot is not a rotation. */
int ptb_workspace_fit(ptb_workspace *w, const ptb_caps *caps, const double scene_min[3], const double scene_max[3],
                      pt_mat3 rot, char *err, size_t errsz);

void ptb_workspace_to_scene(const ptb_workspace *w, const double dev[3], double scene[3]);
void ptb_workspace_vel_to_scene(const ptb_workspace *w, const double dev[3], double scene[3]);
void ptb_workspace_to_device(const ptb_workspace *w, const double scene[3], double dev[3]);
void ptb_workspace_vel_to_device(const ptb_workspace *w, const double scene[3], double dev[3]);
void ptb_workspace_force_to_device(const ptb_workspace *w, const double f_scene[3], double f_dev[3]);

typedef struct {
    double k_n_per_m;   /* coupling stiffness, scene side */
    double b_ns_per_m;  /* coupling damping, scene side */
    double max_force_n; /* body force bound (scene side): the device's peak mapped into the scene */
} ptb_coupling;

/* A coupling whose stiffness and damping, seen from the device, are the device's usable
 * limits, and whose force bound is the device's peak force, all mapped into the scene. */
ptb_coupling ptb_coupling_for_device(const ptb_workspace *w, const ptb_caps *caps);

/* Force on the body at the grasp point, pulling it towards the proxy:
 * k (proxy - grasp) + b (proxy_vel - grasp_vel), its norm bounded by max_force_n. */
void ptb_coupling_force(const ptb_coupling *c, const double proxy[3], const double proxy_vel[3],
                        const double grasp[3], const double grasp_vel[3], double f_body[3]);

/* The coupling linearised about the grasp point, in the device frame, for the servo:
 * F_dev(x, v) = K (anchor - x) + B (anchor_vel - v) with anchor the grasp point mapped into the
 * device, K = k S^2, B = b S^2. t_ns and state_t_ns are left to the caller. */
void ptb_coupling_model(const ptb_coupling *c, const ptb_workspace *w, const double grasp[3],
                        const double grasp_vel[3], ptb_model *out);

#endif
