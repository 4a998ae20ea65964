// A scratch directory for a test program: made by the cmocka group setup,
// removed with everything in it by the teardown.
#ifndef MSYN_TEST_DIR_H
#define MSYN_TEST_DIR_H

#include <stdio.h>
#include <stdlib.h>

static char test_dir[] = "/tmp/msyn_test_XXXXXX";

static int test_dir_setup(void **state)
{
    (void)state;
    return mkdtemp(test_dir) ? 0 : -1;
}

static int test_dir_teardown(void **state)
{
    (void)state;
    char cmd[sizeof test_dir + 16];
    snprintf(cmd, sizeof cmd, "rm -rf %s", test_dir);
    return system(cmd) == 0 ? 0 : -1;
}

#endif
