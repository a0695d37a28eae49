/* Queued text messages: replies and events travelling from a sim thread to the network thread,
 * and from the network thread to one client. The text sits after LWS_PRE bytes of headroom. */
#ifndef PARTUSD_MSG_H
#define PARTUSD_MSG_H

#include <stddef.h>
#include <stdint.h>

typedef struct pd_msg {
    struct pd_msg *next;
    uint64_t conn;       /* destination connection id; 0 = every subscriber of the session */
    int record_kind;     /* how the session recording files it (record.h), 0 = not recorded */
    size_t len;
    unsigned char *buf;  /* LWS_PRE + len + 1 bytes; the text starts at buf + LWS_PRE */
} pd_msg;

typedef struct { pd_msg *head, *tail; int n; } pd_msgq;

/* Copies text; takes nothing. NULL when out of memory. */
pd_msg *pd_msg_new(uint64_t conn, const char *text, size_t len);
/* Same, freeing the malloc'd text. */
pd_msg *pd_msg_take(uint64_t conn, char *text);
const char *pd_msg_text(const pd_msg *m);
void pd_msg_free(pd_msg *m);

void pd_msgq_push(pd_msgq *q, pd_msg *m);
pd_msg *pd_msgq_pop(pd_msgq *q);
void pd_msgq_clear(pd_msgq *q);

#endif
