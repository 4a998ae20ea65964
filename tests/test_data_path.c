// Bundled data lookup: $MSYN_DATA first, then the source tree's models/data,
// then beside the executable; a miss names the file and every folder tried.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "data_path.h"
#include "errors.h"
#include "test_dir.h"

static void source_tree(void **s)
{
    (void)s;
    unsetenv("MSYN_DATA");
    char path[4096], err[1024], cwd[2048];
    assert_int_equal(msyn_data_path("twin/target.csv", path, sizeof path, err, sizeof err), 0);
    assert_non_null(getcwd(cwd, sizeof cwd));
    char want[4200];
    snprintf(want, sizeof want, "%s/models/data/twin/target.csv", cwd);
    assert_string_equal(path, want);
    // a folder is found like a file
    assert_int_equal(msyn_data_path("cmu", path, sizeof path, err, sizeof err), 0);
}

static void env_first(void **s)
{
    (void)s;
    char file[256];
    snprintf(file, sizeof file, "%s/twin", test_dir);
    assert_int_equal(mkdir(file, 0755), 0);
    snprintf(file, sizeof file, "%s/twin/target.csv", test_dir);
    FILE *fp = fopen(file, "w");
    assert_non_null(fp);
    fclose(fp);
    setenv("MSYN_DATA", test_dir, 1);
    char path[4096], err[1024];
    assert_int_equal(msyn_data_path("twin/target.csv", path, sizeof path, err, sizeof err), 0);
    char real[4096];
    assert_non_null(realpath(file, real));
    assert_string_equal(path, real);
    // what the override lacks still comes from the source tree
    assert_int_equal(msyn_data_path("cmu/124_01.bvh", path, sizeof path, err, sizeof err), 0);
    assert_non_null(strstr(path, "models/data/cmu/124_01.bvh"));
    unsetenv("MSYN_DATA");
}

static void missing(void **s)
{
    (void)s;
    setenv("MSYN_DATA", "/nonexistent/msyn", 1);
    char path[4096], err[1024];
    assert_int_equal(msyn_data_path("no/such.csv", path, sizeof path, err, sizeof err), MSYN_EIO);
    assert_non_null(strstr(err, "no/such.csv"));
    assert_non_null(strstr(err, "/nonexistent/msyn"));
    assert_non_null(strstr(err, "models/data"));
    assert_non_null(strstr(err, "share/msyn"));
    assert_int_equal(msyn_data_path("twin", path, 4, err, sizeof err), MSYN_EIO); // no room
    assert_int_equal(msyn_data_path("", path, sizeof path, err, sizeof err), MSYN_EINVAL);
    unsetenv("MSYN_DATA");
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(source_tree), cmocka_unit_test(env_first),
                                       cmocka_unit_test(missing)};
    return cmocka_run_group_tests(tests, test_dir_setup, test_dir_teardown);
}
