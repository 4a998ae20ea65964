#include "cli.h"
#include "data_path.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int msyn_cli_double(const char *cmd, const char *opt, const char *text, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(text, &end);
    if (!text[0] || *end || errno == ERANGE || !isfinite(v)) {
        fprintf(stderr, "msyn %s: --%s: '%s' is not a finite number\n", cmd, opt, text);
        return -1;
    }
    *out = v;
    return 0;
}

int msyn_cli_doubles(const char *cmd, const char *opt, const char *text, int n, double *out)
{
    const char *p = text;
    for (int i = 0; i < n; i++) {
        char *end;
        errno = 0;
        double v = strtod(p, &end);
        if (end == p || errno == ERANGE || !isfinite(v) || *end != (i + 1 < n ? ',' : '\0')) {
            fprintf(stderr, "msyn %s: --%s: '%s' is not %d finite numbers separated by commas\n",
                    cmd, opt, text, n);
            return -1;
        }
        out[i] = v;
        p = end + 1;
    }
    return 0;
}

int msyn_cli_int(const char *cmd, const char *opt, const char *text, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (!text[0] || *end || errno == ERANGE || v < lo || v > hi) {
        fprintf(stderr, "msyn %s: --%s: '%s' is not an integer in [%ld, %ld]\n", cmd, opt, text, lo,
                hi);
        return -1;
    }
    *out = v;
    return 0;
}

int msyn_cli_mkdir(const char *cmd, const char *dir)
{
    char buf[4096];
    if (strlen(dir) >= sizeof buf) {
        fprintf(stderr, "msyn %s: --out: path too long\n", cmd);
        return -1;
    }
    strcpy(buf, dir);
    for (char *p = buf + 1;; p++) {
        if (*p == '/' || *p == '\0') {
            char c = *p;
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
                fprintf(stderr, "msyn %s: cannot create directory %s: %s\n", cmd, buf,
                        strerror(errno));
                return -1;
            }
            *p = c;
            if (!c)
                break;
        }
    }
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        fprintf(stderr, "msyn %s: %s is not a directory\n", cmd, dir);
        return -1;
    }
    return 0;
}

const char *msyn_cli_path(char *buf, size_t n, const char *dir, const char *name)
{
    snprintf(buf, n, "%s/%s", dir, name);
    return buf;
}

int msyn_cli_bundled(const char *cmd, const char **path, const char *rel, char *buf, size_t n)
{
    if (*path)
        return 0;
    char err[1200];
    if (msyn_data_path(rel, buf, n, err, sizeof err)) {
        fprintf(stderr, "msyn %s: %s\n", cmd, err);
        return MSYN_EXIT_BAD_INPUT;
    }
    *path = buf;
    return 0;
}
