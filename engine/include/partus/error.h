/* Error codes returned (negated) by API calls, and the message buffer convention:
 * functions that can fail for a reason worth reading take (char *err, size_t errsz) and write
 * a one-line, NUL-terminated explanation there (truncated to errsz). */
#ifndef PARTUS_ERROR_H
#define PARTUS_ERROR_H

enum ptt_error {
    PT_OK = 0,
    PT_EINVAL = -1,   /* malformed argument or input */
    PT_ERANGE = -2,   /* value outside its allowed range */
    PT_ENOENT = -3,   /* no such body, parameter, file */
    PT_ECORRUPT = -4, /* snapshot or file failed its integrity check */
    PT_ELAYOUT = -5,  /* snapshot made by a different model layout */
    PT_ENOMEM = -6,
    PT_EIO = -7,
    PT_EFULL = -8,    /* a fixed-capacity input queue is full */
};

/* Human-readable name of an error code ("invalid argument", ...). */
const char *pt_strerror(int code);

#endif
