#include "atomic_write.h"
#include "errors.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

int msyn_atomic_open(msyn_atomic_file *f, const char *path, char *err, size_t n)
{
    f->fp = NULL;
    if (strlen(path) >= sizeof f->path)
        return msyn_fail(err, n, MSYN_EIO, "%s: path too long", path);
    strcpy(f->path, path);
    snprintf(f->tmp, sizeof f->tmp, "%s.tmp%ld", path, (long)getpid());
    f->fp = fopen(f->tmp, "w");
    if (!f->fp)
        return msyn_fail(err, n, MSYN_EIO, "%s: cannot write: %s", path, strerror(errno));
    return 0;
}

int msyn_atomic_commit(msyn_atomic_file *f, char *err, size_t n)
{
    if (!f->fp)
        return msyn_fail(err, n, MSYN_EIO, "%s: not open", f->path);
    int bad = ferror(f->fp);
    bad |= fclose(f->fp) != 0;
    f->fp = NULL;
    if (bad || rename(f->tmp, f->path) != 0) {
        int e = errno;
        remove(f->tmp);
        return msyn_fail(err, n, MSYN_EIO, "%s: write failed: %s", f->path, strerror(e));
    }
    return 0;
}

void msyn_atomic_abort(msyn_atomic_file *f)
{
    if (f->fp)
        fclose(f->fp);
    f->fp = NULL;
    remove(f->tmp);
}
