// The hand-held load against closed forms: a lever on a hinge held still by
// its motor carries m g L more torque exactly while the load is held (and not
// before or after its window); released from rest, its first step's angular
// acceleration is the weight's torque over I_lever + m L^2 + 2/5 m r^2.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "errors.h"
#include "hand_load.h"
#include "ode_world.h"

static const double g = 9.81, dt = 0.001;
static const double lever_mass = 1.5, lever_com = 0.2; // kg; m from the hinge along +x
static const double load_mass = 2.0, load_l = 0.35, load_r = 0.06;

typedef struct rig {
    dWorldID world;
    dThreadingImplementationID threading;
    dBodyID lever;
    dJointID hinge;
    dJointFeedback fb;
} rig;

// A lever along +x, centre of mass at lever_com, on a hinge about +y at the
// origin; the hinge motor holds it still when hold is set.
static void rig_make(rig *r, int hold)
{
    memset(r, 0, sizeof *r);
    r->world = msyn_world_create(&r->threading);
    assert_non_null(r->world);
    dWorldSetGravity(r->world, 0, 0, -g);
    dWorldSetCFM(r->world, 0.0); // rigid constraints: the closed forms hold to rounding
    r->lever = dBodyCreate(r->world);
    dMass m;
    dMassSetBoxTotal(&m, lever_mass, 0.4, 0.05, 0.05);
    dBodySetMass(r->lever, &m);
    dBodySetPosition(r->lever, lever_com, 0, 1);
    r->hinge = dJointCreateHinge(r->world, 0);
    dJointAttach(r->hinge, r->lever, 0);
    dJointSetHingeAnchor(r->hinge, 0, 0, 1);
    dJointSetHingeAxis(r->hinge, 0, 1, 0);
    dJointSetFeedback(r->hinge, &r->fb);
    if (hold) {
        dJointSetHingeParam(r->hinge, dParamVel, 0.0);
        dJointSetHingeParam(r->hinge, dParamFMax, 1e6);
    }
}

static msyn_hand_load *load_make(rig *r, double t_on, double t_off)
{
    // the load's centre at x = load_l: lever_com + offset in the lever's frame
    msyn_hand_load_def d = {.holder = r->lever, .mass = load_mass, .radius = load_r,
                            .offset = {load_l - lever_com, 0, 0}, .t_on = t_on, .t_off = t_off};
    char err[200];
    msyn_hand_load *l = msyn_hand_load_create(r->world, &d, err, sizeof err);
    assert_non_null(l);
    return l;
}

// Torque about the hinge's +y the hinge puts on the lever in the last step:
// ODE's feedback is a force and a torque at the lever's centre of mass.
static double hold_torque(rig *r)
{
    const double *c = dBodyGetPosition(r->lever), *f = r->fb.f1;
    double rx = c[0], rz = c[2] - 1; // centre of mass from the anchor
    return r->fb.t1[1] + rz * f[0] - rx * f[2];
}

static void held_only_in_window_and_by_m_g_l(void **s)
{
    (void)s;
    rig r;
    rig_make(&r, 1);
    msyn_hand_load *l = load_make(&r, 0.1, 0.3);
    double before = 0, during = 0, after = 0;
    for (int k = 0; k < 500; k++) {
        double t = k * dt;
        msyn_hand_load_update(l, t);
        assert_int_equal(msyn_hand_load_held(l), t >= 0.1 - 1e-12 && t < 0.3 - 1e-12);
        dWorldStep(r.world, dt);
        if (k == 90)
            before = hold_torque(&r);
        if (k == 290)
            during = hold_torque(&r);
        if (k == 490)
            after = hold_torque(&r);
    }
    // the weight's torque about +y is +x m g: the motor answers with minus it
    assert_true(fabs(before + lever_mass * g * lever_com) < 1e-6);
    assert_true(fabs(during - before + load_mass * g * load_l) < 1e-6);
    assert_true(fabs(after - before) < 1e-6);
    msyn_hand_load_destroy(l);
    msyn_world_destroy(r.world, r.threading);
}

static void first_step_acceleration_matches_inertia(void **s)
{
    (void)s;
    for (int with_load = 0; with_load < 2; with_load++) {
        rig r;
        rig_make(&r, 0);
        msyn_hand_load *l = with_load ? load_make(&r, 0.0, 1.0) : NULL;
        if (l)
            msyn_hand_load_update(l, 0.0);
        dWorldStep(r.world, dt);
        // lever: box 0.4 x 0.05 x 0.05 about its centre, moved to the hinge
        double I = lever_mass * (0.4 * 0.4 + 0.05 * 0.05) / 12 + lever_mass * lever_com * lever_com;
        double tau = lever_mass * g * lever_com;
        if (l) {
            I += load_mass * load_l * load_l + 0.4 * load_mass * load_r * load_r;
            tau += load_mass * g * load_l;
        }
        double w = dBodyGetAngularVel(r.lever)[1];
        assert_true(fabs(w - tau / I * dt) < 1e-9 * fabs(tau / I * dt));
        msyn_hand_load_destroy(l);
        msyn_world_destroy(r.world, r.threading);
    }
}

static void reset_and_new_mass_for_the_next_rollout(void **s)
{
    (void)s;
    rig r;
    rig_make(&r, 1);
    msyn_hand_load *l = load_make(&r, 0.0, 1.0);
    msyn_hand_load_update(l, 0.0);
    assert_int_equal(msyn_hand_load_held(l), 1);
    msyn_hand_load_reset(l);
    assert_int_equal(msyn_hand_load_held(l), 0);
    assert_false(dBodyIsEnabled(msyn_hand_load_body(l)));
    char err[200] = "";
    assert_int_equal(msyn_hand_load_set_mass(l, 0.5, err, sizeof err), 0);
    msyn_hand_load_update(l, 0.0);
    for (int k = 0; k < 200; k++)
        dWorldStep(r.world, dt);
    double base = -lever_mass * g * lever_com;
    assert_true(fabs(hold_torque(&r) - base + 0.5 * g * load_l) < 1e-6);
    assert_int_equal(msyn_hand_load_set_mass(l, -1, err, sizeof err), MSYN_EINVAL);
    assert_non_null(strstr(err, "mass"));
    msyn_hand_load_destroy(l);
    msyn_world_destroy(r.world, r.threading);
}

static void bad_definitions_name_their_field(void **s)
{
    (void)s;
    rig r;
    rig_make(&r, 0);
    const msyn_hand_load_def ok = {.holder = r.lever, .mass = 1, .radius = 0.05, .t_on = 0,
                                   .t_off = 1};
    struct { msyn_hand_load_def d; const char *field; } bad[5];
    for (int k = 0; k < 5; k++)
        bad[k].d = ok;
    bad[0].d.holder = 0, bad[0].field = "holder";
    bad[1].d.mass = NAN, bad[1].field = "mass";
    bad[2].d.radius = 0, bad[2].field = "radius";
    bad[3].d.offset[1] = INFINITY, bad[3].field = "offset[1]";
    bad[4].d.t_off = 0, bad[4].field = "t_off";
    for (int k = 0; k < 5; k++) {
        char err[200] = "";
        assert_null(msyn_hand_load_create(r.world, &bad[k].d, err, sizeof err));
        assert_non_null(strstr(err, bad[k].field));
    }
    msyn_world_destroy(r.world, r.threading);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(held_only_in_window_and_by_m_g_l),
        cmocka_unit_test(first_step_acceleration_matches_inertia),
        cmocka_unit_test(reset_and_new_mass_for_the_next_rollout),
        cmocka_unit_test(bad_definitions_name_their_field),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
