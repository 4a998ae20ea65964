// CSV tables: round trip, labels, and every malformed input named by file, line and column.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "test_dir.h"
#include "csv_table.h"
#include "errors.h"


static const char *write_file(const char *name, const char *text)
{
    static char path[256];
    snprintf(path, sizeof path, "%s/%s", test_dir, name);
    FILE *fp = fopen(path, "w");
    fputs(text, fp);
    fclose(fp);
    return path;
}

static void round_trip(void **s)
{
    (void)s;
    const char *p = write_file("a.csv", "time_s, q_deg\r\n0,1.5\n0.01,-2e-3\n\n0.02,3\n");
    msyn_table t;
    char err[256];
    assert_int_equal(msyn_table_read(p, 0, &t, err, sizeof err), 0);
    assert_int_equal(t.n_rows, 3);
    assert_int_equal(t.n_cols, 2);
    assert_string_equal(t.names[1], "q_deg");
    assert_true(t.data[3] == -2e-3);
    assert_int_equal(msyn_table_check_time(&t, p, 2, err, sizeof err), 0);
    assert_int_equal(msyn_table_column(&t, "q_deg"), 1);
    assert_int_equal(msyn_table_column(&t, "x"), -1);
    assert_int_equal(msyn_table_line(&t, 2), 5); // the blank line 4 is skipped
    char out[256];
    snprintf(out, sizeof out, "%s/b.csv", test_dir);
    assert_int_equal(msyn_table_write(out, &t, 17, err, sizeof err), 0);
    msyn_table u;
    assert_int_equal(msyn_table_read(out, 0, &u, err, sizeof err), 0);
    assert_memory_equal(t.data, u.data, sizeof(double) * 6);
    msyn_table_free(&t);
    msyn_table_free(&u);
}

static void labels(void **s)
{
    (void)s;
    const char *p = write_file("w.csv", "muscle,w1,w2\nDeltA,0.5,0\nBic,0.1,1\n");
    msyn_table t;
    char err[256];
    assert_int_equal(msyn_table_read(p, 1, &t, err, sizeof err), 0);
    assert_int_equal(t.n_cols, 2);
    assert_string_equal(t.label_header, "muscle");
    assert_string_equal(t.row_label[1], "Bic");
    assert_true(t.data[2] == 0.1);
    msyn_table_free(&t);
}

static void malformed(void **s)
{
    (void)s;
    struct {
        const char *text, *message;
        int time_check;
    } cases[] = {
        {"", ":1: empty file", 0},
        {"time_s,a\n0,1\n1,2,3\n", "a.csv:3: 3 fields, the header has 2", 0},
        {"time_s,a\n0,x1\n", "a.csv:2:2 (a): 'x1' is not a number", 0},
        {"time_s,a\n0,nan\n", "a.csv:2:2 (a): 'nan' is not finite", 0},
        {"time_s,a\n0,inf\n", "'inf' is not finite", 0},
        {"time_s,a\n0,\n", "a.csv:2:2 (a): '' is not a number", 0},
        {"time_s,a,a\n0,1,2\n", "a.csv:1:3: column 'a' appears twice", 0},
        {"time_s,,b\n0,1,2\n", "a.csv:1:2: empty column name", 0},
        {"time_s,a\n", "a.csv:2: no data rows", 0},
        {"t,a\n0,1\n1,2\n", "a.csv:1:1: first column must be 'time_s'", 1},
        {"time_s,a\n0,1\n\n0,2\n", "a.csv:4:1 (time_s): time 0 does not increase", 1},
        {"time_s,a\n0,1\n", "a.csv: 1 samples, at least 2 needed", 1},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const char *p = write_file("a.csv", cases[i].text);
        msyn_table t;
        char err[256] = "";
        int rc = msyn_table_read(p, 0, &t, err, sizeof err);
        if (cases[i].time_check) {
            assert_int_equal(rc, 0);
            rc = msyn_table_check_time(&t, p, 2, err, sizeof err);
            msyn_table_free(&t);
        }
        assert_int_equal(rc, MSYN_EPARSE);
        if (!strstr(err, cases[i].message))
            fail_msg("case %zu: '%s' lacks '%s'", i, err, cases[i].message);
    }
    msyn_table t;
    char err[256];
    assert_int_equal(msyn_table_read("/nonexistent/x.csv", 0, &t, err, sizeof err), MSYN_EIO);
    assert_non_null(strstr(err, "/nonexistent/x.csv: cannot open"));
}

static void failed_write_leaves_nothing(void **s)
{
    (void)s;
    msyn_table t;
    const char *names[] = {"time_s"};
    assert_int_equal(msyn_table_init(&t, 1, 1, names, NULL, NULL), 0);
    char err[256];
    assert_int_equal(msyn_table_write("/nonexistent/test_dir/out.csv", &t, 9, err, sizeof err), MSYN_EIO);
    assert_non_null(strstr(err, "cannot write"));
    msyn_table_free(&t);
}

// Found by fuzzing: a header of many columns allocated rows for 1024 lines of it up
// front (gigabytes for a few MB of commas) and compared every name with every other.
static char *wide_text(int cols, const char *last)
{
    char *text = malloc((size_t)cols * 16);
    assert_non_null(text);
    size_t k = 0;
    for (int c = 0; c < cols - 1; c++)
        k += (size_t)sprintf(text + k, "%sc%d", c ? "," : "", c);
    k += (size_t)sprintf(text + k, ",%s\n", last);
    for (int c = 0; c < cols; c++)
        k += (size_t)sprintf(text + k, "%s%d", c ? "," : "", c % 7);
    sprintf(text + k, "\n");
    return text;
}

static void wide_header(void **s)
{
    (void)s;
    enum { COLS = 200000 };
    msyn_table t;
    char err[256], *text = wide_text(COLS, "last");
    const char *p = write_file("wide.csv", text);
    free(text);
    assert_int_equal(msyn_table_read(p, 0, &t, err, sizeof err), 0);
    assert_int_equal(t.n_cols, COLS);
    assert_int_equal(t.n_rows, 1);
    assert_true(t.data[COLS - 1] == (COLS - 1) % 7);
    msyn_table_free(&t);
    // A repeat far from its first use is still found, at the later column.
    text = wide_text(COLS, "c5");
    p = write_file("wide.csv", text);
    free(text);
    assert_int_equal(msyn_table_read(p, 0, &t, err, sizeof err), MSYN_EPARSE);
    assert_non_null(strstr(err, "wide.csv:1:200000: column 'c5' appears twice"));
    // Of several repeats the first (leftmost second use) is reported.
    p = write_file("dup.csv", "a,b,c,d,e,f,g,h,i,j,k,l,m,n,o,p,q,r,s,t,u,v,w,x,y,z,"
                              "a1,b1,c1,d1,e1,f1,g1,h1,q,b1,z\n"
                              "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,"
                              "0,0,0,0,0,0,0,0,0,0,0\n");
    assert_int_equal(msyn_table_read(p, 0, &t, err, sizeof err), MSYN_EPARSE);
    assert_non_null(strstr(err, "dup.csv:1:35: column 'q' appears twice"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(round_trip), cmocka_unit_test(labels),
                                       cmocka_unit_test(malformed),
                                       cmocka_unit_test(failed_write_leaves_nothing),
                                       cmocka_unit_test(wide_header)};
    return cmocka_run_group_tests(tests, test_dir_setup, test_dir_teardown);
}
