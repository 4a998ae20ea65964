// Characters in a host's world: the twin's recorded throw, stepped by the
// host, lands where the same throw lands in msyn's own world (the offline
// throw of skel_throw), in a z-up world and in a y-up world at another place
// and heading (the landing the same in the character's frame, mapped by its
// transform in the world's), with two characters sharing one world, and bad
// definitions refused with a message naming the field.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "character.h"
#include "rotation.h"
#include "skel_throw.h"
#include "twin.h"
#include "twin_throw.h"

typedef struct fixture {
    msyn_twin tw;
    msyn_character_motion motion;
    msyn_ball_def ball;        ///< the offline throw's: direction, origin, grip
    double release;            ///< its recorded release time
    double landing[3];         ///< where it lands offline (its frame is the world's)
} fixture;

static fixture fx;

static int setup(void **state)
{
    (void)state;
    char err[256];
    msyn_twin_def td = msyn_default_twin_def();
    if (msyn_twin_make(&td, &fx.tw, err, sizeof err))
        return -1;
    if (msyn_character_motion_twin(&fx.motion, &fx.tw, err, sizeof err))
        return -1;
    static msyn_skel_throw s;
    if (msyn_skel_throw_init_twin(&s, err, sizeof err))
        return -1;
    fx.ball = s.ball_def;
    fx.release = s.release0;
    static msyn_skel_throw_result r;
    if (msyn_skel_throw_eval(&s, NULL, fx.release, 0, &r) || !r.report.landed)
        return -1;
    memcpy(fx.landing, r.report.landing_point, sizeof fx.landing);
    msyn_skel_throw_free(&s);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    msyn_character_motion_free(&fx.motion);
    msyn_twin_free(&fx.tw);
    return 0;
}

static msyn_character_def twin_def(dWorldID w, dSpaceID space)
{
    msyn_character_def d = msyn_default_character_def();
    d.world = w, d.space = space;
    msyn_character_def_set_motion(&d, &fx.motion);
    d.hold_ball = 1;
    d.ball = fx.ball;
    d.ball.release_time = fx.release;
    return d;
}

// A host world with gravity along -up and a ground plane through the origin.
typedef struct host {
    dWorldID world;
    dSpaceID space;
} host;

static host host_make(const double up[3])
{
    host h = {dWorldCreate(), dHashSpaceCreate(0)};
    dWorldSetGravity(h.world, -9.81 * up[0], -9.81 * up[1], -9.81 * up[2]);
    dCreatePlane(h.space, up[0], up[1], up[2], 0);
    return h;
}

static void host_free(host *h)
{
    dSpaceDestroy(h->space);
    dWorldDestroy(h->world);
}

// Step every character until each ball has landed (or 5 s); the worst stop violation.
static double run(host *h, msyn_character **c, int n)
{
    char err[256];
    double worst = 0;
    for (int step = 0; step < 2500; step++) {
        int flying = 0;
        for (int i = 0; i < n; i++) {
            assert_int_equal(msyn_character_before_step(c[i], 0.002, err, sizeof err), 0);
            flying |= !c[i]->ball.report.landed;
        }
        if (!flying)
            break;
        dSpaceCollide(h->space, NULL, msyn_character_near_callback);
        dWorldStep(h->world, 0.002);
        for (int i = 0; i < n; i++) {
            assert_int_equal(msyn_character_after_step(c[i], err, sizeof err), 0);
            double v = msyn_character_stop_violation(c[i]);
            worst = v > worst ? v : worst;
        }
    }
    return worst;
}

static void z_up_matches_offline(void **s)
{
    (void)s;
    const double up[3] = {0, 0, 1};
    host h = host_make(up);
    msyn_character_def d = twin_def(h.world, h.space);
    d.predictive_stops = 0; // ODE's stops alone, as offline
    // spawned where the offline throw starts: the same frame as the world's
    d.position[0] = fx.tw.kinematics[0], d.position[1] = fx.tw.kinematics[1];
    char err[256];
    msyn_character *c = msyn_character_create(&d, err, sizeof err);
    assert_non_null(c);
    assert_int_equal(c->skeleton->has_frame, 0);
    run(&h, &c, 1);
    const msyn_ball_report *r = &c->ball.report;
    assert_true(r->landed);
    double e = hypot(r->landing_point[0] - fx.landing[0], r->landing_point[1] - fx.landing[1]);
    print_message("z-up host world: lands %.4f m from the offline throw's landing (%.3f, %.3f)\n",
                  e, fx.landing[0], fx.landing[1]);
    assert_true(e < 1e-3);
    for (int k = 0; k < 3; k++)
        assert_true(fabs(r->landing_point_world[k] - r->landing_point[k]) < 1e-12);
    msyn_character_destroy(c);
    host_free(&h);
}

// The default: joints stopped at their stops. ODE's stops alone let the elbow
// pass its -5 deg stop by 1.77 deg at 0.9 s (dWorldStep) or 2.2 deg (QuickStep).
static void predictive_stops_hold(void **s)
{
    (void)s;
    const double up[3] = {0, 0, 1};
    for (int quick = 0; quick < 2; quick++) {
        host h = host_make(up);
        msyn_character_def d = twin_def(h.world, h.space);
        d.stepper = quick ? MSYN_STEPPER_QUICKSTEP : MSYN_STEPPER_STEP;
        d.position[0] = fx.tw.kinematics[0], d.position[1] = fx.tw.kinematics[1];
        char err[256];
        msyn_character *c = msyn_character_create(&d, err, sizeof err);
        assert_non_null(c);
        double worst = 0;
        for (int step = 0; step < 1000; step++) {
            assert_int_equal(msyn_character_before_step(c, 0.002, err, sizeof err), 0);
            dSpaceCollide(h.space, NULL, msyn_character_near_callback);
            if (quick)
                dWorldQuickStep(h.world, 0.002);
            else
                dWorldStep(h.world, 0.002);
            assert_int_equal(msyn_character_after_step(c, err, sizeof err), 0);
            double v = msyn_character_stop_violation(c);
            worst = v > worst ? v : worst;
        }
        const msyn_ball_report *r = &c->ball.report;
        double e = hypot(r->landing_point[0] - fx.landing[0], r->landing_point[1] - fx.landing[1]);
        print_message("%s: worst stop violation %.3f deg; lands %.4f m from the offline landing\n",
                      quick ? "QuickStep(20)" : "dWorldStep", worst * 180 / M_PI, e);
        assert_true(r->landed);
        assert_true(worst * 180 / M_PI < (quick ? 0.5 : 0.05));
        assert_true(e < (quick ? 0.1 : 0.02)); // QuickStep moves the throw by ~1 deg RMS
        msyn_character_destroy(c);
        host_free(&h);
    }
}

static void y_up_two_characters(void **s)
{
    (void)s;
    const double up[3] = {0, 1, 0};
    host h = host_make(up);
    msyn_character_def d = twin_def(h.world, h.space);
    d.predictive_stops = 0; // as offline
    d.up[0] = 0, d.up[1] = 1, d.up[2] = 0;
    char err[256];
    msyn_character *c[2];
    const double heading[2] = {0.7, -2.0}, where[2][3] = {{3, 0, -2}, {-4, 0, 5}};
    for (int i = 0; i < 2; i++) {
        d.heading = heading[i];
        memcpy(d.position, where[i], sizeof d.position);
        c[i] = msyn_character_create(&d, err, sizeof err);
        assert_non_null(c[i]);
    }
    double worst = run(&h, c, 2);
    print_message("y-up world, two characters: worst stop violation %.3f deg\n",
                  worst * 180 / M_PI);
    for (int i = 0; i < 2; i++) {
        const msyn_ball_report *r = &c[i]->ball.report;
        assert_true(r->landed);
        // the same landing in the character's frame (its origin is the motion's start)
        double x0 = fx.tw.kinematics[0], y0 = fx.tw.kinematics[1];
        double e = hypot(r->landing_point[0] - fx.landing[0], r->landing_point[1] - fx.landing[1]);
        print_message("character %d: lands %.4f m from the offline landing, world (%.3f, %.3f, %.3f)\n",
                      i, e, r->landing_point_world[0], r->landing_point_world[1],
                      r->landing_point_world[2]);
        assert_true(e < 1e-3);
        // in the world: on the ground (y = 0), and the frame point mapped by the transform
        double w[3];
        msyn_skeleton_from_frame(c[i]->skeleton, r->landing_point, 0, w);
        for (int k = 0; k < 3; k++)
            assert_true(fabs(w[k] - r->landing_point_world[k]) < 1e-9);
        assert_true(fabs(r->landing_point_world[1]) < 1e-9);
        // the spawn point is where the motion's start stands
        double start[3] = {x0, y0, 0}, sw[3];
        msyn_skeleton_from_frame(c[i]->skeleton, start, 0, sw);
        for (int k = 0; k < 3; k++)
            assert_true(fabs(sw[k] - where[i][k]) < 1e-12);
    }
    msyn_character_destroy(c[0]);
    msyn_character_destroy(c[1]);
    host_free(&h);
}

static void bad_definitions(void **s)
{
    (void)s;
    const double up[3] = {0, 0, 1};
    host h = host_make(up);
    char err[256];
    msyn_character_def d = twin_def(h.world, h.space);
    d.up[0] = 1, d.up[2] = 0;
    assert_null(msyn_character_create(&d, err, sizeof err));
    assert_non_null(strstr(err, "up (1, 0, 0)"));
    d = twin_def(h.world, h.space);
    d.up[1] = 1, d.up[2] = 0; // the world's gravity is along -z
    assert_null(msyn_character_create(&d, err, sizeof err));
    assert_non_null(strstr(err, "gravity"));
    d = twin_def(h.world, h.space);
    d.dt = 0.003;
    assert_null(msyn_character_create(&d, err, sizeof err));
    assert_non_null(strstr(err, "dt 0.003"));
    assert_null(msyn_character_create(&d, NULL, 0)); // no message buffer: no crash
    d = twin_def(h.world, h.space);
    msyn_signal one = fx.motion.kinematics;
    one.n_channels = 1;
    d.kinematics = &one;
    assert_null(msyn_character_create(&d, err, sizeof err));
    assert_non_null(strstr(err, "kinematics has 1 channels"));
    d = twin_def(0, h.space);
    assert_null(msyn_character_create(&d, err, sizeof err));
    assert_non_null(strstr(err, "world"));
    d = twin_def(h.world, 0);
    assert_null(msyn_character_create(&d, err, sizeof err));
    assert_non_null(strstr(err, "space"));
    d = twin_def(h.world, h.space);
    d.ball.body = dBodyCreate(h.world); // the game's own ball
    msyn_character *c = msyn_character_create(&d, err, sizeof err);
    assert_non_null(c);
    assert_ptr_equal(c->ball.body, d.ball.body);
    assert_int_equal(msyn_character_before_step(c, 0.001, err, sizeof err), MSYN_EINVAL);
    assert_non_null(strstr(err, "dt 0.001"));
    assert_null(msyn_character_create(&d, err, sizeof err)); // a second thrower of that ball
    assert_non_null(strstr(err, "already held"));
    msyn_character_destroy(c);
    assert_int_equal(dBodyGetNumJoints(d.ball.body), 0); // released; the body is the game's
    dBodyDestroy(d.ball.body);
    host_free(&h);
}

// The host's pairs stay the host's: geoms with ODE's default bits (a sphere
// too) are not taken for a ball or a segment; a segment's pair is dropped.
static void near_sorts_pairs(void **s)
{
    (void)s;
    const double up[3] = {0, 0, 1};
    host h = host_make(up);
    dGeomID box = dCreateBox(h.space, 1, 1, 1), sphere = dCreateSphere(h.space, 0.1);
    dGeomID ground = dCreatePlane(h.space, 0, 0, 1, 0);
    assert_int_equal(msyn_character_near(box, ground), 0);
    assert_int_equal(msyn_character_near(sphere, box), 0);
    msyn_character_def d = twin_def(h.world, h.space);
    char err[256];
    msyn_character *c = msyn_character_create(&d, err, sizeof err);
    assert_non_null(c);
    assert_int_equal(msyn_character_near(c->skeleton->geom[0], box), 1);
    assert_int_equal(msyn_character_near(box, c->ball.geom), 1); // held: no contact, but ours
    msyn_character_destroy(c);
    host_free(&h);
}

int main(void)
{
    dInitODE2(0);
    const struct CMUnitTest tests[] = {cmocka_unit_test(z_up_matches_offline),
                                       cmocka_unit_test(predictive_stops_hold),
                                       cmocka_unit_test(y_up_two_characters),
                                       cmocka_unit_test(bad_definitions),
                                       cmocka_unit_test(near_sorts_pairs)};
    int rc = cmocka_run_group_tests(tests, setup, teardown);
    dCloseODE();
    return rc;
}
