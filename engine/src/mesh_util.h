/* Shared by the mesh readers: error formatting and a line-oriented tokenizer that knows
 * which line it is on, so every message can name it. */
#ifndef PARTUS_MESH_UTIL_H
#define PARTUS_MESH_UTIL_H

#include <stddef.h>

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

/* Reads a whole file; *len gets its size. NULL with err filled on failure. */
char *ptu_mesh_read_file(const char *path, size_t *len, char *err, size_t errsz);

#endif
