// A folder's files as one byte string, and back: how a job's outputs travel
// from the worker (thread or MPI rank) that made them to the one that writes
// them. Format, per file in name order: the name, a NUL, the length as 8
// little-endian bytes, the contents. Only regular files directly in the
// folder; names may not contain '/'.
#ifndef MSYN_FILE_BUNDLE_H
#define MSYN_FILE_BUNDLE_H

#include <stddef.h>

/// A growing byte string.
typedef struct msyn_bytes {
    unsigned char *data;
    size_t len, cap;
} msyn_bytes;

/// Append n bytes; 0 or MSYN_ENOMEM.
int msyn_bytes_append(msyn_bytes *b, const void *p, size_t n);
/// Append one file named name with n bytes of contents.
int msyn_bundle_add(msyn_bytes *b, const char *name, const void *p, size_t n);
/// Append every regular file of dir (sorted by name); 0 or MSYN_EIO/MSYN_ENOMEM with a message.
int msyn_bundle_add_dir(msyn_bytes *b, const char *dir, char *err, size_t err_len);
/// Free the bytes.
void msyn_bytes_free(msyn_bytes *b);

/// Call fn for every file of a bundle in order; stops at fn's non-zero value.
/// MSYN_EINVAL if the bundle is malformed.
int msyn_bundle_each(const unsigned char *p, size_t n,
                     int (*fn)(void *ctx, const char *name, const unsigned char *data, size_t len),
                     void *ctx);
/// The contents of the file called name in a bundle, or NULL.
const unsigned char *msyn_bundle_find(const unsigned char *p, size_t n, const char *name,
                                      size_t *len);
/// Write every file of a bundle into dir (made if missing), each atomically,
/// in bundle order except that a file named last (if non-null) goes last.
int msyn_bundle_write(const unsigned char *p, size_t n, const char *dir, const char *last,
                      char *err, size_t err_len);

#endif
