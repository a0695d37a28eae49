/* The script of a simulated device: either a hand path (keyframed positions, passed through
 * with a C1 cubic so that the velocity is continuous and zero at both ends) or a hand force
 * profile (keyframed forces, piecewise linear) pushing a stylus of given mass against the
 * rendered force. Text, one item per line, '#' starts a comment:
 *   mode path | force
 *   caps touch | omni            device limits of that model (default touch)
 *   max_force N | max_stiffness N/m | max_damping N*s/m
 *   mass kg | damping N*s/m       stylus-and-hand mass and the hand's damping (force mode)
 *   start x y z                   initial position, m (force mode)
 *   tail s                        how long the device keeps running after the last key
 *   fault t                       the device reports an error from time t on
 *   buttons t mask                button mask from time t on
 *   key t a b c                   keyframe: position (m) or hand force (N) at time t (s) */
#ifndef PTB_SCRIPT_H
#define PTB_SCRIPT_H

#include <stddef.h>
#include <stdint.h>

#include "protocol.h"

#define PTB_SCRIPT_MAX_KEYS 4096
#define PTB_SCRIPT_MAX_BUTTONS 64

typedef enum { PTT_SCRIPT_PATH = 0, PTT_SCRIPT_FORCE = 1 } ptt_script_mode;

typedef struct {
    int mode;
    ptb_caps caps;
    double mass_kg, damping_ns_per_m;
    double start_m[3];
    double tail_s;
    double fault_t; /* INFINITY: never */
    int nkeys;
    double key_t[PTB_SCRIPT_MAX_KEYS];
    double key_v[PTB_SCRIPT_MAX_KEYS][3];
    int nbuttons;
    double button_t[PTB_SCRIPT_MAX_BUTTONS];
    uint32_t button_mask[PTB_SCRIPT_MAX_BUTTONS];
} ptb_script;

/* Device limits of a named model ("touch", "omni"); -1 if unknown. */
int ptb_caps_preset(const char *model, ptb_caps *out);

/* Parses a script from text; -1 with "name:line: reason" in err. */
int ptb_script_parse(ptb_script *s, const char *text, const char *name, char *err, size_t errsz);

/* Reads and parses a file. */
int ptb_script_load(ptb_script *s, const char *path, char *err, size_t errsz);

/* Path mode: position and velocity at time t. */
void ptb_script_path(const ptb_script *s, double t, double pos[3], double vel[3]);

/* Force mode: the hand's force at time t. */
void ptb_script_force(const ptb_script *s, double t, double f[3]);

/* Button mask at time t. */
uint32_t ptb_script_buttons(const ptb_script *s, double t);

/* Time after which the device is done: last key plus tail. */
double ptb_script_end(const ptb_script *s);

#endif
