/* Paths of per-session documents: /api/sessions/<session>/<collection>/<index><ext>. */
#ifndef PARTUSD_API_PATH_H
#define PARTUSD_API_PATH_H

/* 1 when uri is such a path (decimal session and index, no sign or spaces), else 0. */
int pd_api_path(const char *uri, const char *collection, const char *ext, unsigned *session, unsigned *index);

#endif
