// libFuzzer: numeric CSV tables (msyn_table_read with and without a label
// column, msyn_table_check_time, msyn_table_check_min) and the write/read round trip.
#include "csv_table.h"
#include "errors.h"
#include "fuzz.h"

#include <math.h>

static void round_trip(const msyn_table *t, int labels)
{
    char err[512];
    const char *p = fuzz_path(1, ".csv");
    FUZZ_CHECK(msyn_table_write(p, t, 17, err, sizeof err) == 0);
    msyn_table u;
    int rc = msyn_table_read(p, labels, &u, err, sizeof err);
    if (rc)
        fprintf(stderr, "re-read: %s\n", err);
    FUZZ_CHECK(rc == 0);
    FUZZ_CHECK(u.n_rows == t->n_rows && u.n_cols == t->n_cols);
    for (int c = 0; c < t->n_cols; c++)
        FUZZ_CHECK(strcmp(u.names[c], t->names[c]) == 0);
    for (int r = 0; r < t->n_rows; r++) {
        if (labels)
            FUZZ_CHECK(strcmp(u.row_label[r], t->row_label[r]) == 0);
        for (int c = 0; c < t->n_cols; c++)
            FUZZ_CHECK(u.data[(size_t)r * (size_t)u.n_cols + (size_t)c] ==
                       t->data[(size_t)r * (size_t)t->n_cols + (size_t)c]);
    }
    msyn_table_free(&u);
    remove(p);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *p = fuzz_file(0, ".csv", data, size);
    char err[512];
    for (int labels = 0; labels < 2; labels++) {
        msyn_table t;
        err[0] = '\0';
        int rc = msyn_table_read(p, labels, &t, err, sizeof err);
        if (rc) {
            FUZZ_CHECK(rc == MSYN_EPARSE || rc == MSYN_EIO || rc == MSYN_ENOMEM);
            FUZZ_CHECK(strncmp(err, p, strlen(p)) == 0); // every message names the file
            continue;
        }
        FUZZ_CHECK(t.n_rows >= 1 && t.n_cols >= 1);
        FUZZ_CHECK(!labels == !t.row_label);
        for (size_t i = 0; i < (size_t)t.n_rows * (size_t)t.n_cols; i++)
            FUZZ_CHECK(isfinite(t.data[i]));
        for (int r = 0; r < t.n_rows; r++)
            FUZZ_CHECK(msyn_table_line(&t, r) >= 2 && (r == 0 || msyn_table_line(&t, r) > msyn_table_line(&t, r - 1)));
        for (int c = 0; c < t.n_cols && c < 64; c++)
            FUZZ_CHECK(msyn_table_column(&t, t.names[c]) == c); // names are distinct
        rc = msyn_table_check_time(&t, p, 2, err, sizeof err);
        FUZZ_CHECK(rc == 0 || rc == MSYN_EPARSE);
        rc = msyn_table_check_min(&t, p, 0, 0.0, err, sizeof err);
        FUZZ_CHECK(rc == 0 || rc == MSYN_EPARSE);
        round_trip(&t, labels);
        msyn_table_free(&t);
    }
    remove(p);
    return 0;
}
