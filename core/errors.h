// Error codes shared by every msyn call: 0 on success, a negative MSYN_E* code
// on failure; details go to a caller-supplied message buffer where one is taken.
#ifndef MSYN_ERRORS_H
#define MSYN_ERRORS_H

#include <stddef.h>

#include "export.h"

MSYN_BEGIN_DECLS

/// Negative return codes of msyn calls.
enum {
    MSYN_OK = 0,
    MSYN_EINVAL = -1,    ///< an argument or field is out of its bounds
    MSYN_ENOMEM = -2,    ///< allocation failed
    MSYN_EIO = -3,       ///< a file could not be read or written
    MSYN_EPARSE = -4,    ///< a file is malformed (message names line and column)
    MSYN_EDIVERGED = -5, ///< a simulation produced NaN/Inf or exceeded a bound
    MSYN_EOPTIM = -6     ///< the optimizer failed
};

/// Text for an MSYN_E* code.
const char *msyn_strerror(int code);

/// printf into err[0..n) if err is non-null; returns code (for `return msyn_fail(...)`).
int msyn_fail(char *err, size_t n, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

MSYN_END_DECLS

#endif
