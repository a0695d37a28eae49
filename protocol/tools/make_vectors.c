/* Writes the golden vectors protocol/vectors/<name>.frames (the wire messages of one frame, each
 * preceded by its u32 LE length) and <name>.json (what a decoder must read from them).
 *   make_vectors DIR */
#include "partus/proto_frame.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    const char *name;
    ptp_frame_meta meta;
    int level;               /* zlib level, -1 = stored */
    uint32_t nbody;
    uint32_t nnode;          /* 0 = no tissue block */
    int tissue_delta;
    uint32_t nmetric;
    uint32_t ncontact;       /* 0 = no contact block */
} vector;

static uint32_t lcg = 12345;
static uint32_t next_rand(void) { lcg = lcg * 1664525u + 1013904223u; return lcg >> 8; }

static void fill_poses(float *p, uint32_t n, double t)
{
    for (uint32_t i = 0; i < n; i++) {
        double a = 0.3 * (i + 1) + t;
        float *q = p + 7 * i;
        q[0] = (float)(0.01 * i); q[1] = (float)(-0.05 * t + 0.002 * i); q[2] = (float)(0.125 * i);
        q[3] = 0; q[4] = (float)sin(a / 2); q[5] = 0; q[6] = (float)cos(a / 2);
    }
}

static void fill_tissue(int16_t *v, uint32_t nnode, int variant)
{
    for (uint32_t i = 0; i < 3 * nnode; i++) {
        if (nnode > 64) v[i] = (int16_t)((int)(next_rand() % 65535) - 32767);
        else v[i] = (int16_t)(variant ? ((int)i * 7 - 20) : ((int)i * 100 - 700));
    }
    if (nnode <= 64 && !variant) { v[0] = 32767; v[1] = -32767; }
}

/* Rigid contacts of body 1 on bodies 0 and 2, then one of tissue 3 on body 1 (strongest first). */
static void fill_contacts(ptp_contact *c, uint32_t n)
{
    for (uint32_t i = 0; i < n; i++) {
        double a = 0.7 * i;
        int tissue = i + 1 == n;
        c[i] = (ptp_contact){.body_a = 1, .body_b = (uint16_t)(tissue ? PTP_CONTACT_TISSUE | 3 : 2 * (i % 2)),
                             .point = {(float)(0.01 * i), (float)(-0.0625 + 0.001 * i), (float)(0.03 - 0.02 * i)},
                             .normal = {(float)(0.6 * sin(a)), 0.8f, (float)(0.6 * cos(a))},
                             .force = (float)(40.0 / (i + 1))};
    }
}

static void json_tissue(FILE *f, const int16_t *v, uint32_t nnode)
{
    if (nnode <= 64) {
        fprintf(f, "\"values\": [");
        for (uint32_t i = 0; i < 3 * nnode; i++) fprintf(f, "%s%d", i ? ", " : "", v[i]);
        fprintf(f, "]");
        return;
    }
    long long sum = 0, sumsq = 0;
    for (uint32_t i = 0; i < 3 * nnode; i++) { sum += v[i]; sumsq += (long long)v[i] * v[i]; }
    fprintf(f, "\"values_sum\": %lld, \"values_sumsq\": %lld, \"values_head\": [", sum, sumsq);
    for (int i = 0; i < 12; i++) fprintf(f, "%s%d", i ? ", " : "", v[i]);
    fprintf(f, "]");
}

static int write_vector(const char *dir, const vector *vec, const int16_t *key, int16_t *cur)
{
    ptp_buf payload = {0};
    float pose[7 * 8], metric[8];
    fill_poses(pose, vec->nbody, vec->meta.sim_time);
    for (uint32_t i = 0; i < vec->nmetric; i++) metric[i] = (float)(1.5 * i - 0.25);
    int16_t *delta = NULL;
    if (ptp_put_poses(&payload, vec->nbody, pose) != 0) return 1;
    if (vec->nnode) {
        if (vec->tissue_delta) {
            delta = malloc(sizeof *delta * 3 * vec->nnode);
            if (!delta || ptp_delta(cur, key, 3 * (size_t)vec->nnode, delta) != 0) return 1;
        }
        if (ptp_put_tissue(&payload, vec->tissue_delta, 7, vec->nnode, (float)PTP_TISSUE_QUANTUM,
                           vec->tissue_delta ? delta : cur) != 0)
            return 1;
    }
    if (vec->nmetric && ptp_put_metrics(&payload, vec->nmetric, metric) != 0) return 1;
    ptp_contact contact[8];
    fill_contacts(contact, vec->ncontact);
    if (vec->ncontact && ptp_put_contacts(&payload, vec->ncontact, contact) != 0) return 1;
    ptp_packed pk;
    if (ptp_pack(&vec->meta, payload.data, payload.len, vec->level, 0, &pk) != 0) return 1;

    char path[512];
    snprintf(path, sizeof path, "%s/%s.frames", dir, vec->name);
    FILE *f = fopen(path, "wb");
    if (!f) { perror(path); return 1; }
    for (size_t i = 0; i < pk.nmsg; i++) {
        uint8_t l[4] = {(uint8_t)pk.len[i], (uint8_t)(pk.len[i] >> 8), (uint8_t)(pk.len[i] >> 16),
                        (uint8_t)(pk.len[i] >> 24)};
        fwrite(l, 1, 4, f);
        fwrite(pk.data + pk.off[i], 1, pk.len[i], f);
    }
    fclose(f);

    snprintf(path, sizeof path, "%s/%s.json", dir, vec->name);
    f = fopen(path, "w");
    if (!f) { perror(path); return 1; }
    fprintf(f, "{\n \"name\": \"%s\",\n \"messages\": %zu,\n", vec->name, pk.nmsg);
    fprintf(f, " \"header\": {\"type\": %d, \"flags\": %d, \"version\": %d, \"session\": %u, "
               "\"sim_time\": %.17g, \"seq\": %llu, \"base_seq\": %llu, \"raw_len\": %zu},\n",
            vec->meta.type, (vec->meta.flags & PTP_F_KEYFRAME) | (vec->level >= 0 ? PTP_F_ZLIB : 0),
            PTP_VERSION, vec->meta.session, vec->meta.sim_time, (unsigned long long)vec->meta.seq,
            (unsigned long long)vec->meta.base_seq, payload.len);
    fprintf(f, " \"poses\": [");
    for (uint32_t i = 0; i < vec->nbody; i++) {
        fprintf(f, "%s[", i ? ", " : "");
        for (int k = 0; k < 7; k++) fprintf(f, "%s%.9g", k ? ", " : "", pose[7 * i + k]);
        fprintf(f, "]");
    }
    fprintf(f, "],\n \"tissue\": [");
    if (vec->nnode) {
        fprintf(f, "{\"id\": 7, \"nnode\": %u, \"quantum\": %.9g, \"delta\": %s, ", vec->nnode,
                (float)PTP_TISSUE_QUANTUM, vec->tissue_delta ? "true" : "false");
        json_tissue(f, vec->tissue_delta ? delta : cur, vec->nnode);
        if (vec->tissue_delta) {
            fprintf(f, ", \"after\": \"%s\", \"absolute\": {", "tissue_key");
            json_tissue(f, cur, vec->nnode);
            fprintf(f, "}");
        }
        fprintf(f, "}");
    }
    fprintf(f, "],\n \"metrics\": [");
    for (uint32_t i = 0; i < vec->nmetric; i++) fprintf(f, "%s%.9g", i ? ", " : "", metric[i]);
    fprintf(f, "],\n \"contacts\": [");
    for (uint32_t i = 0; i < vec->ncontact; i++) {
        const ptp_contact *c = &contact[i];
        fprintf(f, "%s{\"body_a\": %u, \"body_b\": %u, \"point\": [%.9g, %.9g, %.9g], \"normal\": [%.9g, %.9g, %.9g], "
                   "\"force\": %.9g}", i ? ", " : "", c->body_a, c->body_b, c->point[0], c->point[1], c->point[2],
                c->normal[0], c->normal[1], c->normal[2], c->force);
    }
    fprintf(f, "]\n}\n");
    fclose(f);
    free(delta);
    ptp_packed_free(&pk);
    ptp_buf_free(&payload);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 2) { fprintf(stderr, "usage: make_vectors DIR\n"); return 2; }
    const vector vecs[] = {
        {"poses", {PTP_MSG_STATE, PTP_F_KEYFRAME, 1, 0.5, 1, 1}, 6, 3, 0, 0, 3, 0},
        {"stored", {PTP_MSG_STATE, PTP_F_KEYFRAME, 1, 0.125, 3, 3}, -1, 2, 0, 0, 0, 0},
        {"tissue_key", {PTP_MSG_STATE, PTP_F_KEYFRAME, 2, 1.25, 10, 10}, 6, 2, 5, 0, 2, 0},
        {"tissue_delta", {PTP_MSG_STATE, 0, 2, 1.2833333333333332, 11, 10}, 6, 2, 5, 1, 2, 0},
        {"chunked", {PTP_MSG_STATE, PTP_F_KEYFRAME, 3, 42.0, 100, 100}, 6, 8, 30000, 0, 0, 0},
        {"contacts", {PTP_MSG_STATE, PTP_F_KEYFRAME, 4, 2.5, 7, 7}, 6, 3, 0, 0, 2, 4},
    };
    int16_t key[15], cur[15];
    fill_tissue(key, 5, 0);
    int16_t delta_src[15];
    fill_tissue(delta_src, 5, 1);
    for (int i = 0; i < 15; i++) {
        int v = key[i] + delta_src[i];
        cur[i] = (int16_t)(v > 32767 ? 32767 : v < -32767 ? -32767 : v);
    }
    int16_t *big = malloc(sizeof *big * 3 * 30000);
    if (!big) return 1;
    fill_tissue(big, 30000, 0);
    int rc = 0;
    rc |= write_vector(argv[1], &vecs[0], NULL, NULL);
    rc |= write_vector(argv[1], &vecs[1], NULL, NULL);
    rc |= write_vector(argv[1], &vecs[2], NULL, key);
    rc |= write_vector(argv[1], &vecs[3], key, cur);
    rc |= write_vector(argv[1], &vecs[4], NULL, big);
    rc |= write_vector(argv[1], &vecs[5], NULL, NULL);
    free(big);
    return rc;
}
