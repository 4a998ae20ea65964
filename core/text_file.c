#include "text_file.h"
#include "errors.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

char *msyn_read_text_file(const char *path, const char *kind, char *err, size_t n, int *rc)
{
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        *rc = msyn_fail(err, n, MSYN_EIO, "%s: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    size_t cap = 1 << 16, len = 0;
    char *buf = malloc(cap);
    for (size_t got; buf && (got = fread(buf + len, 1, cap - len - 1, fp)) > 0;) {
        len += got;
        if (cap - len < 2) {
            char *nb = realloc(buf, cap *= 2);
            if (!nb)
                free(buf);
            buf = nb;
        }
    }
    int bad = ferror(fp);
    fclose(fp);
    if (!buf || bad) {
        free(buf);
        *rc = msyn_fail(err, n, MSYN_EIO, "%s: read failed", path);
        return NULL;
    }
    buf[len] = '\0';
    if (memchr(buf, '\0', len)) {
        free(buf);
        *rc = msyn_fail(err, n, MSYN_EPARSE, "%s: binary data (NUL byte), not a %s file", path, kind);
        return NULL;
    }
    *rc = 0;
    return buf;
}
