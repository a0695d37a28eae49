/* Minimal Wavefront OBJ reader for collision meshes: v and f records only. */
#include "trimesh.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct { void *p; size_t n, cap, size; } growbuf;

static int grow_push(growbuf *g, const void *item)
{
    if (g->n == g->cap) {
        size_t cap = g->cap ? 2 * g->cap : 1024;
        void *p = realloc(g->p, cap * g->size);
        if (!p) return -1;
        g->p = p;
        g->cap = cap;
    }
    memcpy((char *)g->p + g->n * g->size, item, g->size);
    g->n++;
    return 0;
}

static int obj_error(growbuf *v, growbuf *f, char *err, size_t errsz, int line, const char *what)
{
    if (err && errsz) snprintf(err, errsz, "obj line %d: %s", line, what);
    free(v->p);
    free(f->p);
    return -1;
}

int ptu_trimesh_parse_obj(pt_trimesh *m, const char *text, size_t len, char *err, size_t errsz)
{
    memset(m, 0, sizeof *m);
    growbuf v = {.size = 3 * sizeof(double)}, f = {.size = 3 * sizeof(int)};
    char line[4096];
    int lineno = 0;
    size_t pos = 0;
    while (pos < len) {
        size_t end = pos;
        while (end < len && text[end] != '\n') end++;
        lineno++;
        size_t n = end - pos;
        if (n >= sizeof line) return obj_error(&v, &f, err, errsz, lineno, "line longer than 4095 characters");
        memcpy(line, text + pos, n);
        line[n] = 0;
        pos = end + 1;
        if (memchr(line, 0, n)) return obj_error(&v, &f, err, errsz, lineno, "NUL byte in text");
        char *s = line;
        while (*s == ' ' || *s == '\t') s++;
        if (s[0] == 'v' && (s[1] == ' ' || s[1] == '\t')) {
            double x[3];
            char *q = s + 1;
            for (int k = 0; k < 3; k++) {
                char *e;
                errno = 0;
                x[k] = strtod(q, &e);
                if (e == q || errno == ERANGE)
                    return obj_error(&v, &f, err, errsz, lineno, "vertex needs three numbers");
                q = e;
            }
            if (grow_push(&v, x) < 0) return obj_error(&v, &f, err, errsz, lineno, "out of memory");
        } else if (s[0] == 'f' && (s[1] == ' ' || s[1] == '\t')) {
            int idx[3], count = 0;
            char *q = s + 1;
            for (;;) {
                while (*q == ' ' || *q == '\t' || *q == '\r') q++;
                if (!*q) break;
                char *e;
                errno = 0;
                long i = strtol(q, &e, 10);
                if (e == q || errno == ERANGE)
                    return obj_error(&v, &f, err, errsz, lineno, "face index is not an integer");
                /* Texture and normal indices after '/' are not needed for collision. */
                while (*e && *e != ' ' && *e != '\t' && *e != '\r') e++;
                q = e;
                long nv = (long)v.n;
                long r = i > 0 ? i - 1 : nv + i;
                if (i == 0 || r < 0 || r >= nv)
                    return obj_error(&v, &f, err, errsz, lineno, "face refers to a vertex not defined before it");
                if (count < 3) {
                    idx[count++] = (int)r;
                    if (count < 3) continue;
                } else {
                    idx[1] = idx[2];
                    idx[2] = (int)r;
                }
                if (grow_push(&f, idx) < 0) return obj_error(&v, &f, err, errsz, lineno, "out of memory");
            }
            if (count < 3) return obj_error(&v, &f, err, errsz, lineno, "face has fewer than three vertices");
        }
    }
    if (f.n == 0) return obj_error(&v, &f, err, errsz, lineno, "no faces in file");
    int rc = ptu_trimesh_init(m, v.p, (int)v.n, f.p, (int)f.n, PT_TRIMESH_ACTIVE_EDGE_ANGLE, err, errsz);
    free(v.p);
    free(f.p);
    return rc;
}

int ptu_trimesh_load_obj(pt_trimesh *m, const char *path, char *err, size_t errsz)
{
    memset(m, 0, sizeof *m);
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        if (err && errsz) snprintf(err, errsz, "%s: %s", path, strerror(errno));
        return -1;
    }
    char *buf = NULL;
    size_t len = 0, cap = 0;
    for (;;) {
        if (len == cap) {
            cap = cap ? 2 * cap : 1 << 20;
            char *p = realloc(buf, cap);
            if (!p) {
                free(buf);
                fclose(fp);
                if (err && errsz) snprintf(err, errsz, "%s: out of memory", path);
                return -1;
            }
            buf = p;
        }
        size_t got = fread(buf + len, 1, cap - len, fp);
        len += got;
        if (got == 0) break;
    }
    int bad = ferror(fp);
    fclose(fp);
    if (bad) {
        free(buf);
        if (err && errsz) snprintf(err, errsz, "%s: read error", path);
        return -1;
    }
    char inner[256] = "";
    int rc = ptu_trimesh_parse_obj(m, buf, len, inner, sizeof inner);
    free(buf);
    if (rc < 0 && err && errsz) snprintf(err, errsz, "%s: %s", path, inner);
    return rc;
}
