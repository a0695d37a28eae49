/* The "haptic" block of the partusd configuration: where the haptic bridge connects and what its
 * devices grasp (see server/bridge/README.md). Absent: no haptic link. */
#ifndef PARTUSD_HAPTIC_CONFIG_H
#define PARTUSD_HAPTIC_CONFIG_H

#include <stddef.h>

typedef struct {
    char socket[108];         /* UNIX datagram socket of the haptic link; "" = no link */
    unsigned session;         /* session the devices act on; 0 = the first one that runs */
    char body[64];            /* body grasped (a name in the scenario) */
    double grasp_m[2][3];     /* grasp point of each device, in that body's frame, m */
    int have_scene_box;
    double scene_box_m[6];    /* x0 y0 z0 x1 y1 z1 (world, m); default: the device's box, centred on
                                 each grasp point where it is when the bridge connects */
    double coupling_k_n_per_m; /* 0 = the device's usable stiffness mapped into the scene */
    double coupling_b_ns_per_m; /* < 0 = the device's usable damping mapped into the scene */
    double model_rate_hz;     /* force models per second sent to the bridge, 200..1000 */
} pd_haptic_config;

/* Defaults: no socket, session 0, body "head", both grasp points 10 cm up the head's +y (the
 * vertex, for a head frame at the foramen magnum), coupling from the device, 500 Hz. */
void pd_haptic_config_defaults(pd_haptic_config *h);

/* Reads the "haptic" object (NULL: keep the defaults). 0, or -1 with a message naming the key. */
int pd_haptic_config_parse(pd_haptic_config *h, const void *json_object, char *err, size_t errsz);

#endif
