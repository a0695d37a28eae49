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

void ptu_mvec_init(ptu_mvec *v, size_t esz, size_t max)
{
    memset(v, 0, sizeof *v);
    v->esz = esz;
    v->max = max;
}

int ptu_mvec_push(ptu_mvec *v, const void *elem)
{
    if (v->n >= v->max) return -1;
    if (v->n == v->cap) {
        size_t cap = v->cap ? 2 * v->cap : 256;
        if (cap > v->max) cap = v->max;
        void *p = realloc(v->p, cap * v->esz);
        if (!p) return -1;
        v->p = p;
        v->cap = cap;
    }
    memcpy((char *)v->p + v->n * v->esz, elem, v->esz);
    v->n++;
    return 0;
}

void ptu_mvec_free(ptu_mvec *v)
{
    free(v->p);
    v->p = NULL;
    v->n = v->cap = 0;
}

void ptu_tetcollect_init(ptu_tetcollect *c)
{
    ptu_mvec_init(&c->node_id, sizeof(long), PT_MESH_MAX_NODES);
    ptu_mvec_init(&c->node_xyz, 3 * sizeof(double), PT_MESH_MAX_NODES);
    ptu_mvec_init(&c->elem_ids, 4 * sizeof(long), PT_MESH_MAX_ELEMS);
    ptu_mvec_init(&c->elem_line, sizeof(int), PT_MESH_MAX_ELEMS);
}

void ptu_tetcollect_free(ptu_tetcollect *c)
{
    ptu_mvec_free(&c->node_id);
    ptu_mvec_free(&c->node_xyz);
    ptu_mvec_free(&c->elem_ids);
    ptu_mvec_free(&c->elem_line);
}

int ptu_tetcollect_node(ptu_tetcollect *c, long id, const double xyz[3])
{
    return ptu_mvec_push(&c->node_id, &id) == 0 && ptu_mvec_push(&c->node_xyz, xyz) == 0 ? 0 : -1;
}

int ptu_tetcollect_elem(ptu_tetcollect *c, const long ids[4], int line)
{
    return ptu_mvec_push(&c->elem_ids, ids) == 0 && ptu_mvec_push(&c->elem_line, &line) == 0 ? 0 : -1;
}

int ptu_tetcollect_build(ptu_tetcollect *c, pt_tetmesh *out, const char *fmt, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    int nn = (int)c->node_id.n, ne = (int)c->elem_ids.n;
    if (nn == 0 || ne == 0) {
        ptu_mesh_errf(err, errsz, "%s: no %s found", fmt, nn == 0 ? "nodes" : "4-node tetrahedra");
        return -1;
    }
    ptu_midmap map;
    long dup = 0;
    if (ptu_midmap_build(&map, c->node_id.p, nn, &dup) != 0) {
        ptu_mesh_errf(err, errsz, "%s: node id %ld appears twice", fmt, dup);
        return -1;
    }
    if (pt_tetmesh_alloc(out, nn, ne) != 0) {
        ptu_midmap_free(&map);
        ptu_mesh_errf(err, errsz, "%s: out of memory", fmt);
        return -1;
    }
    memcpy(out->node, c->node_xyz.p, (size_t)nn * 3 * sizeof(double));
    const long *ids = c->elem_ids.p;
    const int *lines = c->elem_line.p;
    for (int e = 0; e < ne; e++) {
        for (int a = 0; a < 4; a++) {
            int k = ptu_midmap_find(&map, ids[4 * e + a]);
            if (k < 0) {
                ptu_mesh_errf(err, errsz, "%s line %d: element refers to undefined node %ld", fmt, lines[e], ids[4 * e + a]);
                ptu_midmap_free(&map);
                pt_tetmesh_free(out);
                return -1;
            }
            out->elem[4 * e + a] = k;
        }
    }
    ptu_midmap_free(&map);
    return 0;
}
