#include "csv_table.h"
#include "atomic_write.h"
#include "errors.h"
#include "text_file.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

// Split s in place at commas; trims blanks and a trailing CR. Returns the cell count.
static int split(char *s, char **cells, int max)
{
    int k = 0;
    for (char *p = s;;) {
        char *c = strchr(p, ',');
        if (c)
            *c = '\0';
        while (*p == ' ' || *p == '\t')
            p++;
        char *e = p + strlen(p);
        while (e > p && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r'))
            *--e = '\0';
        if (k < max)
            cells[k] = p;
        k++;
        if (!c)
            return k;
        p = c + 1;
    }
}

static int count_cells(const char *s)
{
    int k = 1;
    for (; *s; s++)
        k += *s == ',';
    return k;
}

static int blank(const char *s)
{
    for (; *s; s++)
        if (*s != ' ' && *s != '\t' && *s != '\r')
            return 0;
    return 1;
}

static char *dup(const char *s)
{
    char *d = malloc(strlen(s) + 1);
    return d ? strcpy(d, s) : NULL;
}

typedef struct named {
    const char *name;
    int index;
} named;

static int by_name(const void *a, const void *b)
{
    const named *x = a, *y = b;
    int c = strcmp(x->name, y->name);
    return c ? c : (x->index > y->index) - (x->index < y->index);
}

// Index of the first name equal to an earlier one, -1 if all differ, -2 out of memory.
// Sorting keeps this O(n log n): a header may have many thousands of columns.
static int first_repeat(char *const *names, int n)
{
    if (n < 32) {
        for (int c = 1; c < n; c++)
            for (int d = 0; d < c; d++)
                if (!strcmp(names[d], names[c]))
                    return c;
        return -1;
    }
    named *v = malloc(sizeof(named) * (size_t)n);
    int first = -1;
    if (!v)
        return -2;
    for (int i = 0; i < n; i++)
        v[i] = (named){names[i], i};
    qsort(v, (size_t)n, sizeof v[0], by_name);
    for (int i = 1; i < n; i++)
        if (!strcmp(v[i].name, v[i - 1].name) && (first < 0 || v[i].index < first))
            first = v[i].index;
    free(v);
    return first;
}

int msyn_table_read(const char *path, int with_labels, msyn_table *t, char *err, size_t n)
{
    memset(t, 0, sizeof *t);
    int rc = 0;
    char *buf = msyn_read_text_file(path, "CSV", err, n, &rc);
    if (!buf)
        return rc;
    char *line = buf, *next;
    int lineno = 1;
    next = strchr(line, '\n');
    if (next)
        *next++ = '\0';
    if (blank(line)) {
        free(buf);
        return msyn_fail(err, n, MSYN_EPARSE, "%s:1: empty file or empty header line", path);
    }
    int ncell = count_cells(line);
    int off = with_labels ? 1 : 0;
    if (ncell - off < 1) {
        free(buf);
        return msyn_fail(err, n, MSYN_EPARSE, "%s:1: header has no data column", path);
    }
    char **cells = malloc(sizeof(char *) * (size_t)ncell);
    // Rows grow by doubling; start small for wide tables so a long header alone allocates little.
    size_t cap = ncell <= 64 ? 1024 : (size_t)(65536 / ncell) + 1;
    t->n_cols = ncell - off;
    t->names = calloc((size_t)t->n_cols, sizeof(char *));
    t->data = malloc(sizeof(double) * cap * (size_t)t->n_cols);
    t->row_line = malloc(sizeof(int) * cap);
    if (with_labels)
        t->row_label = malloc(sizeof(char *) * cap);
    if (!cells || !t->names || !t->data || !t->row_line || (with_labels && !t->row_label)) {
        rc = msyn_fail(err, n, MSYN_ENOMEM, "%s: out of memory", path);
        goto done;
    }
    split(line, cells, ncell);
    if (with_labels)
        t->label_header = dup(cells[0]);
    for (int c = 0; c < t->n_cols; c++) {
        if (!cells[c + off][0]) {
            rc = msyn_fail(err, n, MSYN_EPARSE, "%s:1:%d: empty column name", path, c + off + 1);
            goto done;
        }
        if (!(t->names[c] = dup(cells[c + off]))) {
            rc = msyn_fail(err, n, MSYN_ENOMEM, "%s: out of memory", path);
            goto done;
        }
    }
    int again = first_repeat(t->names, t->n_cols);
    if (again == -2) {
        rc = msyn_fail(err, n, MSYN_ENOMEM, "%s: out of memory", path);
        goto done;
    }
    if (again >= 0) {
        rc = msyn_fail(err, n, MSYN_EPARSE, "%s:1:%d: column '%s' appears twice", path,
                       again + off + 1, t->names[again]);
        goto done;
    }
    for (line = next; line; line = next) {
        lineno++;
        next = strchr(line, '\n');
        if (next)
            *next++ = '\0';
        if (blank(line))
            continue;
        int k = count_cells(line);
        if (k != ncell) {
            // Name the column where the row goes wrong: the first extra or missing field.
            rc = msyn_fail(err, n, MSYN_EPARSE, "%s:%d: %d fields, the header has %d (column %d is %s)",
                           path, lineno, k, ncell, (k < ncell ? k : ncell) + 1,
                           k < ncell ? "missing" : "extra");
            goto done;
        }
        if ((size_t)t->n_rows == cap) {
            cap *= 2;
            double *nd = realloc(t->data, sizeof(double) * cap * (size_t)t->n_cols);
            if (nd)
                t->data = nd;
            char **nl = with_labels ? realloc(t->row_label, sizeof(char *) * cap) : NULL;
            if (nl)
                t->row_label = nl;
            int *nr = realloc(t->row_line, sizeof(int) * cap);
            if (nr)
                t->row_line = nr;
            if (!nd || !nr || (with_labels && !nl)) {
                rc = msyn_fail(err, n, MSYN_ENOMEM, "%s: out of memory", path);
                goto done;
            }
        }
        split(line, cells, ncell);
        if (with_labels)
            t->row_label[t->n_rows] = dup(cells[0]);
        double *row = t->data + (size_t)t->n_rows * (size_t)t->n_cols;
        t->row_line[t->n_rows] = lineno;
        t->n_rows++;
        for (int c = 0; c < t->n_cols; c++) {
            const char *s = cells[c + off];
            char *end;
            errno = 0;
            double v = strtod(s, &end);
            if (!s[0] || *end) {
                rc = msyn_fail(err, n, MSYN_EPARSE, "%s:%d:%d (%s): '%s' is not a number", path,
                               lineno, c + off + 1, t->names[c], s);
                goto done;
            }
            if (!isfinite(v)) {
                rc = msyn_fail(err, n, MSYN_EPARSE, "%s:%d:%d (%s): '%s' is not finite", path,
                               lineno, c + off + 1, t->names[c], s);
                goto done;
            }
            row[c] = v;
        }
    }
    if (t->n_rows == 0)
        rc = msyn_fail(err, n, MSYN_EPARSE, "%s:2: no data rows after the header", path);
done:
    free(cells);
    free(buf);
    if (rc)
        msyn_table_free(t);
    return rc;
}

int msyn_table_check_time(const msyn_table *t, const char *path, int min_rows, char *err, size_t n)
{
    if (t->n_cols < 1 || strcmp(t->names[0], "time_s") != 0)
        return msyn_fail(err, n, MSYN_EPARSE, "%s:1:1: first column must be 'time_s', not '%s'", path,
                         t->n_cols ? t->names[0] : "");
    if (t->n_rows < min_rows)
        return msyn_fail(err, n, MSYN_EPARSE, "%s: %d samples, at least %d needed", path, t->n_rows,
                         min_rows);
    for (int r = 1; r < t->n_rows; r++)
        if (!(t->data[(size_t)r * (size_t)t->n_cols] > t->data[(size_t)(r - 1) * (size_t)t->n_cols]))
            return msyn_fail(err, n, MSYN_EPARSE,
                             "%s:%d:1 (time_s): time %g does not increase (previous %g)", path,
                             msyn_table_line(t, r), t->data[(size_t)r * (size_t)t->n_cols],
                             t->data[(size_t)(r - 1) * (size_t)t->n_cols]);
    return 0;
}

int msyn_table_check_min(const msyn_table *t, const char *path, int first_col, double min,
                         char *err, size_t n)
{
    int off = t->row_label ? 2 : 1; // file columns count from 1, after any label column
    for (int r = 0; r < t->n_rows; r++)
        for (int c = first_col; c < t->n_cols; c++) {
            double v = t->data[(size_t)r * (size_t)t->n_cols + (size_t)c];
            if (v < min)
                return msyn_fail(err, n, MSYN_EPARSE, "%s:%d:%d (%s): %g is below %g", path,
                                 msyn_table_line(t, r), c + off, t->names[c], v, min);
        }
    return 0;
}

int msyn_table_line(const msyn_table *t, int row)
{
    return t->row_line ? t->row_line[row] : row + 2;
}

int msyn_table_column(const msyn_table *t, const char *name)
{
    for (int c = 0; c < t->n_cols; c++)
        if (strcmp(t->names[c], name) == 0)
            return c;
    return -1;
}

int msyn_table_init(msyn_table *t, int n_rows, int n_cols, const char *const *names,
                    const char *label_header, const char *const *row_labels)
{
    memset(t, 0, sizeof *t);
    t->n_rows = n_rows;
    t->n_cols = n_cols;
    t->names = calloc((size_t)n_cols, sizeof(char *));
    t->data = calloc((size_t)n_rows * (size_t)n_cols + 1, sizeof(double));
    if (!t->names || !t->data)
        goto oom;
    for (int c = 0; c < n_cols; c++)
        if (!(t->names[c] = dup(names[c])))
            goto oom;
    if (row_labels) {
        t->label_header = dup(label_header ? label_header : "name");
        t->row_label = calloc((size_t)n_rows, sizeof(char *));
        if (!t->label_header || !t->row_label)
            goto oom;
        for (int r = 0; r < n_rows; r++)
            if (!(t->row_label[r] = dup(row_labels[r])))
                goto oom;
    }
    return 0;
oom:
    msyn_table_free(t);
    return MSYN_ENOMEM;
}

int msyn_table_write(const char *path, const msyn_table *t, int digits, char *err, size_t n)
{
    msyn_atomic_file f;
    int rc = msyn_atomic_open(&f, path, err, n);
    if (rc)
        return rc;
    if (t->row_label)
        fprintf(f.fp, "%s,", t->label_header ? t->label_header : "name");
    for (int c = 0; c < t->n_cols; c++)
        fprintf(f.fp, "%s%s", t->names[c], c + 1 < t->n_cols ? "," : "\n");
    for (int r = 0; r < t->n_rows; r++) {
        if (t->row_label)
            fprintf(f.fp, "%s,", t->row_label[r]);
        for (int c = 0; c < t->n_cols; c++)
            fprintf(f.fp, "%.*g%s", digits, t->data[(size_t)r * (size_t)t->n_cols + (size_t)c],
                    c + 1 < t->n_cols ? "," : "\n");
    }
    return msyn_atomic_commit(&f, err, n);
}

void msyn_table_free(msyn_table *t)
{
    if (t->names)
        for (int c = 0; c < t->n_cols; c++)
            free(t->names[c]);
    if (t->row_label)
        for (int r = 0; r < t->n_rows; r++)
            free(t->row_label[r]);
    free(t->names);
    free(t->row_label);
    free(t->label_header);
    free(t->data);
    free(t->row_line);
    memset(t, 0, sizeof *t);
}
