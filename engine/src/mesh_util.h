/* Shared by the mesh readers: error formatting and a line-oriented tokenizer that knows
 * which line it is on, so every message can name it. */
#ifndef PARTUS_MESH_UTIL_H
#define PARTUS_MESH_UTIL_H

#include <stddef.h>

#include "partus/mesh.h"

void ptu_mesh_errf(char *err, size_t errsz, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

typedef struct {
    const char *p;   /* next unread character */
    const char *end;
    int line;        /* 1-based line of p */
} ptu_mlex;

void ptu_mlex_init(ptu_mlex *lx, const char *buf, size_t len);
/* Skips spaces and tabs (and commas when commas is set) but not newlines. */
void ptu_mlex_blank(ptu_mlex *lx, int commas);
/* 1 at the end of the buffer. */
int ptu_mlex_eof(const ptu_mlex *lx);
/* 1 at a newline or the end of the buffer after skipping blanks. */
int ptu_mlex_eol(ptu_mlex *lx, int commas);
/* Moves past the rest of the current line. */
void ptu_mlex_skip_line(ptu_mlex *lx);
/* Skips empty lines (and whitespace), leaving p at the first character of a non-empty line. */
void ptu_mlex_skip_space(ptu_mlex *lx);
/* The next token on this line (up to blank, comma or newline) into buf; 0 when there is none. */
int ptu_mlex_word(ptu_mlex *lx, char *buf, size_t bufsz, int commas);
/* Parse numbers from the current line (newlines are not crossed when same_line). */
int ptu_mlex_double(ptu_mlex *lx, double *v, int commas, int same_line);
int ptu_mlex_long(ptu_mlex *lx, long *v, int commas, int same_line);
/* Copies the rest of the line (trimmed) into buf and moves to the next line. */
void ptu_mlex_rest(ptu_mlex *lx, char *buf, size_t bufsz);

/* Maps arbitrary positive ids to dense indices 0..n-1 (sorted table, binary search). */
typedef struct {
    long *id;
    int *index;
    int n;
} ptu_midmap;
/* Builds the map from ids[0..n-1] (index = position); fails on a repeated id and sets *dup. */
int ptu_midmap_build(ptu_midmap *m, const long *ids, int n, long *dup);
/* -1 when absent. */
int ptu_midmap_find(const ptu_midmap *m, long id);
void ptu_midmap_free(ptu_midmap *m);

/* A growable array of fixed-size elements, capped so a hostile file cannot exhaust memory. */
typedef struct {
    void *p;
    size_t n, cap, esz, max;
} ptu_mvec;
void ptu_mvec_init(ptu_mvec *v, size_t esz, size_t max);
/* Appends one element; -1 when out of memory or past max. */
int ptu_mvec_push(ptu_mvec *v, const void *elem);
void ptu_mvec_free(ptu_mvec *v);

/* Collected by a tetrahedral reader: node ids and coordinates, element corner ids and the line
 * each element came from (for messages). */
typedef struct {
    ptu_mvec node_id;  /* long */
    ptu_mvec node_xyz; /* double[3] */
    ptu_mvec elem_ids; /* long[4] */
    ptu_mvec elem_line; /* int */
} ptu_tetcollect;
void ptu_tetcollect_init(ptu_tetcollect *c);
void ptu_tetcollect_free(ptu_tetcollect *c);
int ptu_tetcollect_node(ptu_tetcollect *c, long id, const double xyz[3]);
int ptu_tetcollect_elem(ptu_tetcollect *c, const long ids[4], int line);
/* Maps ids to indices and fills out; fmt names the format in messages. */
int ptu_tetcollect_build(ptu_tetcollect *c, pt_tetmesh *out, const char *fmt, char *err, size_t errsz);

/* Triangle soup (ntri x 9 corner coordinates) to an indexed mesh, exact duplicates merged. */
int ptu_mesh_weld(const double *corners, int ntri, pt_surfmesh *out, const char *fmt, char *err, size_t errsz);

/* Reads a whole file; *len gets its size. NULL with err filled on failure. */
char *ptu_mesh_read_file(const char *path, size_t *len, char *err, size_t errsz);

#endif
