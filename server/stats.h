/* Daemon-wide counters for /metrics; updated from any thread. */
#ifndef PARTUSD_STATS_H
#define PARTUSD_STATS_H

#include "partus/proto_cmd.h"

#include <stdatomic.h>

typedef struct {
    atomic_ullong bytes_sent;         /* WebSocket payload bytes written */
    atomic_ullong frames_sent;        /* binary frames (all chunks) delivered to a viewer */
    atomic_ullong frames_dropped;     /* frames a viewer skipped because it had not taken the last */
    atomic_ullong frames_encoded;
    atomic_ullong viewers_dropped;    /* connections closed for being too slow */
    atomic_ullong connections_total;
    atomic_ullong connections_rejected;
    atomic_ullong commands[PTP_ERR_COUNT]; /* by result */
    atomic_int viewers;               /* open WebSocket connections */
} pd_stats;

extern pd_stats pd_stat;

#endif
