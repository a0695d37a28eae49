/* The loaders' error convention in one place: write a message into (err, errsz) and return a
 * code, so that a failing branch reads `return ptu_fail(err, errsz, PT_EINVAL, "...", ...);`. */
#ifndef PARTUS_FAIL_H
#define PARTUS_FAIL_H

#include <stddef.h>

int ptu_fail(char *err, size_t errsz, int code, const char *fmt, ...) __attribute__((format(printf, 4, 5)));

#endif
