// Synergy extraction end to end: the pyomeca recording (13 channels of raw
// shoulder EMG at 2 kHz) through the EMG chain and NMF with N by the VAF rule;
// `msyn extract` outputs and its bad-input messages; named W/C files;
// msyn_extract_trials on planted envelopes (concatenation, normalisation,
// kept rows, where a bad channel is).
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <fcntl.h>
#include <json-c/json.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "csv_table.h"
#include "emg.h"
#include "errors.h"
#include "nmf.h"
#include "synergy_extract.h"
#include "synergy_set.h"

#define PYOMECA "models/data/pyomeca/markers_analogs_emg.csv"

static char tmpdir[64];

static const char *tmp(char *buf, const char *name)
{
    snprintf(buf, 256, "%s/%s", tmpdir, name);
    return buf;
}

static void write_file(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && st.st_size > 0;
}

// Run `msyn extract ARGS...` in-process; stderr goes to `message`.
static int run(char *message, size_t n, int argc, const char **args)
{
    char *argv[32], errpath[256];
    argv[0] = "extract";
    for (int i = 0; i < argc; i++)
        argv[i + 1] = (char *)args[i];
    argv[argc + 1] = NULL;
    tmp(errpath, "stderr.txt");
    fflush(stderr);
    int saved = dup(2), fd = open(errpath, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 2);
    close(fd);
    int saved_out = dup(1), devnull = open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    close(devnull);
    int rc = msyn_cmd_extract(argc + 1, argv);
    fflush(stderr);
    fflush(stdout);
    dup2(saved, 2);
    close(saved);
    dup2(saved_out, 1);
    close(saved_out);
    FILE *fp = fopen(errpath, "r");
    size_t got = fp ? fread(message, 1, n - 1, fp) : 0;
    message[got] = '\0';
    if (fp)
        fclose(fp);
    return rc;
}

static void pyomeca_end_to_end(void **s)
{
    (void)s;
    msyn_table t;
    char err[512];
    assert_int_equal(msyn_table_read(PYOMECA, 0, &t, err, sizeof err), 0);
    assert_int_equal(msyn_table_check_time(&t, PYOMECA, 100, err, sizeof err), 0);
    int n = t.n_rows, m = t.n_cols - 1;
    assert_int_equal(m, 13);
    assert_int_equal(n, 11600);
    double fs = (n - 1) / (t.data[(size_t)(n - 1) * (size_t)t.n_cols] - t.data[0]);
    assert_true(fabs(fs - 2000.0) < 1e-6);

    double *A = malloc(sizeof(double) * (size_t)m * (size_t)n);
    double *hp = malloc(sizeof(double) * (size_t)n);
    assert_non_null(A);
    assert_non_null(hp);
    msyn_emg_def d = msyn_default_emg_def();
    msyn_iir high;
    assert_int_equal(msyn_butter(4, MSYN_BUTTER_HIGHPASS, 20.0, 0, fs, &high, err, sizeof err), 0);
    double worst_hf = 0.0;
    for (int c = 0; c < m; c++) {
        double *env = A + (size_t)c * (size_t)n;
        for (int r = 0; r < n; r++)
            env[r] = t.data[(size_t)r * (size_t)t.n_cols + 1 + (size_t)c];
        assert_int_equal(msyn_emg_envelope(&d, env, n, fs, env, err, sizeof err), 0);
        double sc;
        assert_int_equal(msyn_emg_normalise(env, n, 0.0, &sc), 0);
        double mx = 0, mean = 0, e_all = 0, e_hf = 0;
        for (int r = 0; r < n; r++) {
            assert_true(env[r] >= 0.0);
            mx = fmax(mx, env[r]);
            mean += env[r] / n;
        }
        assert_true(mx == 1.0);
        // Band-limited: what a 20 Hz high-pass lets through is a tiny part of the signal.
        assert_int_equal(msyn_filtfilt(&high, env, n, hp, err, sizeof err), 0);
        for (int r = 0; r < n; r++) {
            e_all += (env[r] - mean) * (env[r] - mean);
            e_hf += hp[r] * hp[r];
        }
        worst_hf = fmax(worst_hf, e_hf / e_all);
    }
    printf("pyomeca envelopes: non-negative, max 1, energy above 20 Hz at most %.2e of the total\n",
           worst_hf);
    assert_true(worst_hf < 1e-4);

    msyn_nmf_def nd = msyn_default_nmf_def();
    msyn_nmf_result r;
    double vafs[13];
    int reached;
    assert_int_equal(msyn_nmf_choose(A, m, n, &nd, 0.90, m, &r, vafs, &reached, err, sizeof err), 0);
    printf("pyomeca VAF by N:");
    for (int k = 0; k < r.k; k++)
        printf(" %.4f", vafs[k]);
    printf("; N = %d, VAF %.4f, R2 %.4f\n", r.k, r.vaf, r.r2);
    assert_true(reached);
    assert_true(r.vaf >= 0.90);
    assert_true(r.k >= 2 && r.k < m);
    assert_true(vafs[r.k - 2] < 0.90); // the smallest such N
    // the paper's N = 5 on these 13 channels explains clearly more
    msyn_nmf_result r5;
    nd.n_synergies = 5;
    assert_int_equal(msyn_nmf(A, m, n, &nd, &r5, err, sizeof err), 0);
    printf("pyomeca N = 5: VAF %.4f, R2 %.4f\n", r5.vaf, r5.r2);
    assert_true(r5.vaf > 0.95);
    msyn_nmf_free(&r5);
    msyn_nmf_free(&r);
    free(A);
    free(hp);
    msyn_table_free(&t);
}

static void cli_outputs(void **s)
{
    (void)s;
    char out[256], path[256], msg[2048], w[300], c[300], rep[300];
    tmp(out, "out");
    const char *args[] = {"--emg", PYOMECA, "--out", out};
    assert_int_equal(run(msg, sizeof msg, 4, args), MSYN_EXIT_OK);
    msyn_synergy_set set;
    char err[512];
    snprintf(w, sizeof w, "%s/W.csv", out);
    snprintf(c, sizeof c, "%s/C.csv", out);
    snprintf(rep, sizeof rep, "%s/extract.json", out);
    assert_int_equal(msyn_synergy_set_read(&set, w, c, err, sizeof err), 0);
    assert_int_equal(set.n_muscles, 13);
    assert_string_equal(set.muscles[0], "Delt_ant_EMG1");
    assert_int_equal(set.n_samples, 11600);
    json_object *j = json_object_from_file(rep);
    assert_non_null(j);
    json_object *v;
    const char *keys[] = {"vaf", "r2", "n_synergies", "iterations", "seconds", "vaf_by_n", "channels"};
    for (int i = 0; i < 7; i++)
        assert_true(json_object_object_get_ex(j, keys[i], &v));
    json_object_object_get_ex(j, "n_synergies", &v);
    assert_int_equal(json_object_get_int(v), set.n_synergies);
    json_object_object_get_ex(j, "vaf", &v);
    assert_true(json_object_get_double(v) >= 0.90);
    json_object_put(j);
    assert_true(exists(tmp(path, "out/W.png")));
    assert_true(exists(tmp(path, "out/C.png")));
    msyn_synergy_set_free(&set);

    // a named subset, rows kept for the model, resampled, two trials, given N
    const char *args2[] = {"--emg", PYOMECA, "--emg", PYOMECA, "--channels",
                           "Delt_ant_EMG1,Delt_post_EMG3,Biceps_EMG4,Triceps_EMG5,Pec_IM_EMG12,Gd_dors_IM_EMG13,Supra_EMG9",
                           "--keep", "Biceps_EMG4=m3,Triceps_EMG5=m4,Delt_ant_EMG1=m1", "--rate", "100",
                           "--synergies", "3", "--out", out, "--report", tmp(rep, "r2.json")};
    assert_int_equal(run(msg, sizeof msg, 16, args2), MSYN_EXIT_OK);
    assert_int_equal(msyn_synergy_set_read(&set, w, c, err, sizeof err), 0);
    assert_int_equal(set.n_muscles, 3);
    assert_int_equal(set.n_synergies, 3);
    assert_string_equal(set.muscles[0], "m3"); // channel Biceps_EMG4 feeds model muscle m3
    assert_int_equal(set.n_samples, 2 * 580); // 5.7995 s at 100 Hz: 580 samples per trial
    for (int i = 1; i < set.n_samples; i++)
        assert_true(set.time[i] > set.time[i - 1]);
    j = json_object_from_file(rep);
    assert_non_null(j);
    assert_true(json_object_object_get_ex(j, "vaf_kept_rows", &v));
    json_object_put(j);
    msyn_synergy_set_free(&set);

    assert_int_equal(run(msg, sizeof msg, 1, (const char *[]){"--help"}), MSYN_EXIT_OK);
}

static void cli_bad_input(void **s)
{
    (void)s;
    char out[256], f[256], msg[2048], w[300];
    tmp(out, "bad");
    snprintf(w, sizeof w, "%s/W.csv", out);
    struct {
        const char *csv, *extra[4], *want;
    } cases[] = {
        {"time_s,a,b\n0,1,2\n0.001,1\n", {0}, "x.csv:3: 2 fields, the header has 3 (column 3 is missing)"},
        {"time_s,a,b\n0,1,2\n0.001,1,2\n0.0005,1,2\n", {0}, "x.csv:4:1 (time_s)"},
        {"time_s,a,b\n0,1,2\n0.01,1,-2\n0.02,1,2\n0.03,1,2\n", {"--envelope"}, "x.csv:3:3 (b): negative envelope"},
        {"time_s,a,b,c,d,e\n0,1,2,3,4,5\n0.01,1,2,3,4,5\n0.02,1,2,3,4,5\n", {"--envelope"},
         "x.csv:4: 3 samples in all for 5 channels"},
        {"time_s,a,b\n0,1,2\n0.01,1,2\n0.02,2,1\n0.03,1,2\n", {"--envelope", "--synergies", "3"},
         "--synergies 3: more than the 2 channels of "},
        {"time_s,a,b\n0,1,2\n0.01,1,2\n0.02,2,1\n", {"--envelope", "--channels", "a,zz"},
         "x.csv:1: no channel or muscle named 'zz'"},
        {"time_s,a,b\n0,1,2\n0.01,1,2\n0.02,2,1\n", {"--envelope", "--keep", "q"}, "--keep: no channel or muscle named 'q'"},
        {"time_s,a,b\n0,1,2\n0.01,1,2\n0.02,2,1\n", {"--envelope", "--keep", "a=x,b=x"},
         "--keep: muscle name 'x' given twice"},
        {"time_s,a,b\n0,1,2\n0.01,1,2\n0.03,2,1\n", {"--envelope"}, "x.csv:4:1 (time_s): step"},
        {"time_s,a,b\n0,1,2\n0.01,1,2\n0.02,2,1\n", {0}, "x.csv:2:1 (time_s): sampled at 100 Hz"},
        {"time_s,a,b\n0,1,2\n0.01,1,x\n", {0}, "x.csv:3:3 (b): 'x' is not a number"},
        {"time_s,a,b\n0,1,0\n0.01,1,0\n0.02,2,0\n", {"--envelope"}, "x.csv:1:3 (b): the channel's envelope is zero"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        write_file(tmp(f, "x.csv"), cases[i].csv);
        const char *args[12] = {"--emg", f, "--out", out};
        int na = 4;
        for (int e = 0; e < 4 && cases[i].extra[e]; e++)
            args[na++] = cases[i].extra[e];
        int rc = run(msg, sizeof msg, na, args);
        if (rc != MSYN_EXIT_BAD_INPUT || !strstr(msg, cases[i].want))
            fprintf(stderr, "case %zu: exit %d, message: %s(wanted '%s')\n", i, rc, msg, cases[i].want);
        assert_int_equal(rc, MSYN_EXIT_BAD_INPUT);
        assert_non_null(strstr(msg, cases[i].want));
        assert_non_null(strstr(msg, "msyn extract: "));
        assert_false(exists(w)); // nothing written
    }
    const char *both[] = {"--emg", PYOMECA, "--out", out, "--synergies", "2", "--vaf", "0.9"};
    assert_int_equal(run(msg, sizeof msg, 8, both), MSYN_EXIT_BAD_INPUT);
    const char *none[] = {"--out", out};
    assert_int_equal(run(msg, sizeof msg, 2, none), MSYN_EXIT_BAD_INPUT);
    const char *missing[] = {"--emg", "/nonexistent/e.csv", "--out", out};
    assert_int_equal(run(msg, sizeof msg, 4, missing), MSYN_EXIT_BAD_INPUT);
    assert_non_null(strstr(msg, "/nonexistent/e.csv: cannot open"));
    assert_false(exists(w));
}

static void synergy_files(void **s)
{
    (void)s;
    const char *names[] = {"m1", "m2", "m3"};
    msyn_synergy_set a, b, c;
    char err[512], w[256], cp[256];
    assert_int_equal(msyn_synergy_set_init(&a, 3, 2, 4, names), 0);
    for (int i = 0; i < 6; i++)
        a.W[i] = 0.1 * i + 1.0 / 3.0;
    for (int i = 0; i < 8; i++)
        a.C[i] = 0.25 * i;
    for (int i = 0; i < 4; i++)
        a.time[i] = 0.01 * i;
    assert_int_equal(msyn_synergy_set_write(&a, tmp(w, "W.csv"), tmp(cp, "C.csv"), err, sizeof err), 0);
    assert_int_equal(msyn_synergy_set_read(&b, w, cp, err, sizeof err), 0);
    assert_int_equal(b.n_muscles, 3);
    assert_int_equal(b.n_synergies, 2);
    assert_int_equal(b.n_samples, 4);
    for (int i = 0; i < 6; i++)
        assert_true(fabs(b.W[i] - a.W[i]) < 1e-9);
    for (int i = 0; i < 8; i++)
        assert_true(fabs(b.C[i] - a.C[i]) < 1e-9);
    assert_string_equal(b.muscles[2], "m3");
    const char *keep[] = {"m3", "m1"};
    assert_int_equal(msyn_synergy_set_select(&b, keep, NULL, 2, &c, err, sizeof err), 0);
    assert_true(c.W[0] == b.W[4] && c.W[3] == b.W[1]);
    assert_string_equal(c.muscles[0], "m3");
    msyn_synergy_set_free(&c);
    const char *as[] = {"wrist_flexor", "deltoid"};
    assert_int_equal(msyn_synergy_set_select(&b, keep, as, 2, &c, err, sizeof err), 0);
    assert_string_equal(c.muscles[1], "deltoid");
    assert_true(c.W[2] == b.W[0]);
    msyn_synergy_set_free(&c);
    const char *as2[] = {"x", "x"};
    assert_int_equal(msyn_synergy_set_select(&b, keep, as2, 2, &c, err, sizeof err), MSYN_EINVAL);
    const char *bad[] = {"m1", "m9"};
    assert_int_equal(msyn_synergy_set_select(&b, bad, NULL, 2, &c, err, sizeof err), MSYN_EINVAL);
    assert_non_null(strstr(err, "'m9'"));
    const char *twice[] = {"m1", "m1"};
    assert_int_equal(msyn_synergy_set_select(&b, twice, NULL, 2, &c, err, sizeof err), MSYN_EINVAL);
    msyn_synergy_set_free(&b);
    // a negative weight is named by line and column
    write_file(w, "muscle,w1,w2\nm1,0.5,0.2\nm2,0.1,-0.3\n");
    assert_int_equal(msyn_synergy_set_read(&b, w, NULL, err, sizeof err), MSYN_EPARSE);
    assert_non_null(strstr(err, "W.csv:3:3 (w2)"));
    // C with another N than W
    write_file(w, "muscle,w1,w2\nm1,0.5,0.2\n");
    write_file(cp, "time_s,c1\n0,1\n");
    assert_int_equal(msyn_synergy_set_read(&b, w, cp, err, sizeof err), MSYN_EPARSE);
    msyn_synergy_set_free(&a);

    char **v;
    int n;
    assert_int_equal(msyn_split_names(" a , bb,c", &v, &n), 0);
    assert_int_equal(n, 3);
    assert_string_equal(v[0], "a");
    assert_string_equal(v[1], "bb");
    assert_string_equal(v[2], "c");
    free(v);
    assert_int_equal(msyn_split_names("a,,b", &v, &n), MSYN_EINVAL);
}

static int setup(void **s)
{
    (void)s;
    strcpy(tmpdir, "/tmp/msyn_extract_XXXXXX");
    return mkdtemp(tmpdir) ? 0 : -1;
}

static int teardown(void **s)
{
    (void)s;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

// Two envelope trials of a planted rank-1 A = w c(t), w = (1, 2, 4): N = 1
// recovers it (VAF 1), each channel divided by its maximum 4 w_i, the second
// trial's times following the first's one sample on, the kept rows renamed;
// a channel zero throughout is named.
static void trials_planted(void **s)
{
    (void)s;
    const double w[3] = {1, 2, 4}, c1[4] = {1, 2, 3, 4}, c2[3] = {3, 1, 2};
    double d1[12], d2[9];
    for (int i = 0; i < 3; i++) {
        for (int t = 0; t < 4; t++)
            d1[i * 4 + t] = w[i] * c1[t];
        for (int t = 0; t < 3; t++)
            d2[i * 3 + t] = w[i] * c2[t];
    }
    msyn_emg_trial tr[2] = {{d1, 4, 10.0}, {d2, 3, 10.0}};
    const char *names[3] = {"a", "b", "c"}, *keep[2] = {"c", "a"}, *as[2] = {"m1", "m2"};
    msyn_trials_def d = msyn_default_trials_def();
    d.envelope = 1;
    d.extract.n_synergies = 1;
    d.keep = keep, d.keep_as = as, d.n_keep = 2;
    msyn_trials_result r;
    char err[256];
    assert_int_equal(msyn_extract_trials(tr, 2, 3, names, &d, &r, err, sizeof err), 0);
    assert_int_equal(r.n_samples, 7);
    assert_float_equal(r.rate, 10.0, 0);
    assert_float_equal(r.nmf.vaf, 1.0, 1e-9);
    for (int i = 0; i < 3; i++)
        assert_float_equal(r.scale[i], 4 * w[i], 1e-12);
    const double times[7] = {0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
    for (int t = 0; t < 7; t++)
        assert_float_equal(r.all.time[t], times[t], 1e-12);
    // normalised rows are all c(t) / 4: W's column (unit max) is (1, 1, 1)
    for (int i = 0; i < 3; i++)
        assert_float_equal(r.all.W[i], 1.0, 1e-6);
    assert_float_equal(r.all.C[0], 0.25, 1e-6);
    assert_float_equal(r.all.C[4], 0.75, 1e-6);
    assert_string_equal(r.kept.muscles[0], "m1");
    assert_int_equal(r.kept.n_muscles, 2);
    assert_float_equal(r.vaf_kept, 1.0, 1e-9);
    msyn_trials_result_free(&r);
    for (int t = 0; t < 3; t++)
        d2[1 * 3 + t] = 0.0, d1[1 * 4 + t] = 0.0;
    d1[1 * 4 + 3] = 0.0;
    d.n_keep = 0;
    assert_int_equal(msyn_extract_trials(tr, 2, 3, names, &d, &r, err, sizeof err), MSYN_EINVAL);
    assert_int_equal(r.failed_channel, 1);
    assert_non_null(strstr(err, "zero throughout"));
    msyn_trials_result_free(&r);
    d1[0] = -1.0; // not an envelope
    assert_int_equal(msyn_extract_trials(tr, 2, 3, names, &d, &r, err, sizeof err), MSYN_EINVAL);
    assert_int_equal(r.failed_trial, 0);
    assert_int_equal(r.failed_channel, 0);
    msyn_trials_result_free(&r);
    tr[1].fs = 20.0; // rates that differ, no common rate given
    assert_int_equal(msyn_extract_trials(tr, 2, 3, names, &d, &r, err, sizeof err), MSYN_EINVAL);
    assert_non_null(strstr(err, "20 Hz"));
    msyn_trials_result_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pyomeca_end_to_end),
        cmocka_unit_test(cli_outputs),
        cmocka_unit_test(cli_bad_input),
        cmocka_unit_test(synergy_files),
        cmocka_unit_test(trials_planted),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
