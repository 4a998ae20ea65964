// Parameter files: defaults round trip bit for bit; every malformed file is
// refused with a message naming the file and the key (or line and column).
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_dir.h"
#include "arm_muscles.h"
#include "errors.h"
#include "param_file.h"


static const char *put(const char *text)
{
    static char path[256];
    snprintf(path, sizeof path, "%s/p.json", test_dir);
    FILE *fp = fopen(path, "w");
    fputs(text, fp);
    fclose(fp);
    return path;
}

// A one-muscle file with field `key` set to `value` (NULL: left out; key not
// among the fields: added).
static const char *muscle_file(const char *key, const char *value)
{
    static const char *const keys[] = {"name", "joint", "f0", "l_opt", "l_tendon", "l_rest",
                                       "moment_arm", "q_rest_deg", "v_max", "curves"};
    static const char *const vals[] = {"\"m1\"", "\"elbow_flexion\"", "500", "0.1", "0.2", "0.1",
                                       "0.03", "10", "10", "\"degroote2016\""};
    static char text[2048];
    int n = snprintf(text, sizeof text,
                     "{\"activation\": {\"tau_ne\": 0.001, \"tau_act\": 0.05, \"tau_deact\": 0.05},\n"
                     " \"muscles\": [{");
    int found = 0, first = 1;
    for (int k = 0; k < 10; k++) {
        const char *v = vals[k];
        if (key && strcmp(key, keys[k]) == 0)
            v = value, found = 1;
        if (!v)
            continue;
        n += snprintf(text + n, sizeof text - (size_t)n, "%s\"%s\": %s", first ? "" : ", ", keys[k], v);
        first = 0;
    }
    if (key && !found)
        n += snprintf(text + n, sizeof text - (size_t)n, ", \"%s\": %s", key, value);
    snprintf(text + n, sizeof text - (size_t)n, "}]}\n");
    return text;
}

static void round_trip(void **s)
{
    (void)s;
    static msyn_param_set a, b;
    msyn_arm_param_defaults(&a);
    a.muscles[2].curves = MSYN_CURVES_THELEN2003;
    a.muscles[2].q_rest = 0.123456789;
    a.muscles[3].moment_arm_slope = -0.25;
    char path[256], err[256];
    snprintf(path, sizeof path, "%s/out.json", test_dir);
    assert_int_equal(msyn_param_set_write(path, &a, err, sizeof err), 0);
    assert_int_equal(msyn_param_set_read(path, &b, err, sizeof err), 0);
    assert_int_equal(b.n_muscles, 6);
    for (int i = 0; i < 6; i++) {
        assert_string_equal(b.muscles[i].name, a.names[i]);
        assert_string_equal(b.joints[i], a.joints[i]);
        assert_true(b.muscles[i].f0 == a.muscles[i].f0);
        assert_true(b.muscles[i].l_rest == a.muscles[i].l_rest);
        assert_true(b.muscles[i].moment_arm == a.muscles[i].moment_arm);
        assert_true(b.muscles[i].moment_arm_slope == a.muscles[i].moment_arm_slope);
        assert_true(fabs(b.muscles[i].q_rest - a.muscles[i].q_rest) < 1e-15);
        assert_int_equal(b.muscles[i].curves, a.muscles[i].curves);
    }
    assert_true(b.activation.tau_act == a.activation.tau_act);
    // copies keep their own names
    static msyn_param_set c;
    msyn_param_set_copy(&c, &b);
    assert_ptr_equal(c.muscles[4].name, c.names[4]);
    // binding: joints by name
    dJointID j[3] = {(dJointID)1, (dJointID)2, (dJointID)3};
    assert_int_equal(msyn_param_set_bind(&b, msyn_arm_dof_names, j, 3, err, sizeof err), 0);
    assert_true(b.muscles[3].joint == (dJointID)2);
    const char *only[1] = {"elbow_flexion"};
    assert_int_equal(msyn_param_set_bind(&b, only, j, 1, err, sizeof err), MSYN_EINVAL);
    assert_non_null(strstr(err, "muscles[0] (m1).joint: \"shoulder_flexion\" is not one of elbow_flexion"));
}

static void valid_one_muscle(void **s)
{
    (void)s;
    static msyn_param_set ps;
    char err[256];
    assert_int_equal(msyn_param_set_read(put(muscle_file(NULL, NULL)), &ps, err, sizeof err), 0);
    assert_int_equal(ps.n_muscles, 1);
    assert_true(fabs(ps.muscles[0].q_rest - 10 * M_PI / 180) < 1e-15);
    // a "source" text per muscle is accepted (and not kept)
    assert_int_equal(msyn_param_set_read(put(muscle_file("source", "\"Holzbaur et al. 2005\"")),
                                         &ps, err, sizeof err), 0);
    assert_int_equal(ps.n_muscles, 1);
    char *json = msyn_param_set_to_json(&ps);
    assert_non_null(json);
    assert_null(strstr(json, "source"));
    free(json);
}

static void refused(void **s)
{
    (void)s;
    struct {
        const char *key, *value, *message;
    } fields[] = {
        {"fo", "3", "p.json: muscles[0]: unknown key \"fo\""},
        {"l_rest", NULL, "p.json: muscles[0]: missing \"l_rest\""},
        {"f0", "\"big\"", "p.json: muscles[0].f0: must be a number"},
        {"f0", "-5", "p.json: muscles[0]: muscle m1: f0 = -5 must be finite and > 0"},
        {"l_rest", "0.125", "muscles[0]: muscle m1: l_rest/l_opt = 1.25 is outside (0.8, 1.2)"},
        {"moment_arm", "0", "muscles[0]: muscle m1: moment_arm = 0"},
        {"q_rest_deg", "200", "muscles[0]: muscle m1: q_rest"},
        {"v_max", "0", "muscles[0]: muscle m1: v_max = 0"},
        {"curves", "\"rengifo2010\"", "muscles[0].curves: \"rengifo2010\" is not"},
        {"name", "\"\"", "muscles[0].name: must have 1..31 characters"},
        {"joint", "7", "muscles[0].joint: must be a string"},
        {"source", "7", "p.json: muscles[0].source: must be a string"},
    };
    static msyn_param_set ps;
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++) {
        char err[256] = "";
        int rc = msyn_param_set_read(put(muscle_file(fields[i].key, fields[i].value)), &ps, err,
                                     sizeof err);
        assert_true(rc < 0);
        if (!strstr(err, fields[i].message))
            fail_msg("case %zu: '%s' lacks '%s'", i, err, fields[i].message);
        assert_int_equal(ps.n_muscles, 0);
    }
    struct {
        const char *text, *message;
    } files[] = {
        {"{\"activation\": {\"tau_ne\": 0.001,,}", "p.json:1:33: JSON syntax error"},
        {"{\n  \"muscles\": [\n  }", "p.json:3:3: JSON syntax error"},
        {"[1, 2]", "p.json: the top level must be an object"},
        {"{\"muscles\": []}", "p.json: missing \"activation\""},
        {"{\"activation\": {\"tau_ne\": 0.001, \"tau_act\": 0.05}, \"muscles\": []}",
         "activation: missing \"tau_deact\""},
        {"{\"activation\": {\"tau_ne\": 0.001, \"tau_act\": -1, \"tau_deact\": 0.05}}",
         "activation.tau_act = -1 must be > 0"},
        {"{\"activation\": {\"tau_ne\": 0.001, \"tau_act\": 0.05, \"tau_deact\": 0.05}, \"muscles\": []}",
         "muscles: must be a non-empty array"},
        {"{\"extra\": 1}", "p.json: top level: unknown key \"extra\""},
        {"{\"source\": [1]}", "p.json: top level.source: must be a string"},
    };
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char err[256] = "";
        assert_true(msyn_param_set_read(put(files[i].text), &ps, err, sizeof err) < 0);
        if (!strstr(err, files[i].message))
            fail_msg("file %zu: '%s' lacks '%s'", i, err, files[i].message);
    }
    char err[256];
    assert_int_equal(msyn_param_set_read("/nonexistent.json", &ps, err, sizeof err), MSYN_EIO);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(round_trip), cmocka_unit_test(valid_one_muscle),
                                       cmocka_unit_test(refused)};
    return cmocka_run_group_tests(tests, test_dir_setup, test_dir_teardown);
}
