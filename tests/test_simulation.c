// Whole-motion simulation on the bench arm: input signals, an arm that hangs
// still without input, and a locked arm swinging as a compound pendulum.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "arm_muscles.h"
#include "bench_arm.h"
#include "simulation.h"

static void signal_interpolation(void **s)
{
    (void)s;
    const double t[3] = {0.0, 1.0, 3.0}, v[6] = {0, 10, 1, 20, 3, 0};
    msyn_signal sig = {.n_samples = 3, .n_channels = 2, .time = t, .value = v, .hold = 0};
    double out[2];
    int cur = 0;
    msyn_signal_at(&sig, -1.0, out, &cur);
    assert_true(out[0] == 0 && out[1] == 10); // held before the start
    msyn_signal_at(&sig, 0.5, out, &cur);
    assert_true(fabs(out[0] - 0.5) < 1e-15 && fabs(out[1] - 15) < 1e-15);
    msyn_signal_at(&sig, 2.0, out, &cur);
    assert_true(fabs(out[0] - 2.0) < 1e-15 && fabs(out[1] - 10) < 1e-15);
    msyn_signal_at(&sig, 9.0, out, &cur);
    assert_true(out[0] == 3 && out[1] == 0); // held after the end
    msyn_signal_at(&sig, 0.25, out, &cur); // going back in time still works
    assert_true(fabs(out[0] - 0.25) < 1e-15);
    sig.hold = 1;
    msyn_signal_at(&sig, 2.9, out, &cur);
    assert_true(out[0] == 1 && out[1] == 20);
}

typedef struct rig_fixture {
    msyn_bench_arm arm;
    msyn_model *model;
    msyn_state *state;
    msyn_rig rig;
} rig_fixture;

// Default muscles, but fibres short of optimal over the motion: no passive force.
static void build(rig_fixture *f)
{
    assert_int_equal(msyn_bench_arm_create(&f->arm), 0);
    msyn_muscle_def defs[MSYN_ARM_MUSCLES];
    msyn_arm_muscle_defaults(defs, f->arm.joint);
    for (int i = 0; i < MSYN_ARM_MUSCLES; i++) {
        defs[i].q_rest = 0.0;
        defs[i].l_rest = 0.81 * defs[i].l_opt;
    }
    msyn_model_def md = msyn_default_model_def();
    md.muscles = defs;
    md.n_muscles = MSYN_ARM_MUSCLES;
    char err[200];
    f->model = msyn_model_create(&md, err, sizeof err);
    assert_non_null(f->model);
    f->state = msyn_state_create(f->model);
    f->rig = (msyn_rig){.world = f->arm.world, .n_dofs = 3};
    for (int k = 0; k < 3; k++)
        f->rig.dof[k] = f->arm.joint[k], f->rig.dof_name[k] = msyn_arm_dof_names[k];
}

static void destroy(rig_fixture *f)
{
    msyn_state_destroy(f->state);
    msyn_model_destroy(f->model);
    msyn_bench_arm_destroy(&f->arm);
}

typedef struct trace {
    int n;
    double t[20000], q[20000], force_sum;
} trace;

static int record(void *ctx, double t, const msyn_model *m, const msyn_state *st, const msyn_rig *rig)
{
    trace *tr = ctx;
    tr->t[tr->n] = t;
    tr->q[tr->n++] = dJointGetHingeAngle(rig->dof[0]);
    for (int i = 0; i < m->n_muscles; i++)
        tr->force_sum += fabs(st->force[i]);
    return tr->n == 20000;
}

static const double zeros_t[1] = {0.0}, zeros_v[6] = {0, 0, 0, 0, 0, 0};

static void hangs_still(void **s)
{
    (void)s;
    static rig_fixture f;
    static trace tr;
    build(&f);
    msyn_signal sig = {.n_samples = 1, .n_channels = 6, .time = zeros_t, .value = zeros_v};
    msyn_sim_options o = msyn_default_sim_options();
    o.duration = 2.0;
    char err[200];
    tr.n = 0;
    assert_int_equal(msyn_simulate(f.model, f.state, &f.rig, &sig, &o, record, &tr, err, sizeof err), 0);
    assert_int_equal(tr.n, 201); // 0, 0.01, ..., 2.0
    assert_true(fabs(tr.t[200] - 2.0) < 1e-12);
    double worst = 0;
    for (int i = 0; i < tr.n; i++)
        worst = fmax(worst, fabs(tr.q[i]));
    for (int k = 0; k < 3; k++)
        worst = fmax(worst, fabs(dJointGetHingeAngle(f.arm.joint[k])));
    assert_true(worst < 1e-12);
    assert_true(tr.force_sum == 0.0);
    destroy(&f);
}

// Capsule (cylinder L, radius r, hemispherical caps) inertia about a transverse
// axis through its centre, total mass m.
static double capsule_transverse_inertia(double m, double r, double L)
{
    double vc = M_PI * r * r * L, vs = 4.0 / 3.0 * M_PI * r * r * r;
    double mc = m * vc / (vc + vs), ms = m - mc;
    return mc * (L * L / 12 + r * r / 4) + ms * (2 * r * r / 5 + L * L / 4 + 3 * L * r / 8);
}

// Complete elliptic integral of the first kind by the arithmetic-geometric mean.
static double ellip_k(double k)
{
    double a = 1.0, b = sqrt(1.0 - k * k);
    for (int i = 0; i < 30; i++) {
        double an = 0.5 * (a + b);
        b = sqrt(a * b);
        a = an;
    }
    return M_PI / (2.0 * a);
}

static void locked_arm_is_a_compound_pendulum(void **s)
{
    (void)s;
    static rig_fixture f;
    static trace tr;
    build(&f);
    for (int k = 1; k < 3; k++) { // elbow and wrist held straight
        dJointSetHingeParam(f.arm.joint[k], dParamLoStop, 0.0);
        dJointSetHingeParam(f.arm.joint[k], dParamHiStop, 0.0);
    }
    const double q0 = 30.0 * M_PI / 180.0, q[3] = {q0, 0, 0};
    msyn_bench_arm_set_pose(&f.arm, q, NULL);

    // independent period: I about the shoulder, M g d, from the link table alone
    double I = 0, Md = 0, z = 0;
    for (int i = 0; i < 3; i++) {
        double m = msyn_bench_mass[i], L = msyn_bench_length[i], c = z + 0.5 * L;
        I += capsule_transverse_inertia(m, msyn_bench_radius[i], L) + m * c * c;
        Md += m * c;
        z += L;
    }
    double t_small = 2 * M_PI * sqrt(I / (Md * 9.81));
    double t_exact = t_small * 2 / M_PI * ellip_k(sin(0.5 * q0)); // 30 deg amplitude

    msyn_signal sig = {.n_samples = 1, .n_channels = 6, .time = zeros_t, .value = zeros_v};
    msyn_sim_options o = msyn_default_sim_options();
    o.duration = 6.0;
    o.dt = 0.0005;
    o.rate = 2000;
    char err[200];
    tr.n = 0;
    assert_int_equal(msyn_simulate(f.model, f.state, &f.rig, &sig, &o, record, &tr, err, sizeof err), 0);
    // downward zero crossings, interpolated
    double first = -1, last = -1;
    int crossings = 0;
    for (int i = 1; i < tr.n; i++)
        if (tr.q[i - 1] > 0 && tr.q[i] <= 0) {
            double tc = tr.t[i - 1] + (tr.t[i] - tr.t[i - 1]) * tr.q[i - 1] / (tr.q[i - 1] - tr.q[i]);
            if (first < 0)
                first = tc;
            last = tc;
            crossings++;
        }
    assert_true(crossings >= 3);
    double period = (last - first) / (crossings - 1);
    print_message("period %.5f s; compound pendulum %.5f s at 30 deg, %.5f s small-angle\n", period,
                  t_exact, t_small);
    assert_true(fabs(period - t_exact) / t_exact < 0.01);
    assert_true(fabs(period - t_small) / t_small < 0.02); // 30 deg lengthens it by 1.7%
    destroy(&f);
}

static void bad_options(void **s)
{
    (void)s;
    static rig_fixture f;
    build(&f);
    msyn_signal sig = {.n_samples = 1, .n_channels = 6, .time = zeros_t, .value = zeros_v};
    msyn_sim_options o = msyn_default_sim_options();
    o.duration = 1.0;
    o.dt = -0.001;
    char err[200];
    assert_int_equal(msyn_simulate(f.model, f.state, &f.rig, &sig, &o, NULL, NULL, err, sizeof err),
                     MSYN_EINVAL);
    o = msyn_default_sim_options();
    o.duration = 1.0;
    sig.n_channels = 5;
    assert_int_equal(msyn_simulate(f.model, f.state, &f.rig, &sig, &o, NULL, NULL, err, sizeof err),
                     MSYN_EINVAL);
    assert_non_null(strstr(err, "5 channels, the model needs 6"));
    destroy(&f);
}

static void divergence_named(void **s)
{
    (void)s;
    static rig_fixture f;
    build(&f);
    // full deltoid activation swings the arm faster than a 5 rad/s bound: stopped, named
    const double act[6] = {1, 0, 0, 0, 0, 0};
    msyn_signal sig = {.n_samples = 1, .n_channels = 6, .time = zeros_t, .value = act};
    msyn_sim_options o = msyn_default_sim_options();
    o.duration = 1.0;
    o.max_rate = 5.0;
    char err[200];
    assert_int_equal(msyn_simulate(f.model, f.state, &f.rig, &sig, &o, NULL, NULL, err, sizeof err),
                     MSYN_EDIVERGED);
    print_message("%s\n", err);
    assert_non_null(strstr(err, "_flexion diverged (rate "));
    assert_non_null(strstr(err, "t = 0."));
    destroy(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(signal_interpolation), cmocka_unit_test(hangs_still),
        cmocka_unit_test(locked_arm_is_a_compound_pendulum), cmocka_unit_test(bad_options),
        cmocka_unit_test(divergence_named)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
