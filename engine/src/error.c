#include "partus/error.h"

const char *pt_strerror(int code)
{
    switch (code) {
    case PT_OK: return "ok";
    case PT_EINVAL: return "invalid argument";
    case PT_ERANGE: return "value out of range";
    case PT_ENOENT: return "no such item";
    case PT_ECORRUPT: return "corrupt data";
    case PT_ELAYOUT: return "made by a model of another layout";
    case PT_ENOMEM: return "out of memory";
    case PT_EIO: return "input/output error";
    case PT_EFULL: return "queue full";
    default: return "unknown error";
    }
}
