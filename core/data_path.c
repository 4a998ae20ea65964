#include "data_path.h"
#include "errors.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef MSYN_DATADIR
#define MSYN_DATADIR "/usr/local/share/msyn"
#endif

// Folder of the running executable into dir (no trailing slash); 0 if unknown.
static int exe_dir(char *dir, size_t n)
{
    ssize_t len = readlink("/proc/self/exe", dir, n - 1);
    if (len <= 0 || (size_t)len >= n - 1)
        return 0;
    dir[len] = '\0';
    char *slash = strrchr(dir, '/');
    if (!slash)
        return 0;
    *slash = '\0';
    return 1;
}

// out = base/rel if that file is readable.
static int try_in(const char *base, const char *rel, char *out, size_t n)
{
    int len = snprintf(out, n, "%s/%s", base, rel);
    return len > 0 && (size_t)len < n && access(out, R_OK) == 0;
}

int msyn_data_path(const char *rel, char *out, size_t n, char *err, size_t err_len)
{
    if (!rel || !rel[0] || !out || n < 2)
        return msyn_fail(err, err_len, MSYN_EINVAL, "data path: no name or no room");
    char bases[5][4096];
    int n_bases = 0;
    const char *env = getenv("MSYN_DATA");
    if (env && env[0])
        snprintf(bases[n_bases++], sizeof bases[0], "%s", env);
    snprintf(bases[n_bases++], sizeof bases[0], "models/data");
    char dir[4000];
    if (exe_dir(dir, sizeof dir)) {
        snprintf(bases[n_bases++], sizeof bases[0], "%s/../models/data", dir);
        snprintf(bases[n_bases++], sizeof bases[0], "%s/../share/msyn", dir);
    }
    snprintf(bases[n_bases++], sizeof bases[0], "%s", MSYN_DATADIR);
    for (int i = 0; i < n_bases; i++)
        if (try_in(bases[i], rel, out, n)) {
            char *canon = realpath(out, NULL); // "bin/../share" read as "share"
            if (canon && strlen(canon) < n)
                strcpy(out, canon);
            free(canon);
            return 0;
        }
    char tried[1024] = "";
    for (int i = 0; i < n_bases; i++) {
        size_t used = strlen(tried);
        snprintf(tried + used, sizeof tried - used, "%s%s", i ? ", " : "", bases[i]);
    }
    return msyn_fail(err, err_len, MSYN_EIO,
                     "%s: bundled data not found (looked in %s; set MSYN_DATA to its folder)",
                     rel, tried);
}
