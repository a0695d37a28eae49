/* Per-session document paths. */
#include "api_path.h"

#include <ctype.h>
#include <stdlib.h>
#include <string.h>

/* Reads a decimal number without sign or spaces; the position after it, or NULL. */
static const char *number(const char *p, unsigned *out)
{
    if (!isdigit((unsigned char)*p)) return NULL;
    char *end;
    unsigned long v = strtoul(p, &end, 10);
    if (v > 0xffffffffUL || end - p > 10) return NULL;
    *out = (unsigned)v;
    return end;
}

int pd_api_path(const char *uri, const char *collection, const char *ext, unsigned *session, unsigned *index)
{
    static const char head[] = "/api/sessions/";
    const char *p = strncmp(uri, head, strlen(head)) == 0 ? number(uri + strlen(head), session) : NULL;
    size_t n = strlen(collection);
    if (!p || p[0] != '/' || strncmp(p + 1, collection, n) != 0 || p[1 + n] != '/') return 0;
    p = number(p + n + 2, index);
    return p && strcmp(p, ext) == 0;
}
