// Running the msyn command line from a test: `msyn ARGS` run by the shell with
// $D naming the scratch directory (test_dir.h), stdout and stderr kept in
// $D/out.txt and $D/err.txt. The binary is $MSYN, else build/msyn.
#ifndef MSYN_TEST_CLI_H
#define MSYN_TEST_CLI_H

#include <string.h>
#include <sys/wait.h>

#include "test_dir.h"

/// Group setup: the scratch directory, and $D naming it.
// Under the sanitizer builds (make SANITIZE=1 / TSAN=1 test set MSYN_SANITIZED)
// a few end-to-end tests run a reduced workload: the same code paths on less
// data, since ASan and TSan slow them 3 to 15 times.
static inline int test_sanitized(void) { return getenv("MSYN_SANITIZED") != NULL; }

static inline int test_cli_setup(void **state)
{
    if (test_dir_setup(state))
        return -1;
    return setenv("D", test_dir, 1);
}

/// Run msyn with args; its exit status (-1 if it did not exit).
static inline int test_cli_run(const char *args)
{
    const char *msyn = getenv("MSYN") ? getenv("MSYN") : "build/msyn";
    char cmd[16384];
    snprintf(cmd, sizeof cmd, "%s %s > %s/out.txt 2> %s/err.txt", msyn, args, test_dir, test_dir);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/// Whether the last run's stderr contains text (printed when it does not).
static inline int test_cli_stderr_has(const char *text)
{
    char path[sizeof test_dir + 16], buf[8192] = "";
    snprintf(path, sizeof path, "%s/err.txt", test_dir);
    FILE *fp = fopen(path, "r");
    if (fp) {
        buf[fread(buf, 1, sizeof buf - 1, fp)] = '\0';
        fclose(fp);
    }
    if (!strstr(buf, text))
        fprintf(stderr, "stderr was: %s\n", buf);
    return strstr(buf, text) != NULL;
}

#endif
