/* Keyframes and deltas of one tissue's displacements (SPEC.md, "Payload blocks"). */
#include "partus/proto_frame.h"

#include <stdlib.h>
#include <string.h>

int ptp_tissue_track_init(ptp_tissue_track *t, uint32_t id, uint32_t nnode, float quantum, uint32_t key_interval)
{
    memset(t, 0, sizeof *t);
    if (!(quantum > 0) || key_interval == 0 || nnode > PTP_MAX_FRAME / 6) return PTP_ERANGE;
    t->id = id;
    t->nnode = nnode;
    t->quantum = quantum;
    t->key_interval = key_interval;
    size_t n = 3 * (size_t)nnode + 1;
    t->key = calloc(n, sizeof *t->key);
    t->cur = calloc(n, sizeof *t->cur);
    t->delta = calloc(n, sizeof *t->delta);
    if (!t->key || !t->cur || !t->delta) {
        ptp_tissue_track_free(t);
        return PTP_ENOMEM;
    }
    return 0;
}

int ptp_tissue_track_needs_key(ptp_tissue_track *t, const double *disp)
{
    size_t n3 = 3 * (size_t)t->nnode;
    ptp_quantize(disp, n3, t->quantum, t->cur);
    if (!t->key_seq || t->since_key + 1 >= t->key_interval) return 1;
    return ptp_delta(t->cur, t->key, n3, t->delta) != 0;
}

int ptp_tissue_track_put(ptp_tissue_track *t, ptp_buf *payload, uint64_t seq, int key)
{
    size_t n3 = 3 * (size_t)t->nnode;
    if (key) {
        memcpy(t->key, t->cur, n3 * sizeof *t->key);
        t->key_seq = seq;
        t->since_key = 0;
        return ptp_put_tissue(payload, 0, t->id, t->nnode, t->quantum, t->key);
    }
    if (!t->key_seq || ptp_delta(t->cur, t->key, n3, t->delta) != 0) return PTP_ERANGE;
    t->since_key++;
    return ptp_put_tissue(payload, 1, t->id, t->nnode, t->quantum, t->delta);
}

void ptp_tissue_track_free(ptp_tissue_track *t)
{
    free(t->key);
    free(t->cur);
    free(t->delta);
    t->key = t->cur = t->delta = NULL;
}
