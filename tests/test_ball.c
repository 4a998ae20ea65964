// The ball: gripped, released once, free flight matching the analytic
// parabola, ground and target contacts through ODE's collision system.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <json.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "ball.h"
#include "throw_job.h"

// Landing x for a drag-free parabola from (x0, z0) with (vx, vz), ball centre down to radius r.
static double analytic_range(const msyn_ball_report *b, double r, double *flight)
{
    double g = 9.81, vz = b->release_vel[2], z0 = b->release_pos[2] - r;
    double T = (vz + sqrt(vz * vz + 2 * g * z0)) / g;
    *flight = T;
    return b->release_pos[0] + b->release_vel[0] * T;
}

static void ballistic_range_matches_analytic(void **s)
{
    (void)s;
    // three muscle-driven throws, released at peak hand speed along +x
    const double amp[3] = {0.5, 0.9, 1.0};
    for (int k = 0; k < 3; k++) {
        msyn_arm_throw_def d = msyn_default_arm_throw_def();
        d.activation[0] = amp[k];
        d.ball.restitution = 0.0;
        d.settle = 0.05;
        msyn_arm_throw_result r;
        char err[256];
        assert_int_equal(msyn_arm_throw_run(&d, &r, err, sizeof err), 0);
        const msyn_ball_report *b = &r.report;
        assert_int_equal(b->release_count, 1);
        assert_true(b->landed);
        double T, x = analytic_range(b, d.ball.radius, &T);
        print_message("m1 %.1f: release %.3f s at %.3f m/s, %.1f deg; lands %.4f m, analytic %.4f m "
                      "(error %.2f mm), flight %.4f s vs %.4f s\n",
                      amp[k], b->release_time_s, b->release_speed_mps, b->release_angle_deg,
                      b->landing_point[0], x, 1e3 * fabs(b->landing_point[0] - x), b->flight_time_s, T);
        assert_true(b->release_speed_mps > 3.0);
        assert_true(fabs(b->landing_point[0] - x) < 0.01);
        assert_true(fabs(b->landing_point[1]) < 1e-9);
        assert_true(fabs(b->flight_time_s - T) < 0.005);
        assert_true(fabs(b->landing_distance_m - b->landing_point[0]) < 1e-12); // origin 0, +x
        msyn_arm_throw_free(&r);
    }
}

static void released_once_never_through_ground(void **s)
{
    (void)s;
    // bouncy ball, long settle: many ground contacts after one release
    msyn_arm_throw_def d = msyn_default_arm_throw_def();
    d.ball.restitution = 0.7;
    d.settle = 2.0;
    msyn_arm_throw_result r;
    char err[256];
    assert_int_equal(msyn_arm_throw_run(&d, &r, err, sizeof err), 0);
    assert_int_equal(r.report.release_count, 1);
    assert_true(r.report.ground_contacts > 3);
    print_message("bouncing: %ld ground contacts, lowest centre %.4f m (radius 0.11), "
                  "min clearance %.4f m\n",
                  r.report.ground_contacts, r.min_centre_z, r.report.min_clearance_m);
    assert_true(r.min_centre_z > 0.1);
    assert_true(r.report.min_clearance_m > -0.01);
    msyn_arm_throw_free(&r);

    // a hand body of our own, the ball thrown straight down at 20 m/s: it stops
    // on the ground, and a second release is refused
    dInitODE2(0);
    dWorldID w = dWorldCreate();
    dWorldSetGravity(w, 0, 0, -9.81);
    dBodyID hand = dBodyCreate(w);
    dMass m;
    dMassSetSphereTotal(&m, 0.5, 0.05);
    dBodySetMass(hand, &m);
    dBodySetPosition(hand, 0, 0, 1.5);
    dBodySetLinearVel(hand, 0, 0, -20);
    msyn_ball_def bd = msyn_default_ball_def();
    bd.release_time = 0.0;
    bd.restitution = 0.3;
    msyn_ball ball;
    assert_int_equal(msyn_ball_create(&ball, w, hand, &bd, err, sizeof err), 0);
    double lowest = INFINITY;
    for (int i = 0; i < 4000; i++) {
        msyn_ball_step(&ball, i * 1e-3, 1e-3);
        lowest = fmin(lowest, dBodyGetPosition(ball.body)[2]);
        if (i == 10)
            assert_int_equal(msyn_ball_release(&ball, i * 1e-3), MSYN_EINVAL);
    }
    assert_int_equal(ball.report.release_count, 1);
    assert_true(ball.report.landed);
    print_message("20 m/s down: lowest centre %.4f m\n", lowest);
    assert_true(lowest > 0.08);
    assert_true(fabs(dBodyGetPosition(ball.body)[2] - 0.11) < 0.01); // resting on the ground
    msyn_ball_destroy(&ball);
    dWorldDestroy(w);
    dCloseODE();
}

static void lands_on_target_and_reports(void **s)
{
    (void)s;
    msyn_arm_throw_def d = msyn_default_arm_throw_def();
    d.settle = 0.1;
    msyn_arm_throw_result r;
    char err[256];
    assert_int_equal(msyn_arm_throw_run(&d, &r, err, sizeof err), 0);
    double x = r.report.landing_point[0];
    assert_true(isnan(r.report.landing_error_m)); // no target
    msyn_arm_throw_free(&r);
    // a mat (a cylinder, through libccd) 0.2 m short of that point: the ball lands on it
    d.ball.target_distance = x - 0.2;
    assert_int_equal(msyn_arm_throw_run(&d, &r, err, sizeof err), 0);
    assert_true(r.report.landed_on_target);
    print_message("target at %.3f m: lands %.3f m, error %.3f m\n", d.ball.target_distance,
                  r.report.landing_distance_m, r.report.landing_error_m);
    assert_true(r.report.landing_error_m < d.ball.target_radius);
    assert_true(fabs(r.report.landing_error_m - fabs(r.report.landing_distance_m - (x - 0.2))) < 1e-9);
    char path[] = "/tmp/msyn_ball_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    assert_int_equal(msyn_ball_write_report(path, &r.report, err, sizeof err), 0);
    json_object *o = json_object_from_file(path), *v;
    assert_non_null(o);
    const char *keys[] = {"release_time_s", "release_speed_mps", "release_angle_deg",
                          "landing_distance_m", "landing_error_m", "flight_time_s"};
    for (int i = 0; i < 6; i++) {
        assert_true(json_object_object_get_ex(o, keys[i], &v));
        assert_true(json_object_get_type(v) == json_type_double);
    }
    json_object_object_get_ex(o, "flight_time_s", &v);
    assert_true(fabs(json_object_get_double(v) - r.report.flight_time_s) < 1e-9);
    json_object_put(o);
    unlink(path);
    msyn_arm_throw_free(&r);
}

static void bad_definitions(void **s)
{
    (void)s;
    dInitODE2(0);
    dWorldID w = dWorldCreate();
    dBodyID hand = dBodyCreate(w);
    char err[256];
    msyn_ball ball;
    msyn_ball_def d = msyn_default_ball_def();
    d.radius = -1;
    assert_int_equal(msyn_ball_create(&ball, w, hand, &d, err, sizeof err), MSYN_EINVAL);
    d = msyn_default_ball_def();
    d.restitution = 1.5;
    assert_int_equal(msyn_ball_create(&ball, w, hand, &d, err, sizeof err), MSYN_EINVAL);
    d = msyn_default_ball_def();
    d.direction[0] = 0;
    assert_int_equal(msyn_ball_create(&ball, w, hand, &d, err, sizeof err), MSYN_EINVAL);
    msyn_arm_throw_def t = msyn_default_arm_throw_def();
    t.activation[2] = 1.2;
    msyn_arm_throw_result r;
    assert_int_equal(msyn_arm_throw_run(&t, &r, err, sizeof err), MSYN_EINVAL);
    dWorldDestroy(w);
    dCloseODE();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(ballistic_range_matches_analytic),
        cmocka_unit_test(released_once_never_through_ground),
        cmocka_unit_test(lands_on_target_and_reports),
        cmocka_unit_test(bad_definitions),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
