// Write-then-rename output files: a reader never sees a half-written file, and
// a failed write leaves any previous file untouched.
#ifndef MSYN_ATOMIC_WRITE_H
#define MSYN_ATOMIC_WRITE_H

#include <stddef.h>
#include <stdio.h>

/// An output file being written to a temporary name beside its final path.
typedef struct msyn_atomic_file {
    FILE *fp;
    char path[4096];
    char tmp[4096 + 16];
} msyn_atomic_file;

/// Open path's temporary twin for writing; 0 or MSYN_EIO with a message.
int msyn_atomic_open(msyn_atomic_file *f, const char *path, char *err, size_t err_len);
/// Flush, close and rename onto the final path; on any error remove the temporary.
int msyn_atomic_commit(msyn_atomic_file *f, char *err, size_t err_len);
/// Close and remove the temporary; the final path is untouched.
void msyn_atomic_abort(msyn_atomic_file *f);

#endif
