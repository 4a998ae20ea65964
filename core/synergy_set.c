#include "synergy_set.h"
#include "csv_table.h"
#include "errors.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *dup(const char *s)
{
    char *d = malloc(strlen(s) + 1);
    return d ? strcpy(d, s) : NULL;
}

int msyn_synergy_set_init(msyn_synergy_set *s, int m, int k, int n, const char *const *muscles)
{
    memset(s, 0, sizeof *s);
    if (m < 1 || k < 1 || n < 0)
        return MSYN_EINVAL;
    s->n_muscles = m, s->n_synergies = k, s->n_samples = n;
    s->muscles = calloc((size_t)m, sizeof(char *));
    s->W = calloc((size_t)m * (size_t)k, sizeof(double));
    if (n > 0) {
        s->time = calloc((size_t)n, sizeof(double));
        s->C = calloc((size_t)k * (size_t)n, sizeof(double));
    }
    int bad = !s->muscles || !s->W || (n > 0 && (!s->time || !s->C));
    for (int i = 0; i < m && !bad; i++)
        bad = !(s->muscles[i] = dup(muscles[i]));
    if (bad) {
        msyn_synergy_set_free(s);
        return MSYN_ENOMEM;
    }
    return 0;
}

void msyn_synergy_set_free(msyn_synergy_set *s)
{
    if (s->muscles)
        for (int i = 0; i < s->n_muscles; i++)
            free(s->muscles[i]);
    free(s->muscles);
    free(s->W);
    free(s->time);
    free(s->C);
    memset(s, 0, sizeof *s);
}

// Column names prefix1..prefixK, in one block the caller frees.
static char **numbered(const char *first, const char *prefix, int k)
{
    size_t each = strlen(prefix) + 12, head = strlen(first) + 1;
    char **v = malloc(sizeof(char *) * (size_t)(k + 1) + head + each * (size_t)k);
    if (!v)
        return NULL;
    char *p = (char *)(v + k + 1);
    v[0] = strcpy(p, first);
    p += head;
    for (int j = 0; j < k; j++, p += each) {
        snprintf(p, each, "%s%d", prefix, j + 1);
        v[j + 1] = p;
    }
    return v;
}

int msyn_synergy_set_write(const msyn_synergy_set *s, const char *w_path, const char *c_path,
                           char *err, size_t n)
{
    int m = s->n_muscles, k = s->n_synergies, T = s->n_samples;
    char **names = numbered("time_s", "c", k);
    char **wn = numbered("muscle", "w", k);
    if (!names || !wn) {
        free(names), free(wn);
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    }
    msyn_table t;
    int rc = msyn_table_init(&t, m, k, (const char *const *)wn + 1, "muscle",
                             (const char *const *)s->muscles);
    if (!rc) {
        memcpy(t.data, s->W, sizeof(double) * (size_t)m * (size_t)k);
        rc = msyn_table_write(w_path, &t, 10, err, n);
        msyn_table_free(&t);
    } else
        msyn_fail(err, n, rc, "out of memory");
    if (!rc && c_path && s->C && T > 0) {
        if (!(rc = msyn_table_init(&t, T, k + 1, (const char *const *)names, NULL, NULL))) {
            for (int r = 0; r < T; r++) {
                t.data[(size_t)r * (size_t)(k + 1)] = s->time[r];
                for (int j = 0; j < k; j++)
                    t.data[(size_t)r * (size_t)(k + 1) + 1 + (size_t)j] =
                        s->C[(size_t)j * (size_t)T + (size_t)r];
            }
            rc = msyn_table_write(c_path, &t, 10, err, n);
            msyn_table_free(&t);
        } else
            msyn_fail(err, n, rc, "out of memory");
    }
    free(names), free(wn);
    return rc;
}

int msyn_synergy_set_read(msyn_synergy_set *s, const char *w_path, const char *c_path, char *err,
                          size_t n)
{
    memset(s, 0, sizeof *s);
    msyn_table w, c;
    memset(&c, 0, sizeof c);
    int rc = msyn_table_read(w_path, 1, &w, err, n);
    if (rc)
        return rc;
    if ((rc = msyn_table_check_min(&w, w_path, 0, 0.0, err, n)))
        goto done;
    int T = 0;
    if (c_path) {
        if ((rc = msyn_table_read(c_path, 0, &c, err, n)) ||
            (rc = msyn_table_check_time(&c, c_path, 1, err, n)) ||
            (rc = msyn_table_check_min(&c, c_path, 1, 0.0, err, n)))
            goto done;
        if (c.n_cols - 1 != w.n_cols) {
            rc = msyn_fail(err, n, MSYN_EPARSE, "%s:1: %d synergy columns, but %s has %d", c_path,
                           c.n_cols - 1, w_path, w.n_cols);
            goto done;
        }
        T = c.n_rows;
    }
    if ((rc = msyn_synergy_set_init(s, w.n_rows, w.n_cols, T, (const char *const *)w.row_label))) {
        msyn_fail(err, n, rc, "%s: out of memory", w_path);
        goto done;
    }
    for (int i = 0; i < w.n_rows; i++)
        for (int d = 0; d < i; d++)
            if (!strcmp(w.row_label[i], w.row_label[d])) {
                rc = msyn_fail(err, n, MSYN_EPARSE, "%s:%d:1: muscle '%s' appears twice", w_path,
                               msyn_table_line(&w, i), w.row_label[i]);
                msyn_synergy_set_free(s);
                goto done;
            }
    memcpy(s->W, w.data, sizeof(double) * (size_t)w.n_rows * (size_t)w.n_cols);
    for (int r = 0; r < T; r++) {
        s->time[r] = c.data[(size_t)r * (size_t)c.n_cols];
        for (int j = 0; j < w.n_cols; j++)
            s->C[(size_t)j * (size_t)T + (size_t)r] = c.data[(size_t)r * (size_t)c.n_cols + 1 + (size_t)j];
    }
done:
    msyn_table_free(&w);
    if (c_path)
        msyn_table_free(&c);
    return rc;
}

int msyn_name_map(const char *const *have, int n_have, const char *const *want, int n_want,
                  int *index, char *err, size_t n)
{
    for (int i = 0; i < n_want; i++) {
        index[i] = -1;
        for (int h = 0; h < n_have; h++)
            if (!strcmp(have[h], want[i])) {
                index[i] = h;
                break;
            }
        if (index[i] < 0)
            return msyn_fail(err, n, MSYN_EINVAL, "no channel or muscle named '%s'", want[i]);
        for (int d = 0; d < i; d++)
            if (index[d] == index[i])
                return msyn_fail(err, n, MSYN_EINVAL, "'%s' is named twice", want[i]);
    }
    return 0;
}

int msyn_synergy_set_select(const msyn_synergy_set *s, const char *const *keep,
                            const char *const *as, int n_keep, msyn_synergy_set *out, char *err,
                            size_t n)
{
    memset(out, 0, sizeof *out);
    if (n_keep < 1)
        return msyn_fail(err, n, MSYN_EINVAL, "no muscles to keep");
    int *idx = malloc(sizeof(int) * (size_t)n_keep);
    if (!idx)
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    int rc = msyn_name_map((const char *const *)s->muscles, s->n_muscles, keep, n_keep, idx, err, n);
    for (int i = 0; as && !rc && i < n_keep; i++)
        for (int d = 0; d < i && !rc; d++)
            if (!strcmp(as[i], as[d]))
                rc = msyn_fail(err, n, MSYN_EINVAL, "muscle name '%s' given twice", as[i]);
    if (!rc && (rc = msyn_synergy_set_init(out, n_keep, s->n_synergies, s->C ? s->n_samples : 0,
                                           as ? as : keep)))
        msyn_fail(err, n, rc, "out of memory");
    if (!rc) {
        int k = s->n_synergies;
        for (int i = 0; i < n_keep; i++)
            memcpy(out->W + (size_t)i * (size_t)k, s->W + (size_t)idx[i] * (size_t)k, sizeof(double) * (size_t)k);
        if (s->C && s->n_samples > 0) {
            memcpy(out->time, s->time, sizeof(double) * (size_t)s->n_samples);
            memcpy(out->C, s->C, sizeof(double) * (size_t)k * (size_t)s->n_samples);
        }
    }
    free(idx);
    return rc;
}

int msyn_split_names(const char *list, char ***names, int *n)
{
    *names = NULL;
    *n = 0;
    int k = 1;
    for (const char *p = list; *p; p++)
        k += *p == ',';
    size_t len = strlen(list) + 1;
    char **v = malloc(sizeof(char *) * (size_t)k + len);
    if (!v)
        return MSYN_ENOMEM;
    char *buf = strcpy((char *)(v + k), list);
    for (int i = 0; i < k; i++) {
        char *c = strchr(buf, ',');
        if (c)
            *c = '\0';
        while (*buf == ' ' || *buf == '\t')
            buf++;
        char *e = buf + strlen(buf);
        while (e > buf && (e[-1] == ' ' || e[-1] == '\t'))
            *--e = '\0';
        if (!*buf) {
            free(v);
            return MSYN_EINVAL;
        }
        v[i] = buf;
        buf = c ? c + 1 : e;
    }
    *names = v;
    *n = k;
    return 0;
}
