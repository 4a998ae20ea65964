#include "errors.h"

#include <stdarg.h>
#include <stdio.h>

const char *msyn_strerror(int code)
{
    switch (code) {
    case MSYN_OK: return "success";
    case MSYN_EINVAL: return "invalid argument";
    case MSYN_ENOMEM: return "out of memory";
    case MSYN_EIO: return "input/output error";
    case MSYN_EPARSE: return "malformed input";
    case MSYN_EDIVERGED: return "simulation diverged";
    case MSYN_EOPTIM: return "optimizer failed";
    default: return "unknown error";
    }
}

int msyn_fail(char *err, size_t n, int code, const char *fmt, ...)
{
    if (err && n > 0) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, n, fmt, ap);
        va_end(ap);
    }
    return code;
}
