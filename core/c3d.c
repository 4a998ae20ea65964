#include "c3d.h"
#include "errors.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

// The bytes and how to decode them; every read is bounds-checked by its caller.
typedef struct reader {
    const uint8_t *d;
    size_t size;
    const char *name;
    msyn_c3d_processor proc;
    char *err;
    size_t n;
} reader;

static int fail_at(const reader *r, size_t off, const char *what)
{
    return msyn_fail(r->err, r->n, MSYN_EPARSE, "%s: byte %zu: %s", r->name, off, what);
}

static unsigned u16(const reader *r, size_t off)
{
    const uint8_t *p = r->d + off;
    return r->proc == MSYN_C3D_MIPS ? (unsigned)p[0] << 8 | p[1] : (unsigned)p[1] << 8 | p[0];
}

static int i16(const reader *r, size_t off)
{
    unsigned v = u16(r, off);
    return v >= 0x8000 ? (int)v - 0x10000 : (int)v;
}

static double f32(const reader *r, size_t off)
{
    const uint8_t *p = r->d + off;
    uint32_t bits;
    if (r->proc == MSYN_C3D_MIPS)
        bits = (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
    else if (r->proc == MSYN_C3D_DEC) // VAX F: 16-bit halves swapped, value = IEEE pattern / 4
        bits = (uint32_t)p[1] << 24 | (uint32_t)p[0] << 16 | (uint32_t)p[3] << 8 | p[2];
    else
        bits = (uint32_t)p[3] << 24 | (uint32_t)p[2] << 16 | (uint32_t)p[1] << 8 | p[0];
    float f;
    memcpy(&f, &bits, sizeof f);
    return r->proc == MSYN_C3D_DEC ? f * 0.25 : f;
}

static void upper_copy(char *dst, size_t cap, const uint8_t *src, size_t len)
{
    size_t k = len < cap - 1 ? len : cap - 1;
    for (size_t i = 0; i < k; i++)
        dst[i] = (char)toupper(src[i]);
    dst[k] = '\0';
}

// Copy a fixed-width label, trailing blanks and NULs cut.
static void label_copy(char *dst, size_t cap, const char *src, size_t len)
{
    while (len > 0 && (src[len - 1] == ' ' || src[len - 1] == '\0'))
        len--;
    while (len > 0 && *src == ' ')
        src++, len--;
    size_t k = len < cap - 1 ? len : cap - 1;
    memcpy(dst, src, k);
    dst[k] = '\0';
    for (size_t i = 0; i < k; i++)
        if (dst[i] == '\0' || dst[i] == '\n' || dst[i] == '\r')
            dst[i] = ' ';
}

// --- parameter section ---------------------------------------------------

typedef struct group_name {
    int id;
    char name[MSYN_C3D_NAME];
} group_name;

// One parameter record's body at off (after the name and the next-offset word).
static int read_param_body(reader *r, size_t off, size_t end, msyn_c3d_param *p)
{
    if (off + 2 > end)
        return fail_at(r, off, "parameter record cut short (type, dimensions)");
    int t = (int8_t)r->d[off];
    if (t != MSYN_C3D_CHAR && t != MSYN_C3D_BYTE && t != MSYN_C3D_INT16 && t != MSYN_C3D_FLOAT)
        return fail_at(r, off, "parameter type is not -1, 1, 2 or 4");
    p->type = (msyn_c3d_type)t;
    p->n_dims = r->d[off + 1];
    if (p->n_dims > MSYN_C3D_MAX_DIMS)
        return fail_at(r, off + 1, "more than 7 parameter dimensions");
    if (off + 2 + (size_t)p->n_dims > end)
        return fail_at(r, off, "parameter dimensions cut short");
    size_t count = 1;
    for (int k = 0; k < p->n_dims; k++) {
        p->dims[k] = r->d[off + 2 + k];
        count *= (size_t)p->dims[k];
        if (count > r->size)
            return fail_at(r, off, "parameter larger than the file");
    }
    size_t v = off + 2 + (size_t)p->n_dims, w = (size_t)abs(t);
    if (v + count * w > end)
        return fail_at(r, v, "parameter data runs past the parameter section");
    p->count = (long)count;
    if (t == MSYN_C3D_CHAR) {
        if (!(p->text = malloc(count + 1)))
            return msyn_fail(r->err, r->n, MSYN_ENOMEM, "out of memory");
        memcpy(p->text, r->d + v, count);
        p->text[count] = '\0';
    } else {
        if (!(p->num = malloc(sizeof(double) * (count ? count : 1))))
            return msyn_fail(r->err, r->n, MSYN_ENOMEM, "out of memory");
        for (size_t i = 0; i < count; i++)
            p->num[i] = t == MSYN_C3D_BYTE    ? r->d[v + i]
                        : t == MSYN_C3D_INT16 ? i16(r, v + 2 * i)
                                              : f32(r, v + 4 * i);
    }
    size_t dpos = v + count * w;
    size_t dlen = dpos < end ? r->d[dpos] : 0;
    if (dpos + 1 + dlen > end)
        dlen = 0;
    if (!(p->description = malloc(dlen + 1)))
        return msyn_fail(r->err, r->n, MSYN_ENOMEM, "out of memory");
    if (dlen)
        memcpy(p->description, r->d + dpos + 1, dlen);
    p->description[dlen] = '\0';
    return 0;
}

// Walk the records from off; groups into g (by id), parameters into c->param.
static int read_params(reader *r, size_t off, size_t end, msyn_c3d *c, group_name *g, int *ng)
{
    int cap = 0;
    while (off + 2 <= end) {
        int len = (int8_t)r->d[off], id = (int8_t)r->d[off + 1];
        if (len == 0 || id == 0)
            break; // the end of the records
        len = abs(len);
        size_t q = off + 2 + (size_t)len;
        if (q + 2 > end)
            return fail_at(r, off, "parameter record runs past the parameter section");
        int next = i16(r, q);
        if (id < 0) {
            if (*ng < 128) {
                g[*ng].id = -id;
                upper_copy(g[*ng].name, MSYN_C3D_NAME, r->d + off + 2, (size_t)len);
                (*ng)++;
            }
        } else {
            if (c->n_params == cap) {
                int nc = cap ? 2 * cap : 64;
                msyn_c3d_param *np = realloc(c->param, sizeof *np * (size_t)nc);
                if (!np)
                    return msyn_fail(r->err, r->n, MSYN_ENOMEM, "out of memory");
                c->param = np, cap = nc;
            }
            msyn_c3d_param *p = &c->param[c->n_params];
            memset(p, 0, sizeof *p);
            c->n_params++;
            upper_copy(p->name, MSYN_C3D_NAME, r->d + off + 2, (size_t)len);
            snprintf(p->group, sizeof p->group, "#%d", id); // resolved below
            p->offset = (long)off;
            int rc = read_param_body(r, q + 2, end, p);
            if (rc)
                return rc;
        }
        if (next <= 0)
            break;
        off = q + (size_t)next;
    }
    return 0;
}

static void resolve_groups(msyn_c3d *c, const group_name *g, int ng)
{
    for (int i = 0; i < c->n_params; i++) {
        int id = atoi(c->param[i].group + 1);
        for (int k = 0; k < ng; k++)
            if (g[k].id == id)
                snprintf(c->param[i].group, sizeof c->param[i].group, "%s", g[k].name);
    }
}

const msyn_c3d_param *msyn_c3d_param_find(const msyn_c3d *c3d, const char *group, const char *name)
{
    for (int i = 0; i < c3d->n_params; i++)
        if (!strcasecmp(c3d->param[i].group, group) && !strcasecmp(c3d->param[i].name, name))
            return &c3d->param[i];
    return NULL;
}

// A count or word from a parameter value (any numeric type): its low 16 bits as
// unsigned, or 0 if it is not a finite number within a 32-bit range.
static long word_of(double v)
{
    return isfinite(v) && fabs(v) < 2147483647.0 ? (long)v & 0xffff : 0;
}

// Scalar value of a numeric parameter, or def when absent/empty/char.
static double param_num(const msyn_c3d *c, const char *g, const char *n, double def)
{
    const msyn_c3d_param *p = msyn_c3d_param_find(c, g, n);
    return p && p->num && p->count > 0 ? p->num[0] : def;
}

// Part k (1, 2, ...) of the parameter NAME continued as NAME2, NAME3, ..., or NULL.
static const msyn_c3d_param *param_continuation(const msyn_c3d *c, const char *g, const char *n,
                                                int k)
{
    char nm[MSYN_C3D_NAME + 8];
    if (k == 1)
        snprintf(nm, sizeof nm, "%s", n);
    else
        snprintf(nm, sizeof nm, "%s%d", n, k);
    return msyn_c3d_param_find(c, g, nm);
}

// Elements 0..count-1 of NAME, NAME2, NAME3, ... taken together (numeric) into
// out, def where absent: one pass over the continuation parameters.
static void param_nums(const msyn_c3d *c, const char *g, const char *n, long count, double def,
                       double *out)
{
    long i = 0;
    for (int k = 1; k < 100 && i < count; k++) {
        const msyn_c3d_param *p = param_continuation(c, g, n, k);
        if (!p || !p->num)
            break;
        for (long e = 0; e < p->count && i < count; e++, i++)
            out[i] = p->num[e];
    }
    for (; i < count; i++)
        out[i] = def;
}

// Labels 0..count-1 of the char array NAME, NAME2, ... (first dimension =
// width) into out, "" where absent: one pass over the continuation parameters.
static void param_labels(const msyn_c3d *c, const char *g, const char *n, long count,
                         char (*out)[MSYN_C3D_LABEL])
{
    long i = 0;
    for (int k = 1; k < 100 && i < count; k++) {
        const msyn_c3d_param *p = param_continuation(c, g, n, k);
        if (!p || !p->text)
            break;
        long w = p->n_dims >= 1 ? p->dims[0] : p->count;
        long rows = w > 0 ? p->count / w : 0;
        if (p->n_dims <= 1)
            rows = p->count > 0 ? 1 : 0;
        for (long r = 0; r < rows && i < count; r++, i++)
            label_copy(out[i], MSYN_C3D_LABEL, p->text + r * w, (size_t)w);
    }
    for (; i < count; i++)
        out[i][0] = '\0';
}

// --- header, data, events ------------------------------------------------

// A 32-bit frame number from TRIAL:ACTUAL_*_FIELD (two unsigned 16-bit words), or -1.
static long trial_field(const msyn_c3d *c, const char *name)
{
    const msyn_c3d_param *p = msyn_c3d_param_find(c, "TRIAL", name);
    if (!p || !p->num || p->count < 2)
        return -1;
    long lo = word_of(p->num[0]), hi = word_of(p->num[1]);
    return lo + 65536 * hi;
}

// Counts, rates, storage and sizes from the header and the parameters.
static int read_layout(reader *r, msyn_c3d *c, size_t *data_off)
{
    char *err = r->err;
    size_t n = r->n;
    long first = u16(r, 6), last = u16(r, 8);
    long s = trial_field(c, "ACTUAL_START_FIELD"), e = trial_field(c, "ACTUAL_END_FIELD");
    if (s >= 0 && e >= 0)
        first = s, last = e;
    if (last < first)
        return msyn_fail(err, n, MSYN_EPARSE, "%s: byte 6: last frame %ld before first frame %ld",
                         r->name, last, first);
    if (last - first + 1 > INT_MAX / 2)
        return msyn_fail(err, n, MSYN_EPARSE,
                         "%s: parameter TRIAL:ACTUAL_END_FIELD: %ld frames is too many", r->name,
                         last - first + 1);
    c->first_frame = (int)first;
    c->n_frames = (int)(last - first + 1);
    double used = param_num(c, "POINT", "USED", u16(r, 2));
    c->n_points = (int)word_of(used);
    c->point_scale = param_num(c, "POINT", "SCALE", f32(r, 12));
    c->point_rate = param_num(c, "POINT", "RATE", f32(r, 20));
    if (!isfinite(c->point_scale) || c->point_scale == 0)
        return msyn_fail(err, n, MSYN_EPARSE, "%s: parameter POINT:SCALE: %g is not a non-zero number",
                         r->name, c->point_scale);
    if (!(c->point_rate > 0) || !isfinite(c->point_rate))
        return msyn_fail(err, n, MSYN_EPARSE, "%s: parameter POINT:RATE: %g is not a positive rate",
                         r->name, c->point_rate);
    c->float_storage = c->point_scale < 0;
    c->n_analog = (int)word_of(param_num(c, "ANALOG", "USED", 0));
    long per_frame = u16(r, 4);
    if (c->n_analog == 0 && per_frame > 0)
        return msyn_fail(err, n, MSYN_EPARSE,
                         "%s: byte 4: %ld analog samples per frame but parameter ANALOG:USED is 0",
                         r->name, per_frame);
    if (c->n_analog > 0 && per_frame % c->n_analog)
        return msyn_fail(err, n, MSYN_EPARSE,
                         "%s: byte 4: %ld analog samples per frame is not a multiple of ANALOG:USED %d",
                         r->name, per_frame, c->n_analog);
    c->analog_per_frame = c->n_analog ? (int)(per_frame / c->n_analog) : 0;
    c->analog_rate = c->point_rate * c->analog_per_frame;
    long start = word_of(param_num(c, "POINT", "DATA_START", u16(r, 16)));
    if (start < 1)
        return fail_at(r, 16, "data start block 0");
    *data_off = (size_t)(start - 1) * 512;
    size_t w = c->float_storage ? 4 : 2;
    size_t frame = w * (4 * (size_t)c->n_points + (size_t)per_frame);
    if (*data_off > r->size || (frame && (r->size - *data_off) / frame < (size_t)c->n_frames))
        return msyn_fail(
            err, n, MSYN_EPARSE,
            "%s: byte %zu: the file ends before frame %d of %d (%zu bytes a frame from the "
            "data start)",
            r->name, *data_off > r->size ? r->size : *data_off,
            frame ? (int)((r->size - (*data_off > r->size ? r->size : *data_off)) / frame) + 1 : 0,
            c->n_frames, frame);
    return 0;
}

static int read_labels(msyn_c3d *c, char *err, size_t n)
{
    c->point_label = calloc((size_t)c->n_points + 1, sizeof *c->point_label);
    c->analog_label = calloc((size_t)c->n_analog + 1, sizeof *c->analog_label);
    c->analog_units = calloc((size_t)c->n_analog + 1, sizeof *c->analog_units);
    if (!c->point_label || !c->analog_label || !c->analog_units)
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    param_labels(c, "POINT", "LABELS", c->n_points, c->point_label);
    for (int p = 0; p < c->n_points; p++)
        if (!c->point_label[p][0])
            snprintf(c->point_label[p], MSYN_C3D_LABEL, "point%d", p + 1);
    param_labels(c, "ANALOG", "LABELS", c->n_analog, c->analog_label);
    param_labels(c, "ANALOG", "UNITS", c->n_analog, c->analog_units);
    for (int a = 0; a < c->n_analog; a++)
        if (!c->analog_label[a][0])
            snprintf(c->analog_label[a], MSYN_C3D_LABEL, "analog%d", a + 1);
    char (*units)[MSYN_C3D_LABEL] = (char (*)[MSYN_C3D_LABEL])c->point_units;
    param_labels(c, "POINT", "UNITS", 1, units);
    return 0;
}

static int read_data(reader *r, msyn_c3d *c, size_t off)
{
    size_t nf = (size_t)c->n_frames, np = (size_t)c->n_points, na = (size_t)c->n_analog;
    size_t ns = nf * (size_t)c->analog_per_frame;
    c->points = malloc(sizeof(double) * (nf * np * 3 + 1));
    c->residual = malloc(sizeof(double) * (nf * np + 1));
    c->analog = malloc(sizeof(double) * (ns * na + 1));
    if (!c->points || !c->residual || !c->analog)
        return msyn_fail(r->err, r->n, MSYN_ENOMEM, "out of memory");
    if (np == 0 && ns * na == 0)
        return 0; // nothing stored per frame
    double scale = fabs(c->point_scale);
    double gen = param_num(c, "ANALOG", "GEN_SCALE", 1.0);
    const msyn_c3d_param *fmt = msyn_c3d_param_find(c, "ANALOG", "FORMAT");
    int is_unsigned = fmt && fmt->text && !strncasecmp(fmt->text, "UNSIGNED", 8);
    double *asc = malloc(sizeof(double) * (na + 1)), *aoff = malloc(sizeof(double) * (na + 1));
    if (!asc || !aoff)
        return free(asc), free(aoff), msyn_fail(r->err, r->n, MSYN_ENOMEM, "out of memory");
    param_nums(c, "ANALOG", "SCALE", (long)na, 1.0, asc);
    param_nums(c, "ANALOG", "OFFSET", (long)na, 0.0, aoff);
    for (size_t a = 0; a < na; a++) {
        asc[a] *= gen;
        if (is_unsigned && aoff[a] < 0)
            aoff[a] += 65536; // an unsigned offset stored in a signed word
    }
    int fl = c->float_storage;
    size_t w = fl ? 4 : 2;
    for (size_t f = 0; f < nf; f++) {
        for (size_t p = 0; p < np; p++, off += 4 * w) {
            double *x = &c->points[(f * np + p) * 3];
            double rw = fl ? f32(r, off + 12) : i16(r, off + 6);
            int word = isfinite(rw) && rw > -32769 && rw < 32768 ? (int)rw : -1;
            if (word < 0) {
                x[0] = x[1] = x[2] = NAN;
                c->residual[f * np + p] = -1;
                continue;
            }
            for (int k = 0; k < 3; k++)
                x[k] = fl ? f32(r, off + 4 * (size_t)k) : i16(r, off + 2 * (size_t)k) * scale;
            c->residual[f * np + p] = (word & 0xff) * scale;
        }
        for (size_t s = 0; s < (size_t)c->analog_per_frame; s++)
            for (size_t a = 0; a < na; a++, off += w) {
                double raw = fl ? f32(r, off) : is_unsigned ? (double)u16(r, off) : i16(r, off);
                c->analog[(f * (size_t)c->analog_per_frame + s) * na + a] = (raw - aoff[a]) * asc[a];
            }
    }
    free(asc), free(aoff);
    return 0;
}

// Events from the EVENT group (TIMES = minutes, seconds), else the header's.
static int read_events(reader *r, msyn_c3d *c)
{
    int used = (int)word_of(param_num(c, "EVENT", "USED", 0));
    const msyn_c3d_param *t = msyn_c3d_param_find(c, "EVENT", "TIMES");
    int from_group = used > 0 && t && t->num && t->count >= 2L * used;
    int nh = u16(r, 298) == 12345 ? (int)u16(r, 300) : 0;
    if (nh > 18)
        nh = 18;
    int ne = from_group ? used : nh;
    c->event = calloc((size_t)ne + 1, sizeof *c->event);
    if (!c->event)
        return msyn_fail(r->err, r->n, MSYN_ENOMEM, "out of memory");
    c->n_events = ne;
    char (*label)[MSYN_C3D_LABEL] = from_group ? calloc(2 * (size_t)ne + 1, sizeof *label) : 0;
    if (from_group && !label)
        return msyn_fail(r->err, r->n, MSYN_ENOMEM, "out of memory");
    if (from_group) {
        param_labels(c, "EVENT", "LABELS", ne, label);
        param_labels(c, "EVENT", "CONTEXTS", ne, label + ne);
    }
    for (int i = 0; i < ne; i++) {
        msyn_c3d_event *e = &c->event[i];
        if (from_group) {
            e->time = t->num[2 * i] * 60 + t->num[2 * i + 1];
            memcpy(e->label, label[i], sizeof e->label);
            memcpy(e->context, label[ne + i], sizeof e->context);
        } else {
            e->time = f32(r, 304 + 4 * (size_t)i);
            label_copy(e->label, sizeof e->label, (const char *)r->d + 396 + 4 * i, 4);
        }
    }
    free(label);
    return 0;
}

int msyn_c3d_parse(const void *data, size_t size, const char *name, msyn_c3d *c3d, char *err,
                   size_t err_len)
{
    memset(c3d, 0, sizeof *c3d);
    reader r = {data, size, name ? name : "c3d", MSYN_C3D_INTEL, err, err_len};
    if (size < 512)
        return fail_at(&r, size, "shorter than the 512-byte header");
    if (r.d[1] != 0x50)
        return fail_at(&r, 1, "not a C3D file (byte 2 is not 0x50)");
    size_t poff = r.d[0] >= 1 ? (size_t)(r.d[0] - 1) * 512 : 0;
    if (r.d[0] < 1 || poff + 4 > size)
        return fail_at(&r, 0, "parameter section outside the file");
    int proc = r.d[poff + 3] - 83;
    if (proc < MSYN_C3D_INTEL || proc > MSYN_C3D_MIPS)
        return fail_at(&r, poff + 3, "processor type is not 84 (Intel), 85 (DEC) or 86 (MIPS)");
    r.proc = c3d->processor = (msyn_c3d_processor)proc;
    group_name g[128];
    int ng = 0, rc;
    size_t data_off = 0;
    if ((rc = read_params(&r, poff + 4, size, c3d, g, &ng)) == 0) {
        resolve_groups(c3d, g, ng);
        if ((rc = read_layout(&r, c3d, &data_off)) == 0 && (rc = read_labels(c3d, err, err_len)) == 0 &&
            (rc = read_data(&r, c3d, data_off)) == 0)
            rc = read_events(&r, c3d);
    }
    if (rc)
        msyn_c3d_free(c3d);
    return rc;
}

int msyn_c3d_read(const char *path, msyn_c3d *c3d, char *err, size_t err_len)
{
    memset(c3d, 0, sizeof *c3d);
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return msyn_fail(err, err_len, MSYN_EIO, "%s: cannot open: %s", path, strerror(errno));
    size_t cap = 1 << 16, len = 0;
    uint8_t *buf = malloc(cap);
    for (size_t got; buf && (got = fread(buf + len, 1, cap - len, fp)) > 0;) {
        len += got;
        if (len == cap) {
            uint8_t *nb = cap < SIZE_MAX / 2 ? realloc(buf, cap * 2) : NULL;
            if (!nb)
                free(buf), buf = NULL;
            buf = nb, cap *= 2;
        }
    }
    int bad = !buf ? MSYN_ENOMEM : ferror(fp) ? MSYN_EIO : 0;
    fclose(fp);
    if (bad) {
        free(buf);
        return msyn_fail(err, err_len, bad, "%s: cannot read%s", path,
                         bad == MSYN_ENOMEM ? " (out of memory)" : "");
    }
    int rc = msyn_c3d_parse(buf, len, path, c3d, err, err_len);
    free(buf);
    return rc;
}

void msyn_c3d_free(msyn_c3d *c3d)
{
    for (int i = 0; i < c3d->n_params; i++)
        free(c3d->param[i].num), free(c3d->param[i].text), free(c3d->param[i].description);
    free(c3d->param);
    free(c3d->point_label), free(c3d->analog_label), free(c3d->analog_units);
    free(c3d->points), free(c3d->residual), free(c3d->analog), free(c3d->event);
    memset(c3d, 0, sizeof *c3d);
}

int msyn_c3d_find_point(const msyn_c3d *c3d, const char *label)
{
    int hit = -1, hits = 0;
    for (int p = 0; p < c3d->n_points; p++) {
        if (!strcmp(c3d->point_label[p], label))
            return p;
        const char *colon = strrchr(c3d->point_label[p], ':');
        if (colon && !strcmp(colon + 1, label))
            hit = p, hits++;
    }
    return hits == 1 ? hit : -1;
}

int msyn_c3d_find_analog(const msyn_c3d *c3d, const char *label)
{
    for (int a = 0; a < c3d->n_analog; a++)
        if (!strcmp(c3d->analog_label[a], label))
            return a;
    return -1;
}

int msyn_c3d_marker(const msyn_c3d *c3d, const char *label, double *xyz, char *err, size_t err_len)
{
    int p = msyn_c3d_find_point(c3d, label);
    if (p < 0)
        return msyn_fail(err, err_len, MSYN_EINVAL, "no point labelled '%s'", label);
    for (int f = 0; f < c3d->n_frames; f++)
        memcpy(xyz + 3 * (size_t)f, c3d->points + ((size_t)f * c3d->n_points + p) * 3,
               3 * sizeof(double));
    return 0;
}

int msyn_c3d_analog_channel(const msyn_c3d *c3d, const char *label, double *out, char *err,
                            size_t err_len)
{
    int a = msyn_c3d_find_analog(c3d, label);
    if (a < 0)
        return msyn_fail(err, err_len, MSYN_EINVAL, "no analog channel labelled '%s'", label);
    size_t ns = (size_t)c3d->n_frames * c3d->analog_per_frame;
    for (size_t s = 0; s < ns; s++)
        out[s] = c3d->analog[s * c3d->n_analog + a];
    return 0;
}
