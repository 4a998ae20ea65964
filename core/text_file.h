// Reading a whole text file for a loader: one NUL-terminated buffer, with the
// failures every loader reports the same way (cannot open, read error, binary).
#ifndef MSYN_TEXT_FILE_H
#define MSYN_TEXT_FILE_H

#include <stddef.h>

/// The file's bytes plus a terminating NUL (free it), or NULL with *rc set to
/// MSYN_EIO ("PATH: cannot open: ...") or MSYN_EPARSE (a NUL byte: "not a KIND file").
char *msyn_read_text_file(const char *path, const char *kind, char *err, size_t err_len, int *rc);

#endif
