// Comparing two batch output folders file by file, timings aside: JSON files
// without the keys naming seconds, summary.csv without its seconds column,
// every other file byte for byte (test_batch, tests/mpi/test_mpi).
#ifndef MSYN_TEST_BATCH_OUTPUTS_H
#define MSYN_TEST_BATCH_OUTPUTS_H

#include <dirent.h>
#include <json.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

// A JSON file without its timings (every key naming seconds), as text.
static char *json_sans_seconds(const char *path)
{
    json_object *o = json_object_from_file(path);
    assert_non_null(o);
    json_object *stack[64];
    int top = 0;
    stack[top++] = o;
    while (top) {
        json_object *x = stack[--top];
        if (json_object_is_type(x, json_type_array)) {
            for (size_t i = 0; i < json_object_array_length(x) && top < 64; i++)
                stack[top++] = json_object_array_get_idx(x, i);
        } else if (json_object_is_type(x, json_type_object)) {
            char *drop[32];
            int nd = 0;
            json_object_object_foreach(x, k, v) {
                if (strstr(k, "seconds") && nd < 32)
                    drop[nd++] = k;
                else if (top < 64)
                    stack[top++] = v;
            }
            for (int i = 0; i < nd; i++)
                json_object_object_del(x, drop[i]);
        }
    }
    char *s = strdup(json_object_to_json_string(o));
    json_object_put(o);
    return s;
}

// A file's bytes; summary.csv without its seconds column (the 13th).
static char *file_text(const char *path, size_t *len)
{
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    assert_int_equal(fread(s, 1, (size_t)n, fp), (size_t)n);
    s[n] = '\0';
    fclose(fp);
    *len = (size_t)n;
    if (strstr(path, "summary.csv")) {
        char *w = s;
        int field = 0;
        for (char *r = s; *r; r++) {
            if (*r == '\n')
                field = 0;
            else if (*r == ',' && field < 13)
                field++;
            if (field != 12)
                *w++ = *r;
        }
        *w = '\0';
        *len = (size_t)(w - s);
    }
    return s;
}

// Every file of folder a (recursively one level: job folders) as in b, timings aside.
static void expect_same_outputs(const char *a, const char *b, int depth)
{
    DIR *d = opendir(a);
    assert_non_null(d);
    int files = 0;
    for (struct dirent *e; (e = readdir(d));) {
        if (e->d_name[0] == '.')
            continue;
        char pa[1024], pb[1024];
        snprintf(pa, sizeof pa, "%s/%s", a, e->d_name);
        snprintf(pb, sizeof pb, "%s/%s", b, e->d_name);
        struct stat st;
        assert_int_equal(stat(pa, &st), 0);
        if (S_ISDIR(st.st_mode)) {
            assert_true(depth == 0);
            expect_same_outputs(pa, pb, depth + 1);
            continue;
        }
        assert_int_equal(access(pb, F_OK), 0);
        if (strstr(e->d_name, ".json")) {
            char *x = json_sans_seconds(pa), *y = json_sans_seconds(pb);
            if (strcmp(x, y))
                fprintf(stderr, "differs: %s\n", pa);
            assert_string_equal(x, y);
            free(x), free(y);
        } else {
            size_t nx, ny;
            char *x = file_text(pa, &nx), *y = file_text(pb, &ny);
            if (nx != ny || memcmp(x, y, nx))
                fprintf(stderr, "differs: %s\n", pa);
            assert_int_equal(nx, ny);
            assert_memory_equal(x, y, nx);
            free(x), free(y);
        }
        files++;
    }
    closedir(d);
    assert_true(files > 0);
}

#endif
