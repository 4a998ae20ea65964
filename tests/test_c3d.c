// C3D reader: the bundled pyomeca file against an independent reading
// (tests/c3d_reference.py, Python's struct module) and against the bundled EMG
// CSV; synthetic files written here (Intel integer and float, MIPS, DEC; labels
// continued in LABELS2, scaled analog channels, unsigned analog format, more
// than 65 535 frames, events) read back; malformed files and the CLI.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "c3d.h"
#include "errors.h"
#include "test_cli.h"

#define PYOMECA "models/data/pyomeca/markers_analogs.c3d"
#define PYOMECA_EMG "models/data/pyomeca/markers_analogs_emg.csv"

// Float32 data read into doubles: the file's precision is 2^-23 relative.
static int same_value(double a, double b)
{
    if (isnan(a) || isnan(b))
        return isnan(a) && isnan(b);
    return fabs(a - b) <= 1.2e-7 * fabs(b) + 1e-30;
}

// Run the reference reader on path; rows of its two long CSVs are checked against c.
static void check_against_reference(const msyn_c3d *c, const char *path)
{
    char cmd[1024], mpath[256], apath[256];
    snprintf(mpath, sizeof mpath, "%s/ref_m.csv", test_dir);
    snprintf(apath, sizeof apath, "%s/ref_a.csv", test_dir);
    snprintf(cmd, sizeof cmd, "python3 tests/c3d_reference.py %s %s %s", path, mpath, apath);
    assert_int_equal(system(cmd), 0);
    FILE *fm = fopen(mpath, "r"), *fa = fopen(apath, "r");
    assert_non_null(fm);
    assert_non_null(fa);
    char line[512], label[256];
    assert_non_null(fgets(line, sizeof line, fm)); // header
    long rows = 0, bad = 0;
    for (; fgets(line, sizeof line, fm); rows++) {
        int f;
        double x[3];
        char *comma = strchr(line, ',');
        assert_non_null(comma);
        f = atoi(line);
        char *rest = comma + 1, *c2 = strrchr(rest, ',');
        // label may hold commas in theory; the three numbers are the last fields
        for (int k = 2; k >= 0; k--) {
            x[k] = strtod(c2 + 1, NULL);
            *c2 = '\0';
            if (k)
                c2 = strrchr(rest, ',');
        }
        snprintf(label, sizeof label, "%s", rest);
        int p = (int)(rows % c->n_points);
        assert_int_equal(f, rows / c->n_points);
        assert_string_equal(label, c->point_label[p]);
        for (int k = 0; k < 3; k++)
            bad += !same_value(c->points[((size_t)f * c->n_points + p) * 3 + k], x[k]);
    }
    assert_int_equal(rows, (long)c->n_frames * c->n_points);
    assert_non_null(fgets(line, sizeof line, fa));
    long arows = 0;
    for (; fgets(line, sizeof line, fa); arows++) {
        char *c2 = strrchr(line, ',');
        double v = strtod(c2 + 1, NULL);
        long s = atol(line);
        int a = (int)(arows % c->n_analog);
        assert_int_equal(s, arows / c->n_analog);
        bad += !same_value(c->analog[(size_t)s * c->n_analog + a], v);
    }
    assert_int_equal(arows, (long)c->n_frames * c->analog_per_frame * c->n_analog);
    assert_int_equal(bad, 0);
    fclose(fm), fclose(fa);
}

static void pyomeca_file(void **s)
{
    (void)s;
    msyn_c3d c;
    char err[256];
    assert_int_equal(msyn_c3d_read(PYOMECA, &c, err, sizeof err), 0);
    assert_int_equal(c.processor, MSYN_C3D_INTEL);
    assert_true(c.float_storage);
    assert_int_equal(c.n_points, 51);
    assert_int_equal(c.n_frames, 580);
    assert_int_equal(c.n_analog, 38);
    assert_int_equal(c.analog_per_frame, 20);
    assert_true(c.point_rate == 100 && c.analog_rate == 2000);
    assert_string_equal(c.point_units, "mm");
    assert_string_equal(c.point_label[14], "Daphnee:STER");
    assert_int_equal(msyn_c3d_find_point(&c, "STER"), 14);
    assert_int_equal(msyn_c3d_find_point(&c, "Daphnee:XIPH"), 15);
    assert_int_equal(msyn_c3d_find_point(&c, "NOPE"), -1);
    assert_int_equal(msyn_c3d_find_analog(&c, "Biceps.EMG4"), 16);
    const msyn_c3d_param *p = msyn_c3d_param_find(&c, "point", "labels");
    assert_non_null(p);
    assert_int_equal(p->type, MSYN_C3D_CHAR);
    assert_int_equal(p->n_dims, 2);
    assert_int_equal(p->dims[0], 30);
    assert_int_equal(p->dims[1], 51);
    p = msyn_c3d_param_find(&c, "FORCE_PLATFORM", "CORNERS");
    assert_non_null(p);
    assert_int_equal(p->n_dims, 3);
    assert_int_equal(p->count, 0);
    p = msyn_c3d_param_find(&c, "EVENT_CONTEXT", "COLOURS");
    assert_true(p && p->type == MSYN_C3D_INT16 && p->count == 9 && p->num[1] == 164);
    // Invalid samples: the reference reader counts 92 for SCAP_CP.
    int cp = msyn_c3d_find_point(&c, "SCAP_CP"), missing = 0;
    for (int f = 0; f < c.n_frames; f++)
        missing += isnan(c.points[((size_t)f * c.n_points + cp) * 3]);
    assert_int_equal(missing, 92);
    double *xyz = malloc(sizeof(double) * 3 * 580);
    assert_int_equal(msyn_c3d_marker(&c, "STER", xyz, err, sizeof err), 0);
    assert_true(xyz[3 * 10 + 2] == c.points[(10 * 51 + 14) * 3 + 2]);
    assert_int_equal(msyn_c3d_marker(&c, "nope", xyz, err, sizeof err), MSYN_EINVAL);
    assert_non_null(strstr(err, "nope"));
    free(xyz);
    check_against_reference(&c, PYOMECA);
    msyn_c3d_free(&c);
}

// The bundled EMG CSV (exported elsewhere, %.7g) equals the reader's channels.
static void pyomeca_emg_csv(void **s)
{
    (void)s;
    msyn_c3d c;
    char err[256];
    assert_int_equal(msyn_c3d_read(PYOMECA, &c, err, sizeof err), 0);
    FILE *fp = fopen(PYOMECA_EMG, "r");
    assert_non_null(fp);
    static char line[4096];
    assert_non_null(fgets(line, sizeof line, fp));
    int chan[16], nc = 0;
    for (char *tok = strtok(line, ",\n"); tok; tok = strtok(NULL, ",\n")) {
        if (!strcmp(tok, "time_s"))
            continue;
        int hit = -1;
        for (int a = 0; a < c.n_analog; a++) { // the CSV's names: [^A-Za-z0-9_] -> '_'
            char nm[MSYN_C3D_LABEL];
            snprintf(nm, sizeof nm, "%s", c.analog_label[a]);
            for (char *q = nm; *q; q++)
                if (!((*q >= 'a' && *q <= 'z') || (*q >= 'A' && *q <= 'Z') || (*q >= '0' && *q <= '9')))
                    *q = '_';
            if (!strcmp(nm, tok))
                hit = a;
        }
        assert_true(hit >= 0);
        chan[nc++] = hit;
    }
    assert_int_equal(nc, 13);
    long rows = 0, bad = 0;
    for (; fgets(line, sizeof line, fp); rows++) {
        char *tok = strtok(line, ",\n");
        for (int k = 0; k < nc; k++) {
            tok = strtok(NULL, ",\n");
            char mine[64];
            snprintf(mine, sizeof mine, "%.7g", c.analog[(size_t)rows * c.n_analog + chan[k]]);
            bad += strcmp(mine, tok) != 0;
        }
    }
    assert_int_equal(rows, 11600);
    assert_int_equal(bad, 0);
    fclose(fp);
    msyn_c3d_free(&c);
}

// --- a small C3D writer --------------------------------------------------

typedef struct wbuf {
    uint8_t d[1 << 21];
    size_t len;
    int proc;
} wbuf;

static void put16(wbuf *b, size_t off, int v)
{
    unsigned u = (unsigned)v & 0xffff;
    if (b->proc == MSYN_C3D_MIPS)
        b->d[off] = (uint8_t)(u >> 8), b->d[off + 1] = (uint8_t)u;
    else
        b->d[off] = (uint8_t)u, b->d[off + 1] = (uint8_t)(u >> 8);
}

static void putf(wbuf *b, size_t off, double v)
{
    float f = (float)(b->proc == MSYN_C3D_DEC ? v * 4 : v);
    uint32_t u;
    memcpy(&u, &f, 4);
    uint8_t le[4] = {(uint8_t)u, (uint8_t)(u >> 8), (uint8_t)(u >> 16), (uint8_t)(u >> 24)};
    for (int k = 0; k < 4; k++)
        b->d[off + k] = b->proc == MSYN_C3D_MIPS  ? le[3 - k]
                        : b->proc == MSYN_C3D_DEC ? le[k ^ 2]
                                                  : le[k];
}

// Append one parameter record at *pos: name, group id, type, dims, data (nums or text).
static void param(wbuf *b, size_t *pos, int gid, const char *name, int type, int nd, const int *dims,
                  const double *nums, const char *text)
{
    size_t o = *pos, n = strlen(name);
    b->d[o] = (uint8_t)n, b->d[o + 1] = (uint8_t)gid;
    memcpy(b->d + o + 2, name, n);
    size_t q = o + 2 + n, v = q + 2;
    long count = 1;
    if (gid < 0) { // a group: description length 0
        b->d[v] = 0;
        put16(b, q, (int)(v + 1 - q));
        *pos = v + 1;
        return;
    }
    b->d[v] = (uint8_t)(int8_t)type, b->d[v + 1] = (uint8_t)nd;
    for (int k = 0; k < nd; k++)
        b->d[v + 2 + k] = (uint8_t)dims[k], count *= dims[k];
    size_t x = v + 2 + (size_t)nd;
    for (long i = 0; i < count; i++) {
        if (type == -1)
            b->d[x + i] = (uint8_t)text[i];
        else if (type == 1)
            b->d[x + i] = (uint8_t)nums[i];
        else if (type == 2)
            put16(b, x + 2 * (size_t)i, (int)nums[i]);
        else
            putf(b, x + 4 * (size_t)i, nums[i]);
    }
    x += (size_t)(count * abs(type));
    b->d[x] = 0; // description
    put16(b, q, (int)(x + 1 - q));
    *pos = x + 1;
}

typedef struct synth {
    int proc, float_storage, n_frames, n_points, n_analog, ratio, is_unsigned;
    double scale, gen_scale;
} synth;

// Point p of frame f (mm) and whether it is valid; analog raw value of sample s, channel a.
static double synth_point(int f, int p, int k)
{
    return 100.0 * (p + 1) + 10.0 * k + 0.5 * (f % 50) - 3.25;
}
static int synth_valid(int f, int p)
{
    return (f + p) % 7 != 3;
}
static int synth_raw(int s, int a)
{
    return ((s * 37 + a * 101) % 2001) - 1000;
}

static void write_synth(wbuf *b, const synth *y, const char *path)
{
    memset(b->d, 0, sizeof b->d);
    b->proc = y->proc;
    b->d[0] = 2, b->d[1] = 0x50;
    size_t P = 512;
    b->d[P + 1] = 0x50, b->d[P + 2] = 4, b->d[P + 3] = (uint8_t)(83 + y->proc);
    size_t pos = P + 4;
    double scale = y->float_storage ? -y->scale : y->scale;
    // Header.
    put16(b, 2, y->n_points);
    put16(b, 4, y->n_analog * y->ratio);
    put16(b, 6, 1);
    put16(b, 8, y->n_frames > 65535 ? 65535 : y->n_frames);
    putf(b, 12, scale);
    put16(b, 16, 6);
    put16(b, 18, y->ratio);
    putf(b, 20, 50.0);
    put16(b, 298, 12345);
    put16(b, 300, 2);
    putf(b, 304, 0.5), putf(b, 308, 1.25);
    memcpy(b->d + 396, "HS  TO  ", 8);
    // Parameters: POINT 1, ANALOG 2, TRIAL 3, EVENT 4.
    param(b, &pos, -1, "POINT", 0, 0, NULL, NULL, NULL);
    double v = y->n_points;
    param(b, &pos, 1, "USED", 2, 0, NULL, &v, NULL);
    param(b, &pos, 1, "SCALE", 4, 0, NULL, &scale, NULL);
    v = 50;
    param(b, &pos, 1, "RATE", 4, 0, NULL, &v, NULL);
    param(b, &pos, 1, "UNITS", -1, 1, (int[]){2}, NULL, "mm");
    // Labels: the first two in LABELS (width 4), the rest in LABELS2 (width 6).
    char lab[64] = "", lab2[256] = "";
    for (int p = 0; p < y->n_points; p++) {
        char one[16];
        snprintf(one, sizeof one, p < 2 ? "M%-3d" : "MK%-4d", p + 1);
        strcat(p < 2 ? lab : lab2, one);
    }
    param(b, &pos, 1, "LABELS", -1, 2, (int[]){4, y->n_points < 2 ? y->n_points : 2}, NULL, lab);
    if (y->n_points > 2)
        param(b, &pos, 1, "LABELS2", -1, 2, (int[]){6, y->n_points - 2}, NULL, lab2);
    param(b, &pos, -2, "ANALOG", 0, 0, NULL, NULL, NULL);
    v = y->n_analog;
    param(b, &pos, 2, "USED", 2, 0, NULL, &v, NULL);
    v = 50.0 * y->ratio;
    param(b, &pos, 2, "RATE", 4, 0, NULL, &v, NULL);
    param(b, &pos, 2, "GEN_SCALE", 4, 0, NULL, &y->gen_scale, NULL);
    double sc[8], off[8];
    for (int a = 0; a < y->n_analog; a++)
        sc[a] = 0.001 * (a + 1), off[a] = y->is_unsigned ? 2048 : 7 * a - 3;
    param(b, &pos, 2, "SCALE", 4, 1, (int[]){y->n_analog}, sc, NULL);
    param(b, &pos, 2, "OFFSET", 2, 1, (int[]){y->n_analog}, off, NULL);
    if (y->is_unsigned)
        param(b, &pos, 2, "FORMAT", -1, 1, (int[]){8}, NULL, "UNSIGNED");
    param(b, &pos, 2, "LABELS", -1, 2, (int[]){3, y->n_analog}, NULL, "EA1EA2EA3EA4EA5EA6EA7EA8");
    param(b, &pos, -3, "TRIAL", 0, 0, NULL, NULL, NULL);
    double sf[2] = {1, 0}, ef[2] = {y->n_frames & 0xffff, y->n_frames >> 16};
    if (ef[0] > 32767)
        ef[0] -= 65536; // as a signed word
    param(b, &pos, 3, "ACTUAL_START_FIELD", 2, 1, (int[]){2}, sf, NULL);
    param(b, &pos, 3, "ACTUAL_END_FIELD", 2, 1, (int[]){2}, ef, NULL);
    param(b, &pos, -4, "EVENT", 0, 0, NULL, NULL, NULL);
    v = 1;
    param(b, &pos, 4, "USED", 2, 0, NULL, &v, NULL);
    param(b, &pos, 4, "TIMES", 4, 2, (int[]){2, 1}, (double[]){1, 2.5}, NULL);
    param(b, &pos, 4, "LABELS", -1, 2, (int[]){11, 1}, NULL, "Foot Strike");
    param(b, &pos, 4, "CONTEXTS", -1, 2, (int[]){5, 1}, NULL, "Right");
    assert_true(pos < 512 * 5);
    // Data from block 6.
    size_t o = 5 * 512;
    for (int f = 0; f < y->n_frames; f++) {
        for (int p = 0; p < y->n_points; p++) {
            int ok = synth_valid(f, p), res = ok ? (3 << 8) | 17 : -1;
            for (int k = 0; k < 3; k++) {
                double x = ok ? synth_point(f, p, k) : 0;
                if (y->float_storage)
                    putf(b, o, x), o += 4;
                else
                    put16(b, o, (int)lround(x / y->scale)), o += 2;
            }
            if (y->float_storage)
                putf(b, o, res), o += 4;
            else
                put16(b, o, res), o += 2;
        }
        for (int s = 0; s < y->ratio; s++)
            for (int a = 0; a < y->n_analog; a++) {
                int raw = synth_raw(f * y->ratio + s, a) + (y->is_unsigned ? 2048 : 0);
                if (y->float_storage)
                    putf(b, o, raw), o += 4;
                else
                    put16(b, o, raw), o += 2;
            }
    }
    assert_true(o <= sizeof b->d);
    b->len = o;
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(b->d, 1, o, fp), o);
    fclose(fp);
}

static void check_synth(const synth *y, const char *path)
{
    msyn_c3d c;
    char err[256];
    int rc = msyn_c3d_read(path, &c, err, sizeof err);
    if (rc)
        fprintf(stderr, "%s\n", err);
    assert_int_equal(rc, 0);
    assert_int_equal(c.processor, y->proc);
    assert_int_equal(c.float_storage, y->float_storage);
    assert_int_equal(c.n_frames, y->n_frames);
    assert_int_equal(c.n_points, y->n_points);
    assert_int_equal(c.n_analog, y->n_analog);
    assert_int_equal(c.analog_per_frame, y->ratio);
    assert_true(c.point_rate == 50 && c.analog_rate == 50.0 * y->ratio);
    assert_string_equal(c.point_label[0], "M1");
    assert_string_equal(c.point_label[2], "MK3");
    assert_string_equal(c.analog_label[y->n_analog - 1], y->n_analog == 1   ? "EA1"
                                                         : y->n_analog == 2 ? "EA2"
                                                         : y->n_analog == 3 ? "EA3"
                                                                            : "EA4");
    assert_int_equal(c.n_events, 1);
    assert_string_equal(c.event[0].label, "Foot Strike");
    assert_string_equal(c.event[0].context, "Right");
    assert_true(c.event[0].time == 62.5);
    double tol = y->float_storage ? 1e-4 : y->scale / 2 + 1e-9;
    for (int f = 0; f < y->n_frames; f++)
        for (int p = 0; p < y->n_points; p++) {
            const double *x = &c.points[((size_t)f * y->n_points + p) * 3];
            double r = c.residual[(size_t)f * y->n_points + p];
            if (!synth_valid(f, p)) {
                assert_true(isnan(x[0]) && isnan(x[1]) && isnan(x[2]) && r == -1);
                continue;
            }
            assert_true(fabs(r - 17 * y->scale) < 1e-6);
            for (int k = 0; k < 3; k++)
                assert_true(fabs(x[k] - synth_point(f, p, k)) <= tol);
        }
    for (int s = 0; s < y->n_frames * y->ratio; s++)
        for (int a = 0; a < y->n_analog; a++) {
            double off = y->is_unsigned ? 0 : 7 * a - 3;
            double want = (synth_raw(s, a) - off) * 0.001 * (a + 1) * y->gen_scale;
            assert_true(fabs(c.analog[(size_t)s * y->n_analog + a] - want) < 1e-6 * (1 + fabs(want)));
        }
    if (y->n_frames < 1000)
        check_against_reference(&c, path);
    msyn_c3d_free(&c);
}

static void synthetic(void **s)
{
    (void)s;
    static wbuf b;
    static const synth cases[] = {
        {MSYN_C3D_INTEL, 0, 40, 3, 4, 3, 0, 0.05, 1.0}, {MSYN_C3D_INTEL, 1, 40, 4, 2, 2, 0, 0.1, 2.0},
        {MSYN_C3D_MIPS, 0, 30, 3, 3, 4, 0, 0.05, 0.5},  {MSYN_C3D_MIPS, 1, 30, 3, 3, 1, 0, 0.1, 1.0},
        {MSYN_C3D_DEC, 0, 25, 5, 2, 2, 1, 0.02, 1.0},   {MSYN_C3D_DEC, 1, 25, 3, 4, 2, 0, 0.1, 3.0},
    };
    char path[256];
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        snprintf(path, sizeof path, "%s/synth%zu.c3d", test_dir, i);
        write_synth(&b, &cases[i], path);
        // The header's frame rate, 50.0, by hand: IEEE 0x42480000; VAX F (bias 128,
        // hidden bit at 0.5) words 0x4348 0x0000, each little-endian.
        static const uint8_t rate[4][4] = {
            {0}, {0, 0, 0x48, 0x42}, {0x48, 0x43, 0, 0}, {0x42, 0x48, 0, 0}};
        assert_memory_equal(b.d + 20, rate[cases[i].proc], 4);
        check_synth(&cases[i], path);
    }
}

// 70 000 frames (more than the header's 16-bit count): TRIAL:ACTUAL_END_FIELD.
static void long_file(void **s)
{
    (void)s;
    static wbuf b;
    synth y = {MSYN_C3D_INTEL, 0, 70000, 3, 1, 1, 0, 0.05, 1.0};
    char path[256];
    snprintf(path, sizeof path, "%s/long.c3d", test_dir);
    write_synth(&b, &y, path);
    check_synth(&y, path);
}

static void expect_parse_error(const uint8_t *d, size_t n, const char *text)
{
    msyn_c3d c;
    char err[256] = "";
    int rc = msyn_c3d_parse(d, n, "bad.c3d", &c, err, sizeof err);
    if (rc != MSYN_EPARSE || !strstr(err, text))
        fprintf(stderr, "rc %d, err '%s', expected '%s'\n", rc, err, text);
    assert_int_equal(rc, MSYN_EPARSE);
    assert_non_null(strstr(err, text));
    assert_null(c.points);
}

static void malformed(void **s)
{
    (void)s;
    static wbuf b;
    static uint8_t d[sizeof b.d];
    synth y = {MSYN_C3D_INTEL, 0, 10, 3, 2, 2, 0, 0.05, 1.0};
    char path[256];
    snprintf(path, sizeof path, "%s/ok.c3d", test_dir);
    write_synth(&b, &y, path);
    expect_parse_error(b.d, 100, "bad.c3d: byte 100: shorter than the 512-byte header");
    memcpy(d, b.d, b.len), d[1] = 0x51;
    expect_parse_error(d, b.len, "byte 1: not a C3D file");
    memcpy(d, b.d, b.len), d[0] = 40;
    expect_parse_error(d, b.len, "byte 0: parameter section outside the file");
    memcpy(d, b.d, b.len), d[512 + 3] = 90;
    expect_parse_error(d, b.len, "byte 515: processor type");
    // The data cut one byte short.
    expect_parse_error(b.d, b.len - 1, "the file ends before frame 10 of 10");
    // The first parameter (POINT:USED after the group) with type 3.
    memcpy(d, b.d, b.len);
    size_t used = 512 + 4 + 2 + 5 + 2 + 1; // group record: len, id, "POINT", link, description length
    assert_int_equal(d[used + 2], 'U');
    d[used + 2 + 4 + 2] = 3;
    char want[64];
    snprintf(want, sizeof want, "byte %zu: parameter type", used + 2 + 4 + 2);
    expect_parse_error(d, b.len, want);
    // POINT:SCALE 0.
    y.scale = 0;
    snprintf(path, sizeof path, "%s/zero_scale.c3d", test_dir);
    write_synth(&b, &y, path);
    expect_parse_error(b.d, b.len, "parameter POINT:SCALE");
    // Missing file.
    msyn_c3d c;
    char err[256];
    assert_int_equal(msyn_c3d_read("/nonexistent/x.c3d", &c, err, sizeof err), MSYN_EIO);
}

static void cli(void **s)
{
    (void)s;
    static wbuf b;
    synth y = {MSYN_C3D_INTEL, 0, 10, 3, 2, 2, 0, 0.25, 1.0}; // a scale exact in float32
    char path[256];
    snprintf(path, sizeof path, "%s/cli.c3d", test_dir);
    write_synth(&b, &y, path);
    assert_int_equal(test_cli_run("c3d $D/cli.c3d --list"), 0);
    assert_int_equal(test_cli_run("c3d $D/cli.c3d --markers $D/m.csv --analog $D/a.csv"), 0);
    char mp[256];
    snprintf(mp, sizeof mp, "%s/m.csv", test_dir);
    FILE *fp = fopen(mp, "r");
    assert_non_null(fp);
    char line[1024];
    assert_non_null(fgets(line, sizeof line, fp));
    assert_string_equal(line, "time_s,M1_x,M1_y,M1_z,M2_x,M2_y,M2_z,MK3_x,MK3_y,MK3_z\n");
    assert_non_null(fgets(line, sizeof line, fp));
    assert_string_equal(line, "0,96.75,106.75,116.75,196.75,206.75,216.75,296.75,306.75,316.75\n");
    fclose(fp);
    // A file cut short: exit 2, the byte named, nothing written.
    fp = fopen(path, "wb");
    assert_int_equal(fwrite(b.d, 1, b.len - 10, fp), b.len - 10);
    fclose(fp);
    assert_int_equal(test_cli_run("c3d $D/cli.c3d --markers $D/m2.csv"), 2);
    assert_true(test_cli_stderr_has("cli.c3d: byte"));
    snprintf(mp, sizeof mp, "%s/m2.csv", test_dir);
    assert_null(fopen(mp, "r"));
    assert_int_equal(test_cli_run("c3d"), 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pyomeca_file), cmocka_unit_test(pyomeca_emg_csv), cmocka_unit_test(synthetic),
        cmocka_unit_test(long_file),    cmocka_unit_test(malformed),       cmocka_unit_test(cli),
    };
    return cmocka_run_group_tests(tests, test_cli_setup, test_dir_teardown);
}
