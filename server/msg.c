#include "msg.h"

#include <libwebsockets.h>
#include <stdlib.h>
#include <string.h>

pd_msg *pd_msg_new(uint64_t conn, const char *text, size_t len)
{
    pd_msg *m = malloc(sizeof *m);
    unsigned char *buf = malloc(LWS_PRE + len + 1);
    if (!m || !buf) {
        free(m);
        free(buf);
        return NULL;
    }
    memcpy(buf + LWS_PRE, text, len);
    buf[LWS_PRE + len] = 0;
    *m = (pd_msg){.conn = conn, .len = len, .buf = buf};
    return m;
}

pd_msg *pd_msg_take(uint64_t conn, char *text)
{
    if (!text) return NULL;
    pd_msg *m = pd_msg_new(conn, text, strlen(text));
    free(text);
    return m;
}

const char *pd_msg_text(const pd_msg *m) { return (const char *)m->buf + LWS_PRE; }

void pd_msg_free(pd_msg *m)
{
    if (!m) return;
    free(m->buf);
    free(m);
}

void pd_msgq_push(pd_msgq *q, pd_msg *m)
{
    if (!m) return;
    m->next = NULL;
    if (q->tail) q->tail->next = m;
    else q->head = m;
    q->tail = m;
    q->n++;
}

pd_msg *pd_msgq_pop(pd_msgq *q)
{
    pd_msg *m = q->head;
    if (!m) return NULL;
    q->head = m->next;
    if (!q->head) q->tail = NULL;
    q->n--;
    return m;
}

void pd_msgq_clear(pd_msgq *q)
{
    for (pd_msg *m; (m = pd_msgq_pop(q));) pd_msg_free(m);
}
