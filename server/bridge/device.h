/* The device table: every haptic backend offers open, caps, start (with a servo callback the
 * backend calls at 1 kHz), stop and close. Backends: "openhaptics" (the vendor's libHD, loaded
 * at run time), "sim" (a deterministic virtual device driven by a script), "replay" (a trace
 * recorded by partus-bridge). Positions are metres and forces newtons in the device frame
 * (for the Touch: +x right, +y up, +z towards the user). */
#ifndef PTB_DEVICE_H
#define PTB_DEVICE_H

#include <stddef.h>
#include <stdint.h>

#include "protocol.h"

typedef struct {
    double t;           /* seconds since the servo started (device time) */
    double pos_m[3];
    double vel_m_s[3];
    uint32_t buttons;   /* bit i = button i+1 */
    int fault;          /* nonzero: the device reported an error this tick */
    int done;           /* nonzero: a scripted or recorded device has reached its end */
} ptb_sample;

/* Called once per servo tick from the backend's servo thread: reads the sample, writes the
 * force to command (N). Must not block. */
typedef void (*ptbf_servo)(void *user, const ptb_sample *in, double force_n[3]);

typedef struct ptb_device ptb_device;

typedef struct {
    const char *name;
    /* arg: backend-specific (sim: script path; replay: trace path[#device]; openhaptics: the
     * device name from the vendor's configuration, empty for the default device). */
    int (*open)(ptb_device *d, const char *arg, char *err, size_t errsz);
    void (*caps)(const ptb_device *d, ptb_caps *out);
    int (*start)(ptb_device *d, ptbf_servo cb, void *user, char *err, size_t errsz);
    void (*stop)(ptb_device *d);
    void (*close)(ptb_device *d);
    /* Servo wake-up lateness (us) at quantile q, after stop; -1 when the backend cannot tell. */
    double (*late_us)(const ptb_device *d, double q);
} ptb_device_ops;

struct ptb_device {
    const ptb_device_ops *ops;
    void *impl; /* owned by the backend */
};

/* Looks a backend up by name; NULL if there is none. */
const ptb_device_ops *ptb_device_find(const char *name);

/* "backend[:arg]" -> opened device; -1 with a message on error. */
int ptb_device_open_spec(ptb_device *d, const char *spec, char *err, size_t errsz);

extern const ptb_device_ops ptb_device_sim;
extern const ptb_device_ops ptb_device_replay;
extern const ptb_device_ops ptb_device_openhaptics;

#endif
