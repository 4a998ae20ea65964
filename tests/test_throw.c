// msyn throw: the twin's throw with a ball on the skeleton, released once; a
// throw adapted to a 2 m target lands within 10 cm; bad input exits 2 and
// writes nothing.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <json.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "skel_throw.h"

static char dir[] = "/tmp/msyn_throw_XXXXXX";
static const char *msyn;

static int run(const char *args)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "%s %s 2> %s/err.txt > %s/out.txt", msyn, args, dir, dir);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int exists(const char *name)
{
    char p[512];
    struct stat sb;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return stat(p, &sb) == 0;
}

static void recorded_throw_releases_once(void **s)
{
    (void)s;
    static msyn_skel_throw st;
    static msyn_skel_throw_result r;
    char err[256];
    assert_int_equal(msyn_skel_throw_init(&st, err, sizeof err), 0);
    assert_int_equal(msyn_skel_throw_eval(&st, NULL, -1.0, 0.0, &r), 0);
    const msyn_ball_report *b = &r.report;
    print_message("recorded throw: release %.3f s at %.2f m/s, %.1f deg; lands %.3f m ahead, "
                  "flight %.3f s, min clearance %.4f m\n", b->release_time_s, b->release_speed_mps,
                  b->release_angle_deg, b->landing_distance_m, b->flight_time_s, b->min_clearance_m);
    assert_int_equal(b->release_count, 1);
    assert_true(b->landed);
    assert_true(b->landing_distance_m > 0.5);
    assert_true(b->min_clearance_m > -0.01);
    // drag-free flight: the landing point is the parabola's from the release state
    double g = 9.81, vz = b->release_vel[2], z0 = b->release_pos[2] - 0.11;
    double T = (vz + sqrt(vz * vz + 2 * g * z0)) / g;
    assert_true(hypot(b->release_pos[0] + b->release_vel[0] * T - b->landing_point[0],
                      b->release_pos[1] + b->release_vel[1] * T - b->landing_point[1]) < 0.01);
    msyn_skel_throw_free(&st);
}

static void adapted_throw_hits_2m(void **s)
{
    (void)s;
    assert_int_equal(run("throw --from-twin --target-distance 2 --frames --out $D/t2"), 0);
    char p[512];
    snprintf(p, sizeof p, "%s/t2/report.json", dir);
    json_object *o = json_object_from_file(p), *v, *t;
    assert_non_null(o);
    assert_true(json_object_object_get_ex(o, "landing_error_m", &v));
    double e = json_object_get_double(v);
    assert_true(json_object_object_get_ex(o, "release_time_s", &v));
    double tr = json_object_get_double(v);
    assert_true(json_object_object_get_ex(o, "hit", &v) && json_object_get_boolean(v));
    assert_true(json_object_object_get_ex(o, "released", &v) && json_object_get_int(v) == 1);
    assert_true(json_object_object_get_ex(o, "targets", &t) && json_object_array_length(t) == 1);
    print_message("2 m target: landing error %.3f m, release %.3f s\n", e, tr);
    assert_true(e < 0.1);
    json_object_put(o);
    assert_true(exists("t2/C_adapted_2m.csv") && exists("t2/C_recorded.csv") &&
                exists("t2/ball_path_2m.csv") && exists("t2/throws.png") &&
                exists("t2/strip.png") && exists("t2/frames/frame_000.png"));
}

static void bad_input(void **s)
{
    (void)s;
    const char *cases[] = {"throw --target-distance -1 --out $D/bad", "throw --target-distance abc --out $D/bad",
                           "throw --restitution 2 --out $D/bad", "throw --target-distance 1,2,3,4,5 --out $D/bad",
                           "throw --release-time 9 --out $D/bad", "throw --target-distance 2 --release-time 1 --out $D/bad",
                           "throw --target-distance 2",
                           "throw --bogus --out $D/bad"};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int rc = run(cases[i]);
        if (rc != 2)
            print_error("'%s' exited %d\n", cases[i], rc);
        assert_int_equal(rc, 2);
        assert_false(exists("bad"));
    }
}

static int setup(void **s)
{
    (void)s;
    msyn = getenv("MSYN");
    if (!msyn || !mkdtemp(dir))
        return -1;
    setenv("D", dir, 1); // the twin reads models/data: run from the repository
    return 0;
}

static int teardown(void **s)
{
    (void)s;
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd) == 0 ? 0 : -1;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(recorded_throw_releases_once),
        cmocka_unit_test(adapted_throw_hits_2m),
        cmocka_unit_test(bad_input),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
