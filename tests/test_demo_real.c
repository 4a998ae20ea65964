// msyn demo --real end to end on the bundled box lift: target.csv and
// kinematics.csv from the markers, the box's window from its markers, C(t)
// aligned with the motion (no throws averaged), the load's mass calibrated in
// its bounds, the three stages reported. Skipped under the sanitizers (a
// whole multi-pass pipeline on 5.8 s of motion; the pieces have tests of
// their own that run there).
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <json.h>
#include <math.h>
#include <unistd.h>

#include "test_cli.h"

static void box_lift(void **s)
{
    (void)s;
    if (test_sanitized())
        skip();
    assert_int_equal(test_cli_run("demo --real --out $D/real"), 0);
    char path[600];
    const char *files[] = {"target.csv", "kinematics.csv", "angles_adapted.png", "C_init.csv"};
    for (int i = 0; i < 4; i++) {
        snprintf(path, sizeof path, "%s/real/%s", test_dir, files[i]);
        assert_int_equal(access(path, F_OK), 0);
    }
    snprintf(path, sizeof path, "%s/real/report.json", test_dir);
    json_object *r = json_object_from_file(path), *v;
    assert_non_null(r);
    assert_true(json_object_object_get_ex(r, "load", &v));
    json_object *w = json_object_object_get(v, "window_s");
    assert_true(fabs(json_object_get_double(json_object_array_get_idx(w, 0)) - 1.54) < 0.015);
    assert_true(fabs(json_object_get_double(json_object_array_get_idx(w, 1)) - 4.17) < 0.015);
    double m = json_object_get_double(json_object_object_get(v, "mass_kg"));
    assert_true(m >= 0.2 && m <= 5.0);
    assert_true(json_object_object_get_ex(r, "extraction", &v));
    assert_int_equal(json_object_get_int(json_object_object_get(v, "throws_found")), 0);
    assert_true(json_object_object_get_ex(r, "stages", &v));
    assert_int_equal(json_object_array_length(v), 3);
    json_object_put(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(box_lift)};
    return cmocka_run_group_tests(tests, test_cli_setup, test_dir_teardown);
}
