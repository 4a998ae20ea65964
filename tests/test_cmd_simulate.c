// msyn simulate through the command line: a constant flexor activation
// settles where the torques balance; bad input exits 2 and writes nothing.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "test_cli.h"
#include "arm_muscles.h"
#include "bench_arm.h"
#include "csv_table.h"
#include "musculotendon.h"
#include "param_file.h"

static const char *path(const char *name)
{
    static char buf[4][256];
    static int k;
    k = (k + 1) % 4;
    snprintf(buf[k], sizeof buf[k], "%s/%s", test_dir, name);
    return buf[k];
}

static void put(const char *name, const char *text)
{
    FILE *fp = fopen(path(name), "w");
    fputs(text, fp);
    fclose(fp);
}

static double elbow_balance(const msyn_param_set *ps, double a3, double q)
{
    double tau = 0;
    for (int j = 2; j < 4; j++) { // m3 biceps, m4 triceps
        msyn_mt_params p = msyn_muscle_def_params(&ps->muscles[j]);
        tau += msyn_mt_evaluate(&p, j == 2 ? a3 : 0.0, q, 0.0).torque;
    }
    double lever = msyn_bench_mass[1] * 0.5 * msyn_bench_length[1] +
                   msyn_bench_mass[2] * (msyn_bench_length[1] + 0.5 * msyn_bench_length[2]);
    return tau - 9.81 * sin(q) * lever;
}

static void constant_flexor_settles(void **s)
{
    (void)s;
    put("a.csv", "time_s,m1,m2,m3,m4,m5,m6\n0,0,0,0.25,0,0,0\n");
    assert_int_equal(test_cli_run("simulate --model arm --lock shoulder,wrist --activations "
                                  "$D/a.csv --duration 15 --rate 10 --out $D/traj.csv"),
                     0);
    msyn_table t;
    char err[256];
    assert_int_equal(msyn_table_read(path("traj.csv"), 0, &t, err, sizeof err), 0);
    assert_int_equal(t.n_rows, 151);
    int c = msyn_table_column(&t, "elbow_flexion_deg");
    assert_true(c > 0);
    double q = t.data[(size_t)(t.n_rows - 1) * (size_t)t.n_cols + (size_t)c] * M_PI / 180;
    assert_true(msyn_table_column(&t, "m3_force_N") > 0);
    assert_true(msyn_table_column(&t, "m6_torque_Nm") > 0);
    msyn_table_free(&t);

    static msyn_param_set ps;
    msyn_arm_param_defaults(&ps);
    double lo = 0.01, hi = 2.6;
    assert_true(elbow_balance(&ps, 0.25, lo) > 0 && elbow_balance(&ps, 0.25, hi) < 0);
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if (elbow_balance(&ps, 0.25, mid) > 0)
            lo = mid;
        else
            hi = mid;
    }
    print_message("CLI elbow %.4f deg, torque balance root %.4f deg\n", q * 180 / M_PI,
                  lo * 180 / M_PI);
    assert_true(fabs(q - lo) < 0.05 * M_PI / 180);
}

static void synergies_and_params(void **s)
{
    (void)s;
    // W maps two synergies onto the six muscles (extra row ignored); C drives them
    put("W.csv", "muscle,s1,s2\nm1,0.2,0\nm2,0,0.2\nm3,0.5,0\nm4,0,0.5\nm5,0.1,0\nm6,0,0.1\nPecC,1,1\n");
    put("C.csv", "time_s,c1,c2\n0,0.2,0.1\n1,0.4,0.2\n");
    assert_int_equal(test_cli_run("simulate --model arm --synergies $D/W.csv --coeffs $D/C.csv --q0 20,30,0 "
                                  "--out $D/syn.csv"),
                     0);
    msyn_table t;
    char err[256];
    assert_int_equal(msyn_table_read(path("syn.csv"), 0, &t, err, sizeof err), 0);
    assert_int_equal(t.n_rows, 101);
    // activation of m3 at t = 0.5 s: W c = 0.5 * 0.3
    int c = msyn_table_column(&t, "m3_activation");
    assert_true(fabs(t.data[50 * (size_t)t.n_cols + (size_t)c] - 0.15) < 1e-9);
    assert_true(fabs(t.data[0 * (size_t)t.n_cols + 1] - 20.0) < 1e-9); // q0 respected
    msyn_table_free(&t);
    // a parameter file: written by the library, read back by the CLI
    static msyn_param_set ps;
    msyn_arm_param_defaults(&ps);
    ps.muscles[2].f0 = 100.0;
    assert_int_equal(msyn_param_set_write(path("p.json"), &ps, err, sizeof err), 0);
    put("a.csv", "time_s,m1,m2,m3,m4,m5,m6\n0,0,0,1,0,0,0\n");
    assert_int_equal(test_cli_run("simulate --model arm --params $D/p.json --activations $D/a.csv "
                                  "--duration 0 --out $D/p.csv"),
                     0);
    assert_int_equal(msyn_table_read(path("p.csv"), 0, &t, err, sizeof err), 0);
    c = msyn_table_column(&t, "m3_force_N");
    // at q = 0 the fibre is l_o + r q_r = 0.1157 + 0.03 (60 deg): f_l(1.27) at a = 1, plus f_p
    double l = (0.1157 + 0.03 * M_PI / 3) / 0.1157;
    double expect = 100.0 * (msyn_curve_fp(MSYN_CURVES_DEGROOTE2016, l) +
                             msyn_curve_fl(MSYN_CURVES_DEGROOTE2016, l));
    assert_true(fabs(t.data[c] - expect) < 1e-6 * expect);
    msyn_table_free(&t);
}

static void skeleton_model(void **s)
{
    (void)s;
    // every other DOF follows the twin's recorded throw; the held elbow stays put,
    // the free shoulder and wrist move under gravity, tonic activity and the trunk
    put("a.csv", "time_s,m1,m2,m3,m4,m5,m6\n0,0.1,0.05,0.2,0.05,0.05,0.05\n");
    assert_int_equal(test_cli_run("simulate --model skeleton --activations $D/a.csv --kinematics "
                                  "models/data/twin/kinematics.csv --q0 0,40,0 --lock elbow --duration 1.5 "
                                  "--out $D/sk.csv"),
                     0);
    msyn_table t;
    char err[256];
    assert_int_equal(msyn_table_read(path("sk.csv"), 0, &t, err, sizeof err), 0);
    assert_int_equal(t.n_rows, 151);
    int e = msyn_table_column(&t, "elbow_flexion_deg"), sh = msyn_table_column(&t, "shoulder_flexion_deg");
    double moved = 0;
    for (int r = 0; r < t.n_rows; r++) {
        assert_true(fabs(t.data[(size_t)r * (size_t)t.n_cols + (size_t)e] - 40.0) < 0.5);
        moved = fmax(moved, fabs(t.data[(size_t)r * (size_t)t.n_cols + (size_t)sh]));
    }
    assert_true(moved > 1.0);
    msyn_table_free(&t);
    assert_int_equal(test_cli_run("simulate --model skeleton --activations $D/a.csv --kinematics "
                                  "models/data/twin/kinematics.csv --duration 9 --out $D/sk2.csv"),
                     2);
    assert_true(test_cli_stderr_has("kinematics.csv: its times 0..1.5 s do not cover 0..9 s"));
}

static void bad_input(void **s)
{
    (void)s;
    put("good.csv", "time_s,m1,m2,m3,m4,m5,m6\n0,0,0,0.2,0,0,0\n");
    put("extra.csv", "time_s,m1,m2,m3,m4,m5,m6,biceps\n0,0,0,0.2,0,0,0,0\n");
    put("range.csv", "time_s,m1,m2,m3,m4,m5,m6\n0,0,0,0.2,0,0,0\n0.5,0,0,1.2,0,0,0\n");
    put("short.csv", "time_s,m1,m2,m3,m4,m5\n0,0,0,0.2,0,0\n");
    put("C.csv", "time_s,c1\n0,-0.1\n");
    put("W.csv", "muscle,s1\nm1,1\n");
    put("p.json", "{\"activation\": {\"tau_ne\": 0.001, \"tau_act\": 0.05, \"tau_deact\": 0.05}}");
    struct {
        const char *args, *message;
    } cases[] = {
        {"--activations $D/extra.csv", "extra.csv:1:8: column 'biceps' names no muscle"},
        {"--activations $D/range.csv", "range.csv:3:4 (m3): 1.2 is outside [0, 1]"},
        {"--activations $D/short.csv", "short.csv:1: no column for muscle 'm6'"},
        {"--activations $D/good.csv --dt -0.001", "--dt must be > 0"},
        {"--activations $D/good.csv --dt abc", "--dt: 'abc' is not a finite number"},
        {"--activations $D/good.csv --q0 0,200,0", "elbow_flexion 200 deg is outside"},
        {"--activations $D/good.csv --lock knee", "--lock: 'knee' is not shoulder"},
        {"--activations $D/good.csv --kinematics $D/good.csv", "they need --model skeleton"},
        {"--activations $D/good.csv --params $D/p.json", "p.json: missing \"muscles\""},
        {"--activations $D/missing.csv", "missing.csv: cannot open"},
        {"--excitations $D/good.csv --activations $D/good.csv", "give exactly one of"},
        {"--synergies $D/W.csv", "--synergies and --coeffs go together"},
        {"--synergies $D/W.csv --coeffs $D/C.csv", "no row for muscle 'm2'"},
        {"--activations $D/good.csv --rate 5000", "--rate must be > 0 and at most 1/dt"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char args[1024];
        snprintf(args, sizeof args, "simulate --model arm %s --out $D/bad.csv", cases[i].args);
        unlink(path("bad.csv"));
        int st = test_cli_run(args);
        if (st != 2 || !test_cli_stderr_has(cases[i].message))
            fail_msg("case %zu (%s): status %d", i, cases[i].args, st);
        assert_int_equal(access(path("bad.csv"), F_OK), -1); // nothing written
    }
    assert_int_equal(test_cli_run("simulate --activations $D/good.csv --out $D/x.csv"), 2);
    assert_true(test_cli_stderr_has("--model is required"));
    assert_int_equal(test_cli_run("simulate --help"), 0);
}


int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(constant_flexor_settles),
                                       cmocka_unit_test(synergies_and_params),
                                       cmocka_unit_test(skeleton_model),
                                       cmocka_unit_test(bad_input)};
    return cmocka_run_group_tests(tests, test_cli_setup, test_dir_teardown);
}
