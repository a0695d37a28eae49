/* Tokenizer, id map and file reading shared by the mesh readers. */
#include "mesh_util.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ptu_mesh_errf(char *err, size_t errsz, const char *fmt, ...)
{
    if (!err || errsz == 0) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errsz, fmt, ap);
    va_end(ap);
}

void ptu_mlex_init(ptu_mlex *lx, const char *buf, size_t len)
{
    lx->p = buf;
    lx->end = buf + len;
    lx->line = 1;
}

void ptu_mlex_blank(ptu_mlex *lx, int commas)
{
    while (lx->p < lx->end && (*lx->p == ' ' || *lx->p == '\t' || *lx->p == '\r' || (commas && *lx->p == ',')))
        lx->p++;
}

int ptu_mlex_eof(const ptu_mlex *lx) { return lx->p >= lx->end; }

int ptu_mlex_eol(ptu_mlex *lx, int commas)
{
    ptu_mlex_blank(lx, commas);
    return lx->p >= lx->end || *lx->p == '\n';
}

void ptu_mlex_skip_line(ptu_mlex *lx)
{
    while (lx->p < lx->end && *lx->p != '\n') lx->p++;
    if (lx->p < lx->end) {
        lx->p++;
        lx->line++;
    }
}

void ptu_mlex_skip_space(ptu_mlex *lx)
{
    for (;;) {
        ptu_mlex_blank(lx, 0);
        if (lx->p < lx->end && *lx->p == '\n') {
            lx->p++;
            lx->line++;
        } else {
            return;
        }
    }
}

static int is_sep(char c, int commas) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || (commas && c == ','); }

int ptu_mlex_word(ptu_mlex *lx, char *buf, size_t bufsz, int commas)
{
    ptu_mlex_blank(lx, commas);
    size_t n = 0;
    while (lx->p < lx->end && !is_sep(*lx->p, commas)) {
        if (n + 1 < bufsz) buf[n++] = *lx->p;
        lx->p++;
    }
    if (bufsz) buf[n < bufsz ? n : bufsz - 1] = 0;
    return n > 0;
}

/* Number tokens are copied out so that strtod never reads past the buffer's end. */
static int number_token(ptu_mlex *lx, char *tok, size_t toksz, int commas, int same_line)
{
    if (same_line) {
        ptu_mlex_blank(lx, commas);
    } else {
        for (;;) {
            ptu_mlex_blank(lx, commas);
            if (lx->p < lx->end && *lx->p == '\n') {
                lx->p++;
                lx->line++;
            } else {
                break;
            }
        }
    }
    const char *start = lx->p;
    size_t n = 0;
    while (lx->p < lx->end && !is_sep(*lx->p, commas)) {
        if (n + 1 >= toksz) return 0;
        tok[n++] = *lx->p++;
    }
    tok[n] = 0;
    if (n == 0) lx->p = start;
    return n > 0;
}

int ptu_mlex_double(ptu_mlex *lx, double *v, int commas, int same_line)
{
    char tok[64], *end;
    const char *save = lx->p;
    int line = lx->line;
    if (!number_token(lx, tok, sizeof tok, commas, same_line)) goto bad;
    errno = 0;
    *v = strtod(tok, &end);
    if (*end != 0 || !isfinite(*v)) goto bad;
    return 1;
bad:
    lx->p = save;
    lx->line = line;
    return 0;
}

int ptu_mlex_long(ptu_mlex *lx, long *v, int commas, int same_line)
{
    char tok[32], *end;
    const char *save = lx->p;
    int line = lx->line;
    if (!number_token(lx, tok, sizeof tok, commas, same_line)) goto bad;
    errno = 0;
    *v = strtol(tok, &end, 10);
    if (*end != 0 || errno == ERANGE) goto bad;
    return 1;
bad:
    lx->p = save;
    lx->line = line;
    return 0;
}

void ptu_mlex_rest(ptu_mlex *lx, char *buf, size_t bufsz)
{
    ptu_mlex_blank(lx, 0);
    size_t n = 0;
    while (lx->p < lx->end && *lx->p != '\n') {
        if (n + 1 < bufsz) buf[n++] = *lx->p;
        lx->p++;
    }
    while (n > 0 && (buf[n - 1] == ' ' || buf[n - 1] == '\t' || buf[n - 1] == '\r')) n--;
    if (bufsz) buf[n] = 0;
    ptu_mlex_skip_line(lx);
}

typedef struct {
    long id;
    int index;
} id_pair;

static int pair_cmp(const void *a, const void *b)
{
    long x = ((const id_pair *)a)->id, y = ((const id_pair *)b)->id;
    return x < y ? -1 : x > y;
}

int ptu_midmap_build(ptu_midmap *m, const long *ids, int n, long *dup)
{
    memset(m, 0, sizeof *m);
    id_pair *p = malloc(((size_t)n + 1) * sizeof *p);
    m->id = malloc(((size_t)n + 1) * sizeof *m->id);
    m->index = malloc(((size_t)n + 1) * sizeof *m->index);
    if (!p || !m->id || !m->index) {
        free(p);
        ptu_midmap_free(m);
        *dup = -1;
        return -1;
    }
    for (int i = 0; i < n; i++) p[i] = (id_pair){ids[i], i};
    qsort(p, (size_t)n, sizeof *p, pair_cmp);
    for (int i = 0; i < n; i++) {
        if (i > 0 && p[i].id == p[i - 1].id) {
            *dup = p[i].id;
            free(p);
            ptu_midmap_free(m);
            return -1;
        }
        m->id[i] = p[i].id;
        m->index[i] = p[i].index;
    }
    m->n = n;
    free(p);
    return 0;
}

int ptu_midmap_find(const ptu_midmap *m, long id)
{
    int lo = 0, hi = m->n - 1;
    while (lo <= hi) {
        int mid = lo + (hi - lo) / 2;
        if (m->id[mid] == id) return m->index[mid];
        if (m->id[mid] < id) lo = mid + 1;
        else hi = mid - 1;
    }
    return -1;
}

void ptu_midmap_free(ptu_midmap *m)
{
    free(m->id);
    free(m->index);
    memset(m, 0, sizeof *m);
}

char *ptu_mesh_read_file(const char *path, size_t *len, char *err, size_t errsz)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        ptu_mesh_errf(err, errsz, "%s: %s", path, strerror(errno));
        return NULL;
    }
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        size_t r = fread(buf + n, 1, cap - n, f);
        n += r;
        if (n < cap) break;
        char *nb = realloc(buf, cap * 2);
        if (!nb) {
            free(buf);
            buf = NULL;
            break;
        }
        buf = nb;
        cap *= 2;
    }
    int bad = ferror(f);
    fclose(f);
    if (!buf || bad) {
        free(buf);
        ptu_mesh_errf(err, errsz, "%s: read failed", path);
        return NULL;
    }
    *len = n;
    return buf;
}
