/* A periodic thread on absolute CLOCK_MONOTONIC deadlines (clock_nanosleep, TIMER_ABSTIME),
 * so that the period does not drift with the work done in each tick. It records how late each
 * wake-up was. The sim and replay backends run their servo on it; the vendor's scheduler plays
 * this part for openhaptics. */
#ifndef PTB_SERVO_THREAD_H
#define PTB_SERVO_THREAD_H

#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>

#define PTB_JITTER_BINS 10001 /* 1 us bins; the last one collects everything later */

typedef void (*ptbf_tick)(void *user, uint64_t n); /* n = 0, 1, 2, ... */

typedef struct {
    pthread_t thread;
    atomic_int running;
    int started;
    uint64_t period_ns;
    ptbf_tick tick;
    void *user;
    int realtime;  /* 1 if SCHED_FIFO was granted */
    uint64_t ticks;
    uint64_t resyncs; /* wake-ups so late that the schedule was restarted */
    uint32_t late_us[PTB_JITTER_BINS];
} ptb_servo_thread;

/* Creates a thread at SCHED_FIFO priority (the maximum minus `below`) when the system allows
 * it, an ordinary thread otherwise; *realtime says which. Returns 0 or an errno value. */
int ptb_thread_create(pthread_t *t, void *(*fn)(void *), void *arg, int below, int *realtime);

/* Starts ticking every period_ns. want_rt asks for SCHED_FIFO (kept off when refused).
 * Returns 0 or -1 with a message. */
int ptb_servo_thread_start(ptb_servo_thread *s, uint64_t period_ns, ptbf_tick tick, void *user, int want_rt,
                           char *err, size_t errsz);

/* Stops and joins; the statistics stay readable. */
void ptb_servo_thread_stop(ptb_servo_thread *s);

/* Wake-up lateness (us) at quantile q in [0, 1] over the ticks so far (after stop). */
double ptb_servo_thread_late_us(const ptb_servo_thread *s, double q);

#endif
