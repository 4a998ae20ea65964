// msyn batch: the manifest's checks (unknown keys, missing files, duplicate
// names: errors naming the entry, exit 2, nothing written), file bundles,
// and real batches of two twin jobs (seeds 2 and 3, one pass) plus a malformed
// one: --threads 1 and --threads 2 give the same files (timings aside), the
// malformed job is reported and the others finish (exit 1), and a batch
// killed with SIGKILL after its first job, then resumed, runs only the rest
// and ends with the same files as the uninterrupted one.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <dirent.h>
#include <json.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "batch.h"
#include "errors.h"
#include "file_bundle.h"
#include "test_cli.h"
#include "batch_outputs.h"

static void write_text(const char *name, const char *text)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", test_dir, name);
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
}

// msyn_batch_read on text; returns its code, message in err.
static int read_manifest(const char *text, msyn_batch *b, char *err, size_t n)
{
    write_text("m.json", text);
    char path[512];
    snprintf(path, sizeof path, "%s/m.json", test_dir);
    return msyn_batch_read(path, b, err, n);
}

static void expect_error(const char *text, const char *message)
{
    msyn_batch b;
    char err[1024] = "";
    assert_int_equal(read_manifest(text, &b, err, sizeof err), MSYN_EINVAL);
    if (!strstr(err, message))
        fprintf(stderr, "message was: %s\n", err);
    assert_non_null(strstr(err, message));
}

static void test_manifest_checks(void **state)
{
    (void)state;
    write_text("t.csv", "x\n");
    write_text("e.csv", "x\n");
    msyn_batch b;
    char err[1024] = "";
    assert_int_equal(read_manifest("{\"defaults\": {\"emg\": \"e.csv\", \"passes\": 2},"
                                   " \"jobs\": [{\"name\": \"a\", \"target\": \"t.csv\"},"
                                   " {\"name\": \"b-2\", \"target\": \"t.csv\", \"passes\": 1,"
                                   " \"adapt\": \"paper\", \"to\": 0.5}]}", &b, err, sizeof err), 0);
    assert_int_equal(b.n_jobs, 2);
    assert_string_equal(b.jobs[1].name, "b-2");
    char want[600];
    snprintf(want, sizeof want, "%s/t.csv", test_dir); // relative to the manifest
    assert_string_equal(b.jobs[0].target, want);
    snprintf(want, sizeof want, "%s/e.csv", test_dir);
    assert_string_equal(b.jobs[1].emg, want);
    assert_int_equal(b.jobs[0].passes, 2);
    assert_int_equal(b.jobs[1].passes, 1);
    assert_string_equal(b.jobs[1].adapt, "paper");
    assert_true(b.jobs[0].to < 0 && b.jobs[1].to == 0.5);
    msyn_batch_free(&b);
    // a real recording's keys: EMG on the motion's clock, a load in the hand
    assert_int_equal(read_manifest("{\"jobs\": [{\"name\": \"lift\", \"target\": \"t.csv\","
                                   " \"emg\": \"e.csv\", \"emg_aligned\": true, \"load\": {\"mass\": 1,"
                                   " \"window\": [1.5, 4.2], \"bounds\": [0.2, 5], \"body\": \"r_hand\"}}]}",
                                   &b, err, sizeof err), 0);
    assert_int_equal(b.jobs[0].emg_aligned, 1);
    assert_true(b.jobs[0].load_mass == 1 && b.jobs[0].load_window[1] == 4.2 &&
                b.jobs[0].load_bounds[0] == 0.2);
    assert_string_equal(b.jobs[0].load_body, "r_hand");
    msyn_batch_free(&b);
    expect_error("{\"jobs\": [{\"name\": \"a\", \"target\": \"t.csv\", \"emg\": \"e.csv\","
                 " \"load\": {\"mass\": 1, \"window\": [4, 1]}}]}", "jobs[0] (a): load: window");
    expect_error("{\"jobs\": [{\"name\": \"a\", \"target\": \"t.csv\", \"emg\": \"e.csv\","
                 " \"load\": {\"mass\": 1, \"window\": [1, 4], \"bounds\": [0, 2]}}]}",
                 "jobs[0] (a): load: bounds");
    expect_error("{\"jobs\": [{\"name\": \"a\", \"target\": \"t.csv\", \"emg\": \"e.csv\","
                 " \"load\": {\"mass\": 1, \"window\": [1, 4], \"size\": 2}}]}",
                 "jobs[0] (a): load: keys are");
    expect_error("{\"jobs\": [{\"name\": \"a\", \"target\": \"t.csv\", \"emg\": \"e.csv\"},"
                 " {\"name\": \"b\", \"target\": \"t.csv\", \"emg\": \"e.csv\", \"tagret\": 1}]}",
                 "jobs[1] (b): unknown key \"tagret\"");
    expect_error("{\"jobs\": [], \"extra\": 1}", "unknown key \"extra\"");
    expect_error("{\"jobs\": [{\"name\": \"a\", \"target\": \"nope.csv\", \"emg\": \"e.csv\"}]}",
                 "jobs[0] (a): target: no such file");
    expect_error("{\"jobs\": [{\"name\": \"a\", \"target\": \"t.csv\", \"emg\": \"e.csv\"},"
                 " {\"name\": \"a\", \"target\": \"t.csv\", \"emg\": \"e.csv\"}]}",
                 "jobs[1] (a): name \"a\" is already jobs[0]'s");
    expect_error("{\"jobs\": [{\"name\": \"a\", \"target\": \"t.csv\"}]}",
                 "jobs[0] (a): give emg, or synergies with coeffs");
    expect_error("{\"jobs\": [{\"name\": \"../x\", \"target\": \"t.csv\", \"emg\": \"e.csv\"}]}",
                 "jobs[0] (../x): \"name\" must be");
    expect_error("{\"defaults\": {\"mode\": \"both\"}, \"jobs\": [{\"name\": \"a\"}]}",
                 "defaults: mode must be");
    expect_error("{\"jobs\": [{\"name\": \"a\", \"target\": \"t.csv\", \"emg\": \"e.csv\","
                 " \"passes\": 9}]}", "jobs[0] (a): passes must be an integer 1..8");
    // the command line: exit 2, the message, no output folder
    write_text("bad.json", "{\"jobs\": [{\"name\": \"a\", \"target\": \"t.csv\", \"emg\": \"missing.csv\"}]}");
    assert_int_equal(test_cli_run("batch $D/bad.json --out $D/never"), 2);
    assert_true(test_cli_stderr_has("jobs[0] (a): emg: no such file"));
    char never[512];
    snprintf(never, sizeof never, "%s/never", test_dir);
    assert_int_not_equal(access(never, F_OK), 0);
}

static int count_file(void *ctx, const char *name, const unsigned char *data, size_t len)
{
    (void)name, (void)data, (void)len;
    ++*(int *)ctx;
    return 0;
}

static void test_bundle_round_trip(void **state)
{
    (void)state;
    msyn_bytes b = {0};
    unsigned char bin[300];
    for (int i = 0; i < 300; i++)
        bin[i] = (unsigned char)(i * 7);
    assert_int_equal(msyn_bundle_add(&b, "z.bin", bin, sizeof bin), 0);
    assert_int_equal(msyn_bundle_add(&b, "empty", "", 0), 0);
    assert_int_equal(msyn_bundle_add(&b, "a.txt", "hello", 5), 0);
    assert_int_equal(b.len, 6 + 8 + 300 + 6 + 8 + 0 + 6 + 8 + 5);
    char dir[512], err[256];
    snprintf(dir, sizeof dir, "%s/bundle", test_dir);
    assert_int_equal(msyn_bundle_write(b.data, b.len, dir, "z.bin", err, sizeof err), 0);
    msyn_bytes back = {0};
    assert_int_equal(msyn_bundle_add_dir(&back, dir, err, sizeof err), 0);
    size_t len;
    const unsigned char *z = msyn_bundle_find(back.data, back.len, "z.bin", &len);
    assert_non_null(z);
    assert_int_equal(len, 300);
    assert_memory_equal(z, bin, 300);
    assert_memory_equal(back.data, "a.txt", 6); // name order
    int n = 0;
    assert_int_equal(msyn_bundle_each(back.data, back.len, count_file, &n), 0);
    assert_int_equal(n, 3);
    assert_int_equal(msyn_bundle_each(back.data, back.len - 1, count_file, &n), MSYN_EINVAL);
    msyn_bytes_free(&b);
    msyn_bytes_free(&back);
}

static void make_twins(void)
{
    static int made;
    if (made++)
        return;
    assert_int_equal(test_cli_run("twin --seed 2 --out $D/tw2"), 0);
    assert_int_equal(test_cli_run("twin --seed 3 --out $D/tw3"), 0);
    // the malformed job's target is an EMG file: no flexion columns
    write_text("jobs.json",
               "{\"defaults\": {\"passes\": 1},\n"
               " \"jobs\": [\n"
               "  {\"name\": \"s2\", \"target\": \"tw2/target.csv\", \"emg\": \"tw2/emg.csv\",\n"
               "   \"kinematics\": \"tw2/kinematics.csv\", \"truth\": \"tw2/truth.json\"},\n"
               "  {\"name\": \"broken\", \"target\": \"tw3/emg.csv\", \"emg\": \"tw3/emg.csv\"},\n"
               "  {\"name\": \"s3\", \"target\": \"tw3/target.csv\", \"emg\": \"tw3/emg.csv\",\n"
               "   \"kinematics\": \"tw3/kinematics.csv\"}]}\n");
}

static void test_threads_same_outputs_and_failure(void **state)
{
    (void)state;
    make_twins();
    assert_int_equal(test_cli_run("batch $D/jobs.json --out $D/one --threads 1"), 1);
    assert_true(test_cli_stderr_has("broken failed"));
    assert_int_equal(test_cli_run("batch $D/jobs.json --out $D/two --threads 2 --quiet"), 1);
    char a[512], b[512];
    snprintf(a, sizeof a, "%s/one", test_dir);
    snprintf(b, sizeof b, "%s/two", test_dir);
    expect_same_outputs(a, b, 0);
    snprintf(a, sizeof a, "%s/one/summary.json", test_dir);
    json_object *s = json_object_from_file(a), *jobs, *v;
    assert_non_null(s);
    assert_true(json_object_object_get_ex(s, "n_failed", &v) && json_object_get_int(v) == 1);
    assert_true(json_object_object_get_ex(s, "jobs", &jobs));
    const char *status[3] = {"ok", "failed", "ok"};
    for (int i = 0; i < 3; i++) {
        json_object *j = json_object_array_get_idx(jobs, (size_t)i), *r2, *ad, *el;
        assert_true(json_object_object_get_ex(j, "status", &v));
        assert_string_equal(json_object_get_string(v), status[i]);
        if (i == 1) {
            assert_true(json_object_object_get_ex(j, "message", &v));
            assert_non_null(strstr(json_object_get_string(v), "shoulder_flexion_deg"));
            continue;
        }
        assert_true(json_object_object_get_ex(j, "r2", &r2));
        assert_true(json_object_object_get_ex(r2, "adapted", &ad));
        assert_true(json_object_object_get_ex(ad, "elbow", &el));
        assert_true(json_object_get_double(el) > 0.9); // the twins track well
    }
    json_object_put(s);
    snprintf(a, sizeof a, "%s/one/summary.png", test_dir);
    assert_int_equal(access(a, F_OK), 0);
}

static void test_kill_and_resume(void **state)
{
    (void)state;
    make_twins();
    const char *msyn = getenv("MSYN") ? getenv("MSYN") : "build/msyn";
    char manifest[512], out[512], first[600], last[600];
    snprintf(manifest, sizeof manifest, "%s/jobs.json", test_dir);
    snprintf(out, sizeof out, "%s/killed", test_dir);
    snprintf(first, sizeof first, "%s/s2/status.json", out);
    snprintf(last, sizeof last, "%s/s3/status.json", out);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        freopen("/dev/null", "w", stderr);
        execl(msyn, msyn, "batch", manifest, "--out", out, "--threads", "1", (char *)NULL);
        _exit(127);
    }
    for (int i = 0; i < 6000 && access(first, F_OK); i++) // 10 min at most
        usleep(100000);
    assert_int_equal(access(first, F_OK), 0);
    kill(pid, SIGKILL);
    int st;
    waitpid(pid, &st, 0);
    assert_true(WIFSIGNALED(st));
    assert_int_not_equal(access(last, F_OK), 0); // killed mid-way
    assert_int_equal(test_cli_run("batch $D/jobs.json --out $D/killed --threads 2 --resume"), 1);
    assert_true(test_cli_stderr_has("] s3 ok")); // only the unfinished (broken may be too)
    assert_false(test_cli_stderr_has("] s2 "));
    char one[512];
    snprintf(one, sizeof one, "%s/one", test_dir);
    expect_same_outputs(one, out, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_manifest_checks),
        cmocka_unit_test(test_bundle_round_trip),
        cmocka_unit_test(test_threads_same_outputs_and_failure),
        cmocka_unit_test(test_kill_and_resume),
    };
    return cmocka_run_group_tests(tests, test_cli_setup, test_dir_teardown);
}
