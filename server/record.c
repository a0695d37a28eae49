#include "record.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

static const char magic[8] = "PTREC1\n";

pd_record *pd_record_open(const char *dir, unsigned session, double now, char *err, size_t errsz)
{
    mkdir(dir, 0755);
    pd_record *r = calloc(1, sizeof *r);
    if (!r) return NULL;
    snprintf(r->path, sizeof r->path, "%s/session-%u-%lld.ptrec", dir, session, (long long)time(NULL));
    r->f = fopen(r->path, "wb");
    if (!r->f || fwrite(magic, 1, 8, r->f) != 8) {
        snprintf(err, errsz, "cannot write %s: %s", r->path, strerror(errno));
        if (r->f) fclose(r->f);
        free(r);
        return NULL;
    }
    r->t0 = now;
    return r;
}

void pd_record_put(pd_record *r, int kind, double now, const void *data, size_t len)
{
    if (!r || len > PD_REC_MAX) return;
    unsigned char head[16] = {(unsigned char)kind};
    uint32_t l = (uint32_t)len;
    double t = now - r->t0;
    memcpy(head + 4, &l, 4);
    memcpy(head + 8, &t, 8);
    fwrite(head, 1, 16, r->f);
    fwrite(data, 1, len, r->f);
    r->records++;
    r->bytes += 16 + len;
}

void pd_record_close(pd_record *r)
{
    if (!r) return;
    fclose(r->f);
    free(r);
}

FILE *pd_record_open_read(const char *path, char *err, size_t errsz)
{
    FILE *f = fopen(path, "rb");
    char m[8];
    if (!f || fread(m, 1, 8, f) != 8 || memcmp(m, magic, 8) != 0) {
        snprintf(err, errsz, "%s: %s", path, f ? "not a partusd recording" : strerror(errno));
        if (f) fclose(f);
        return NULL;
    }
    return f;
}

int pd_record_next(FILE *f, int *kind, double *t, unsigned char **data, size_t *len)
{
    unsigned char head[16];
    size_t got = fread(head, 1, 16, f);
    if (got == 0) return 0;
    uint32_t l;
    memcpy(&l, head + 4, 4);
    memcpy(t, head + 8, 8);
    if (got != 16 || l > PD_REC_MAX || head[0] < PD_REC_FRAME || head[0] > PD_REC_REPLY) return -1;
    *kind = head[0];
    *len = l;
    *data = malloc((size_t)l + 1);
    if (!*data || fread(*data, 1, l, f) != l) {
        free(*data);
        return -1;
    }
    (*data)[l] = 0;
    return 1;
}
