/* CLOCK_MONOTONIC, the one clock of the bridge and of the link's timestamps. */
#ifndef PTB_CLOCK_H
#define PTB_CLOCK_H

#include <stdint.h>
#include <time.h>

static inline uint64_t ptb_now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

static inline double ptb_now_s(void) { return (double)ptb_now_ns() * 1e-9; }

#endif
