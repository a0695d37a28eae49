/* The "openhaptics" backend: a Phantom Omni / Geomagic Touch through the vendor's HDAPI
 * (libHD.so), loaded at run time with dlopen so that nothing of the vendor is needed to build
 * or to run the other backends. The vendor's scheduler calls our servo callback at ~1 kHz
 * between hdBeginFrame and hdEndFrame. HDAPI speaks millimetres; this file converts to metres
 * at the boundary (positions, velocities, workspace; N/mm and N*s/mm limits to N/m, N*s/m).
 * The constants below are those of the vendor's hdDefines.h (OpenHaptics 3.x). */
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "clock.h"
#include "device.h"

typedef unsigned int HHD;
typedef unsigned int HDenum;
typedef unsigned int HDCallbackCode;
typedef unsigned long HDSchedulerHandle;
typedef struct {
    unsigned int errorCode;
    int internalErrorCode;
    HHD hHD;
} HDErrorInfo;
typedef HDCallbackCode (*HDSchedulerCallback)(void *);

#define HD_SUCCESS 0x0000
#define HD_CURRENT_BUTTONS 0x2000
#define HD_CURRENT_POSITION 0x2050
#define HD_CURRENT_VELOCITY 0x2051
#define HD_DEVICE_MODEL_TYPE 0x2501
#define HD_USABLE_WORKSPACE_DIMENSIONS 0x2551
#define HD_NOMINAL_MAX_STIFFNESS 0x2602
#define HD_NOMINAL_MAX_FORCE 0x2603
#define HD_NOMINAL_MAX_DAMPING 0x2609
#define HD_CURRENT_FORCE 0x2700
#define HD_FORCE_OUTPUT 0x4000
#define HD_INVALID_HANDLE 0xFFFFFFFFu
#define HD_CALLBACK_CONTINUE 1
#define HD_MAX_SCHEDULER_PRIORITY 0xffff

static struct {
    void *lib;
    int users;    /* open devices */
    int running;  /* scheduled callbacks */
    HHD (*hdInitDevice)(const char *);
    void (*hdDisableDevice)(HHD);
    void (*hdMakeCurrentDevice)(HHD);
    void (*hdBeginFrame)(HHD);
    void (*hdEndFrame)(HHD);
    void (*hdEnable)(HDenum);
    void (*hdGetDoublev)(HDenum, double *);
    void (*hdGetIntegerv)(HDenum, int *);
    void (*hdSetDoublev)(HDenum, const double *);
    const char *(*hdGetString)(HDenum);
    HDErrorInfo (*hdGetError)(void);
    const char *(*hdGetErrorString)(unsigned int);
    void (*hdStartScheduler)(void);
    void (*hdStopScheduler)(void);
    HDSchedulerHandle (*hdScheduleAsynchronous)(HDSchedulerCallback, void *, unsigned short);
    void (*hdUnschedule)(HDSchedulerHandle);
} hd;
static pthread_mutex_t hd_lock = PTHREAD_MUTEX_INITIALIZER;

typedef struct {
    HHD h;
    ptb_caps caps;
    ptbf_servo cb;
    void *user;
    HDSchedulerHandle sched;
    uint64_t t0_ns;
    int fault;
} oh_dev;

static int load_library(char *err, size_t errsz)
{
    if (hd.lib) return 0;
    const char *env = getenv("PARTUS_LIBHD");
    const char *names[] = {env, "libHD.so", "libHD.so.3.4", "libHD.so.3"};
    for (size_t i = 0; i < sizeof names / sizeof names[0] && !hd.lib; i++)
        if (names[i]) hd.lib = dlopen(names[i], RTLD_NOW | RTLD_LOCAL);
    if (!hd.lib) {
        snprintf(err, errsz, "openhaptics: the vendor's libHD.so is not installed (%s); install OpenHaptics "
                 "or set PARTUS_LIBHD to its path", dlerror());
        return -1;
    }
    struct { const char *name; void **slot; } syms[] = {
        {"hdInitDevice", (void **)&hd.hdInitDevice}, {"hdDisableDevice", (void **)&hd.hdDisableDevice},
        {"hdMakeCurrentDevice", (void **)&hd.hdMakeCurrentDevice}, {"hdBeginFrame", (void **)&hd.hdBeginFrame},
        {"hdEndFrame", (void **)&hd.hdEndFrame}, {"hdEnable", (void **)&hd.hdEnable},
        {"hdGetDoublev", (void **)&hd.hdGetDoublev}, {"hdGetIntegerv", (void **)&hd.hdGetIntegerv},
        {"hdSetDoublev", (void **)&hd.hdSetDoublev}, {"hdGetString", (void **)&hd.hdGetString},
        {"hdGetError", (void **)&hd.hdGetError}, {"hdGetErrorString", (void **)&hd.hdGetErrorString},
        {"hdStartScheduler", (void **)&hd.hdStartScheduler}, {"hdStopScheduler", (void **)&hd.hdStopScheduler},
        {"hdScheduleAsynchronous", (void **)&hd.hdScheduleAsynchronous},
        {"hdUnschedule", (void **)&hd.hdUnschedule},
    };
    for (size_t i = 0; i < sizeof syms / sizeof syms[0]; i++) {
        *syms[i].slot = dlsym(hd.lib, syms[i].name);
        if (!*syms[i].slot) {
            snprintf(err, errsz, "openhaptics: libHD.so lacks %s", syms[i].name);
            dlclose(hd.lib);
            hd.lib = NULL;
            return -1;
        }
    }
    return 0;
}

static int hd_failed(const char *what, char *err, size_t errsz)
{
    HDErrorInfo e = hd.hdGetError();
    if (e.errorCode == HD_SUCCESS) return 0;
    snprintf(err, errsz, "openhaptics: %s: %s (0x%04x, internal %d)", what, hd.hdGetErrorString(e.errorCode),
             e.errorCode, e.internalErrorCode);
    return 1;
}

static int oh_open(ptb_device *d, const char *arg, char *err, size_t errsz)
{
    pthread_mutex_lock(&hd_lock);
    int rc = -1;
    oh_dev *o = NULL;
    if (load_library(err, errsz) < 0) goto out;
    o = calloc(1, sizeof *o);
    if (!o) {
        snprintf(err, errsz, "openhaptics: out of memory");
        goto out;
    }
    o->h = hd.hdInitDevice(*arg ? arg : NULL);
    if (hd_failed(*arg ? arg : "the default device", err, errsz) || o->h == HD_INVALID_HANDLE) goto out;
    hd.hdMakeCurrentDevice(o->h);
    double ws[6], kmax = 0, bmax = 0, fmax = 0;
    hd.hdGetDoublev(HD_NOMINAL_MAX_FORCE, &fmax);
    hd.hdGetDoublev(HD_NOMINAL_MAX_STIFFNESS, &kmax);
    hd.hdGetDoublev(HD_NOMINAL_MAX_DAMPING, &bmax);
    hd.hdGetDoublev(HD_USABLE_WORKSPACE_DIMENSIONS, ws);
    if (hd_failed("reading the device limits", err, errsz)) {
        hd.hdDisableDevice(o->h);
        goto out;
    }
    o->caps.max_force_n = fmax;
    o->caps.max_stiffness_n_per_m = kmax * 1000.0;
    o->caps.max_damping_ns_per_m = bmax * 1000.0;
    for (int i = 0; i < 3; i++) {
        o->caps.workspace_min_m[i] = ws[i] * 1e-3;
        o->caps.workspace_max_m[i] = ws[3 + i] * 1e-3;
    }
    const char *model = hd.hdGetString(HD_DEVICE_MODEL_TYPE);
    snprintf(o->caps.name, sizeof o->caps.name, "%s", model ? model : "openhaptics");
    if (ptb_caps_check(&o->caps, err, errsz) < 0) {
        hd.hdDisableDevice(o->h);
        goto out;
    }
    hd.users++;
    d->impl = o;
    o = NULL;
    rc = 0;
out:
    free(o);
    if (rc < 0 && hd.lib && hd.users == 0) {
        dlclose(hd.lib);
        hd.lib = NULL;
    }
    pthread_mutex_unlock(&hd_lock);
    return rc;
}

static void oh_caps(const ptb_device *d, ptb_caps *out) { *out = ((const oh_dev *)d->impl)->caps; }

static HDCallbackCode oh_servo(void *arg)
{
    oh_dev *o = arg;
    double pos_mm[3], vel_mm[3];
    int buttons = 0;
    hd.hdBeginFrame(o->h);
    hd.hdGetDoublev(HD_CURRENT_POSITION, pos_mm);
    hd.hdGetDoublev(HD_CURRENT_VELOCITY, vel_mm);
    hd.hdGetIntegerv(HD_CURRENT_BUTTONS, &buttons);
    ptb_sample in = {.t = (double)(ptb_now_ns() - o->t0_ns) * 1e-9, .buttons = (uint32_t)buttons, .fault = o->fault};
    for (int i = 0; i < 3; i++) {
        in.pos_m[i] = pos_mm[i] * 1e-3;
        in.vel_m_s[i] = vel_mm[i] * 1e-3;
    }
    double f[3] = {0, 0, 0};
    o->cb(o->user, &in, f);
    hd.hdSetDoublev(HD_CURRENT_FORCE, f);
    hd.hdEndFrame(o->h);
    /* An error is seen by the servo at the next tick, which latches the output to zero. */
    if (hd.hdGetError().errorCode != HD_SUCCESS) o->fault = 1;
    return HD_CALLBACK_CONTINUE;
}

static int oh_start(ptb_device *d, ptbf_servo cb, void *user, char *err, size_t errsz)
{
    oh_dev *o = d->impl;
    pthread_mutex_lock(&hd_lock);
    o->cb = cb;
    o->user = user;
    o->t0_ns = ptb_now_ns();
    hd.hdMakeCurrentDevice(o->h);
    hd.hdEnable(HD_FORCE_OUTPUT);
    o->sched = hd.hdScheduleAsynchronous(oh_servo, o, HD_MAX_SCHEDULER_PRIORITY);
    int rc = hd_failed("scheduling the servo callback", err, errsz) ? -1 : 0;
    if (rc == 0 && hd.running++ == 0) {
        hd.hdStartScheduler();
        if (hd_failed("starting the scheduler", err, errsz)) {
            hd.hdUnschedule(o->sched);
            hd.running--;
            rc = -1;
        }
    }
    pthread_mutex_unlock(&hd_lock);
    return rc;
}

static void oh_stop(ptb_device *d)
{
    oh_dev *o = d->impl;
    pthread_mutex_lock(&hd_lock);
    hd.hdUnschedule(o->sched);
    if (--hd.running == 0) hd.hdStopScheduler();
    pthread_mutex_unlock(&hd_lock);
}

static double oh_late_us(const ptb_device *d, double q)
{
    (void)d;
    (void)q;
    return -1;
}

static void oh_close(ptb_device *d)
{
    oh_dev *o = d->impl;
    pthread_mutex_lock(&hd_lock);
    hd.hdDisableDevice(o->h);
    if (--hd.users == 0) {
        dlclose(hd.lib);
        hd.lib = NULL;
    }
    pthread_mutex_unlock(&hd_lock);
    free(o);
    d->impl = NULL;
}

const ptb_device_ops ptb_device_openhaptics = {"openhaptics", oh_open,  oh_caps,   oh_start,
                                               oh_stop,       oh_close, oh_late_us};
