#include "servo_thread.h"

#include <errno.h>
#include <sched.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

static uint64_t ts_ns(const struct timespec *t) { return (uint64_t)t->tv_sec * 1000000000u + (uint64_t)t->tv_nsec; }
static struct timespec ns_ts(uint64_t ns) { return (struct timespec){(time_t)(ns / 1000000000u), (long)(ns % 1000000000u)}; }

/* Past this many periods behind, the schedule restarts from now instead of catching up. */
#define RESYNC_PERIODS 50

static void *run(void *arg)
{
    ptb_servo_thread *s = arg;
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    uint64_t deadline = ts_ns(&now) + s->period_ns;
    uint64_t n = 0;
    while (atomic_load_explicit(&s->running, memory_order_relaxed)) {
        struct timespec d = ns_ts(deadline);
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &d, NULL) == EINTR) {}
        clock_gettime(CLOCK_MONOTONIC, &now);
        uint64_t t = ts_ns(&now);
        uint64_t late = t > deadline ? (t - deadline) / 1000u : 0;
        s->late_us[late < PTB_JITTER_BINS - 1 ? late : PTB_JITTER_BINS - 1]++;
        s->tick(s->user, n++);
        s->ticks++;
        deadline += s->period_ns;
        if (t > deadline + RESYNC_PERIODS * s->period_ns) {
            deadline = t + s->period_ns;
            s->resyncs++;
        }
    }
    return NULL;
}

int ptb_thread_create(pthread_t *t, void *(*fn)(void *), void *arg, int below, int *realtime)
{
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    struct sched_param sp = {.sched_priority = sched_get_priority_max(SCHED_FIFO) - below};
    pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED);
    pthread_attr_setschedpolicy(&attr, SCHED_FIFO);
    pthread_attr_setschedparam(&attr, &sp);
    int rc = pthread_create(t, &attr, fn, arg);
    pthread_attr_destroy(&attr);
    *realtime = rc == 0;
    /* Not permitted: an ordinary thread still keeps absolute deadlines. */
    if (rc != 0) rc = pthread_create(t, NULL, fn, arg);
    return rc;
}

int ptb_servo_thread_start(ptb_servo_thread *s, uint64_t period_ns, ptbf_tick tick, void *user, int want_rt,
                           char *err, size_t errsz)
{
    memset(s, 0, sizeof *s);
    s->period_ns = period_ns;
    s->tick = tick;
    s->user = user;
    atomic_init(&s->running, 1);
    int rc = want_rt ? ptb_thread_create(&s->thread, run, s, 1, &s->realtime) : pthread_create(&s->thread, NULL, run, s);
    if (rc != 0) {
        snprintf(err, errsz, "cannot start the servo thread: %s", strerror(rc));
        return -1;
    }
    s->started = 1;
    return 0;
}

void ptb_servo_thread_stop(ptb_servo_thread *s)
{
    if (!s->started) return;
    atomic_store(&s->running, 0);
    pthread_join(s->thread, NULL);
    s->started = 0;
}

double ptb_servo_thread_late_us(const ptb_servo_thread *s, double q)
{
    uint64_t total = 0;
    for (int i = 0; i < PTB_JITTER_BINS; i++) total += s->late_us[i];
    if (total == 0) return 0;
    uint64_t want = (uint64_t)(q * (double)(total - 1)) + 1, acc = 0;
    for (int i = 0; i < PTB_JITTER_BINS; i++) {
        acc += s->late_us[i];
        if (acc >= want) return i;
    }
    return PTB_JITTER_BINS - 1;
}
