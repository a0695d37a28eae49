/* Session recordings: every wire message a session sends and every command it receives, with
 * its time. File layout: "PTREC1\n\0", then records of
 *   u8 kind, 3 zero bytes, u32 length, f64 seconds since the recording started, length bytes.
 * Kinds: PD_REC_FRAME (one binary frame message), PD_REC_PUSH (scene or event text),
 * PD_REC_COMMAND (a request as received), PD_REC_REPLY (the reply sent). */
#ifndef PARTUSD_RECORD_H
#define PARTUSD_RECORD_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

enum { PD_REC_FRAME = 1, PD_REC_PUSH = 2, PD_REC_COMMAND = 3, PD_REC_REPLY = 4 };
#define PD_REC_MAX 0x4000000u /* bytes of one record */

typedef struct pd_record {
    FILE *f;
    char path[1024];
    double t0;
    uint64_t records, bytes;
} pd_record;

pd_record *pd_record_open(const char *dir, unsigned session, double now, char *err, size_t errsz);
void pd_record_put(pd_record *r, int kind, double now, const void *data, size_t len);
void pd_record_close(pd_record *r);

/* Reading: 1 = a record (data malloc'd, caller frees), 0 = end, -1 = damaged file. */
int pd_record_next(FILE *f, int *kind, double *t, unsigned char **data, size_t *len);
/* Opens a recording and checks its magic. NULL with err. */
FILE *pd_record_open_read(const char *path, char *err, size_t errsz);

#endif
