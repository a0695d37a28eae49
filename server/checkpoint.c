/* Session checkpoints: <state_dir>/session-<id>.ckpt, written atomically (temporary file, then
 * rename). Layout, little-endian:
 *   "PTCKPT1\n", u32 session id, u32 running, f64 time scale, u64 layout hash,
 *   u32 n + n bytes scenario name, u32 n + n bytes scenario path, u64 n + n bytes of
 *   pt_checkpoint_encode output (zlib image of the engine state, with its own layout hash
 *   and checksum). */
#include "session.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char magic[8] = "PTCKPT1\n";

static int put(FILE *f, const void *p, size_t n) { return fwrite(p, 1, n, f) == n ? 0 : -1; }

int pd_checkpoint_write(const pd_session *s, const char *dir, char *err, size_t errsz)
{
    unsigned char *img = NULL;
    long n = pt_checkpoint_encode(s->m, s->d, &img);
    if (n < 0) {
        snprintf(err, errsz, "checkpoint of session %u: %s", s->id, pt_strerror((int)n));
        return -1;
    }
    char path[1100], tmp[1110];
    snprintf(path, sizeof path, "%s/session-%u.ckpt", dir, s->id);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "wb");
    if (!f) {
        snprintf(err, errsz, "checkpoint %s: %s", tmp, strerror(errno));
        free(img);
        return -1;
    }
    uint32_t id = s->id, running = (uint32_t)s->running;
    double scale = s->time_scale;
    uint64_t layout = pt_layout_hash(s->m), len = (uint64_t)n;
    uint32_t ln = (uint32_t)strlen(s->scenario), lp = (uint32_t)strlen(s->scenario_path);
    int rc = put(f, magic, 8) | put(f, &id, 4) | put(f, &running, 4) | put(f, &scale, 8) | put(f, &layout, 8) |
             put(f, &ln, 4) | put(f, s->scenario, ln) | put(f, &lp, 4) | put(f, s->scenario_path, lp) |
             put(f, &len, 8) | put(f, img, (size_t)n);
    free(img);
    if (fflush(f) != 0 || fsync(fileno(f)) != 0) rc = -1;
    if (fclose(f) != 0) rc = -1;
    if (rc < 0 || rename(tmp, path) != 0) {
        snprintf(err, errsz, "checkpoint %s: %s", path, strerror(errno));
        unlink(tmp);
        return -1;
    }
    return 0;
}

static int get(FILE *f, void *p, size_t n) { return fread(p, 1, n, f) == n ? 0 : -1; }

int pd_checkpoint_read(const char *path, unsigned *id, char *scenario, size_t scenario_sz, char *scenario_path,
                       size_t path_sz, int *running, double *time_scale, unsigned char **image, size_t *len,
                       char *err, size_t errsz)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errsz, "checkpoint %s: %s", path, strerror(errno));
        return -1;
    }
    char m[8];
    uint32_t sid, run, ln, lp;
    double scale;
    uint64_t layout, n;
    *image = NULL;
    int rc = get(f, m, 8) | get(f, &sid, 4) | get(f, &run, 4) | get(f, &scale, 8) | get(f, &layout, 8) | get(f, &ln, 4);
    if (rc < 0 || memcmp(m, magic, 8) != 0 || ln >= scenario_sz || get(f, scenario, ln) < 0 || get(f, &lp, 4) < 0 ||
        lp >= path_sz || get(f, scenario_path, lp) < 0 || get(f, &n, 8) < 0 || n == 0 || n > (1ull << 32) ||
        !(scale > 0) || run > 1) {
        snprintf(err, errsz, "checkpoint %s: not a partusd checkpoint or truncated", path);
        fclose(f);
        return -1;
    }
    scenario[ln] = 0;
    scenario_path[lp] = 0;
    *image = malloc(n);
    if (!*image || get(f, *image, n) < 0) {
        snprintf(err, errsz, "checkpoint %s: truncated image", path);
        free(*image);
        *image = NULL;
        fclose(f);
        return -1;
    }
    fclose(f);
    *id = sid;
    *running = (int)run;
    *time_scale = scale;
    *len = n;
    return 0;
}
