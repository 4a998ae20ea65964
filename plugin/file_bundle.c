#include "file_bundle.h"
#include "atomic_write.h"
#include "errors.h"

#include <dirent.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int msyn_bytes_append(msyn_bytes *b, const void *p, size_t n)
{
    if (b->len + n > b->cap) {
        size_t cap = b->cap ? b->cap : 4096;
        while (cap < b->len + n)
            cap *= 2;
        unsigned char *d = realloc(b->data, cap);
        if (!d)
            return MSYN_ENOMEM;
        b->data = d, b->cap = cap;
    }
    if (n)
        memcpy(b->data + b->len, p, n);
    b->len += n;
    return 0;
}

int msyn_bundle_add(msyn_bytes *b, const char *name, const void *p, size_t n)
{
    unsigned char len[8];
    for (int i = 0; i < 8; i++)
        len[i] = (unsigned char)((uint64_t)n >> (8 * i));
    int rc = msyn_bytes_append(b, name, strlen(name) + 1);
    if (!rc)
        rc = msyn_bytes_append(b, len, 8);
    return rc ? rc : msyn_bytes_append(b, p, n);
}

void msyn_bytes_free(msyn_bytes *b)
{
    free(b->data);
    memset(b, 0, sizeof *b);
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

// One file's contents appended under its name.
static int add_file(msyn_bytes *b, const char *dir, const char *name, char *err, size_t n)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return msyn_fail(err, n, MSYN_EIO, "%s: cannot read: %s", path, strerror(errno));
    msyn_bytes data = {0};
    unsigned char buf[65536];
    size_t got;
    int rc = 0;
    while (!rc && (got = fread(buf, 1, sizeof buf, fp)) > 0)
        rc = msyn_bytes_append(&data, buf, got);
    if (ferror(fp))
        rc = msyn_fail(err, n, MSYN_EIO, "%s: read failed", path);
    fclose(fp);
    if (!rc && msyn_bundle_add(b, name, data.data, data.len))
        rc = MSYN_ENOMEM;
    if (rc == MSYN_ENOMEM)
        msyn_fail(err, n, rc, "%s: out of memory", path);
    msyn_bytes_free(&data);
    return rc;
}

int msyn_bundle_add_dir(msyn_bytes *b, const char *dir, char *err, size_t n)
{
    DIR *d = opendir(dir);
    if (!d)
        return msyn_fail(err, n, MSYN_EIO, "%s: cannot open: %s", dir, strerror(errno));
    char **names = NULL;
    size_t count = 0, cap = 0;
    int rc = 0;
    for (struct dirent *e; !rc && (e = readdir(d));) {
        char path[4096];
        struct stat st;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (stat(path, &st) || !S_ISREG(st.st_mode))
            continue;
        if (count == cap) {
            char **m = realloc(names, sizeof *names * (cap = cap ? 2 * cap : 16));
            if (!m) {
                rc = MSYN_ENOMEM;
                break;
            }
            names = m;
        }
        if (!(names[count] = strdup(e->d_name)))
            rc = MSYN_ENOMEM;
        else
            count++;
    }
    closedir(d);
    if (rc)
        msyn_fail(err, n, rc, "%s: out of memory", dir);
    if (count)
        qsort(names, count, sizeof *names, by_name);
    for (size_t i = 0; i < count && !rc; i++)
        rc = add_file(b, dir, names[i], err, n);
    for (size_t i = 0; i < count; i++)
        free(names[i]);
    free(names);
    return rc;
}

int msyn_bundle_each(const unsigned char *p, size_t n,
                     int (*fn)(void *, const char *, const unsigned char *, size_t), void *ctx)
{
    size_t at = 0;
    while (at < n) {
        const unsigned char *z = memchr(p + at, 0, n - at);
        if (!z || (size_t)(z - p) + 9 > n)
            return MSYN_EINVAL;
        const char *name = (const char *)p + at;
        uint64_t len = 0;
        for (int i = 0; i < 8; i++)
            len |= (uint64_t)z[1 + i] << (8 * i);
        size_t data = (size_t)(z - p) + 9;
        if (len > n - data || !name[0] || strchr(name, '/'))
            return MSYN_EINVAL;
        int rc = fn(ctx, name, p + data, (size_t)len);
        if (rc)
            return rc;
        at = data + (size_t)len;
    }
    return 0;
}

typedef struct finder {
    const char *name;
    const unsigned char *data;
    size_t len;
} finder;

static int find_one(void *ctx, const char *name, const unsigned char *data, size_t len)
{
    finder *f = ctx;
    if (strcmp(name, f->name))
        return 0;
    f->data = data, f->len = len;
    return 1;
}

const unsigned char *msyn_bundle_find(const unsigned char *p, size_t n, const char *name,
                                      size_t *len)
{
    finder f = {.name = name};
    if (msyn_bundle_each(p, n, find_one, &f) != 1)
        return NULL;
    if (len)
        *len = f.len;
    return f.data;
}

typedef struct writer {
    const char *dir, *last;
    int pass; // 0: every file but last, 1: last only
    char *err;
    size_t n;
} writer;

static int write_one(void *ctx, const char *name, const unsigned char *data, size_t len)
{
    writer *w = ctx;
    int is_last = w->last && !strcmp(name, w->last);
    if (is_last != w->pass)
        return 0;
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", w->dir, name);
    msyn_atomic_file f;
    int rc = msyn_atomic_open(&f, path, w->err, w->n);
    if (rc)
        return rc;
    if (len && fwrite(data, 1, len, f.fp) != len) {
        msyn_atomic_abort(&f);
        return msyn_fail(w->err, w->n, MSYN_EIO, "%s: write failed", path);
    }
    return msyn_atomic_commit(&f, w->err, w->n);
}

int msyn_bundle_write(const unsigned char *p, size_t n, const char *dir, const char *last,
                      char *err, size_t err_len)
{
    if (mkdir(dir, 0777) && errno != EEXIST)
        return msyn_fail(err, err_len, MSYN_EIO, "%s: cannot create: %s", dir, strerror(errno));
    writer w = {.dir = dir, .last = last, .err = err, .n = err_len};
    int rc = msyn_bundle_each(p, n, write_one, &w);
    if (rc == MSYN_EINVAL)
        return msyn_fail(err, err_len, rc, "%s: malformed bundle", dir);
    w.pass = 1;
    return rc ? rc : msyn_bundle_each(p, n, write_one, &w);
}
