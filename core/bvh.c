#include "bvh.h"
#include "text_file.h"
#include "errors.h"
#include "rotation.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

// A cursor over the text that knows its line; tokens are blank-separated.
typedef struct cursor {
    const char *p, *name;
    int line;
    char *err;
    size_t n;
} cursor;

static void skip_blank(cursor *c)
{
    for (; *c->p && isspace((unsigned char)*c->p); c->p++)
        if (*c->p == '\n')
            c->line++;
}

// Next token into buf; returns its length (0 at end of text).
static int token(cursor *c, char *buf, size_t cap)
{
    skip_blank(c);
    size_t k = 0;
    while (*c->p && !isspace((unsigned char)*c->p)) {
        if (k + 1 < cap)
            buf[k++] = *c->p;
        c->p++;
    }
    buf[k] = '\0';
    return (int)k;
}

static int fail(cursor *c, const char *fmt, const char *what)
{
    char msg[256];
    snprintf(msg, sizeof msg, fmt, what);
    return msyn_fail(c->err, c->n, MSYN_EPARSE, "%s:%d: %s", c->name, c->line, msg);
}

static int expect(cursor *c, const char *word)
{
    char t[128];
    if (!token(c, t, sizeof t))
        return fail(c, "unexpected end of file, expected '%s'", word);
    if (strcmp(t, word)) {
        char msg[200];
        snprintf(msg, sizeof msg, "expected '%s', found '%.60s'", word, t);
        return fail(c, "%s", msg);
    }
    return 0;
}

static int number(cursor *c, double *v, const char *what)
{
    char t[128], *end;
    if (!token(c, t, sizeof t))
        return fail(c, "unexpected end of file in %s", what);
    errno = 0;
    *v = strtod(t, &end);
    if (*end || errno == ERANGE || !isfinite(*v)) {
        char msg[220];
        snprintf(msg, sizeof msg, "%s: '%.60s' is not a finite number", what, t);
        return fail(c, "%s", msg);
    }
    return 0;
}

static int channel_kind(const char *s)
{
    static const char *const names[] = {"Xposition", "Yposition", "Zposition",
                                        "Xrotation", "Yrotation", "Zrotation"};
    for (int i = 0; i < 6; i++)
        if (!strcmp(s, names[i]))
            return i;
    return -1;
}

static int add_joint(msyn_bvh *b, int *cap)
{
    if (b->n_joints == *cap) {
        int nc = *cap ? 2 * *cap : 32;
        msyn_bvh_joint *nj = realloc(b->joint, sizeof *nj * (size_t)nc);
        if (!nj)
            return -1;
        b->joint = nj, *cap = nc;
    }
    memset(&b->joint[b->n_joints], 0, sizeof b->joint[0]);
    return b->n_joints++;
}

// Body of a ROOT/JOINT after its name: { OFFSET ... CHANNELS ... children }.
static int parse_joint(cursor *c, msyn_bvh *b, int *cap, int parent, int depth)
{
    char t[128];
    if (depth > 256)
        return fail(c, "%s", "hierarchy nested too deeply");
    int me = add_joint(b, cap);
    if (me < 0)
        return msyn_fail(c->err, c->n, MSYN_ENOMEM, "out of memory");
    int line = c->line;
    if (!token(c, t, sizeof t))
        return fail(c, "%s", "unexpected end of file: joint without a name");
    msyn_bvh_joint *j = &b->joint[me];
    if (strlen(t) >= sizeof j->name)
        return fail(c, "%s", "joint name longer than 63 characters");
    memcpy(j->name, t, strlen(t) + 1);
    j->parent = parent;
    j->line = line;
    int rc;
    if ((rc = expect(c, "{")) || (rc = expect(c, "OFFSET")))
        return rc;
    for (int k = 0; k < 3; k++)
        if ((rc = number(c, &b->joint[me].offset[k], "OFFSET")))
            return rc;
    if ((rc = expect(c, "CHANNELS")))
        return rc;
    double nch;
    if ((rc = number(c, &nch, "CHANNELS count")))
        return rc;
    if (nch != floor(nch) || nch < 0 || nch > MSYN_BVH_MAX_CHANNELS)
        return fail(c, "%s", "CHANNELS count must be an integer 0..6");
    j = &b->joint[me];
    j->n_channels = (int)nch;
    j->first_channel = b->n_channels;
    b->n_channels += j->n_channels;
    for (int k = 0; k < j->n_channels; k++) {
        if (!token(c, t, sizeof t))
            return fail(c, "%s", "unexpected end of file in CHANNELS");
        int kind = channel_kind(t);
        if (kind < 0) {
            char msg[200];
            snprintf(msg, sizeof msg,
                     "unknown channel '%.60s' (CHANNELS says %d; expected X/Y/Z position/rotation)",
                     t, j->n_channels);
            return fail(c, "%s", msg);
        }
        b->joint[me].channel[k] = (msyn_bvh_channel)kind;
    }
    for (;;) {
        if (!token(c, t, sizeof t))
            return fail(c, "%s", "unexpected end of file: missing '}'");
        if (!strcmp(t, "}"))
            return 0;
        if (!strcmp(t, "JOINT")) {
            if ((rc = parse_joint(c, b, cap, me, depth + 1)))
                return rc;
        } else if (!strcmp(t, "End")) {
            if ((rc = expect(c, "Site")) || (rc = expect(c, "{")) || (rc = expect(c, "OFFSET")))
                return rc;
            double o[3];
            for (int k = 0; k < 3; k++)
                if ((rc = number(c, &o[k], "End Site OFFSET")))
                    return rc;
            if ((rc = expect(c, "}")))
                return rc;
            b->joint[me].has_end = 1;
            memcpy(b->joint[me].end_offset, o, sizeof o);
        } else {
            char msg[200];
            snprintf(msg, sizeof msg, "expected JOINT, End Site or '}', found '%.60s'", t);
            return fail(c, "%s", msg);
        }
    }
}

// The motion section: one frame per line, exactly n_channels numbers each.
static int parse_motion(cursor *c, msyn_bvh *b)
{
    char t[128];
    int rc;
    if ((rc = expect(c, "MOTION")) || (rc = expect(c, "Frames:")))
        return rc;
    double nf, ft;
    if ((rc = number(c, &nf, "Frames")))
        return rc;
    if (nf != floor(nf) || nf < 1 || nf > 1e8)
        return fail(c, "%s", "Frames must be a positive integer");
    if ((rc = expect(c, "Frame")))
        return rc;
    if (!token(c, t, sizeof t) || strcmp(t, "Time:"))
        return fail(c, "%s", "expected 'Frame Time:'");
    if ((rc = number(c, &ft, "Frame Time")))
        return rc;
    if (!(ft > 0))
        return fail(c, "%s", "Frame Time must be positive");
    b->n_frames = (int)nf;
    b->frame_time = ft;
    if (b->n_channels == 0)
        return fail(c, "%s", "the hierarchy has no channels");
    // Grow with the frames actually read: a lying Frames count must not allocate gigabytes.
    int cap = (int)fmin(b->n_frames, fmax(1.0, 65536.0 / b->n_channels));
    b->motion = malloc(sizeof(double) * (size_t)cap * (size_t)b->n_channels);
    if (!b->motion)
        return msyn_fail(c->err, c->n, MSYN_ENOMEM, "out of memory");
    // Move to the start of the line after "Frame Time:".
    while (*c->p && *c->p != '\n')
        c->p++;
    for (int f = 0; f < b->n_frames; f++) {
        // To the start of the next non-blank line.
        for (;;) {
            if (*c->p == '\n')
                c->p++, c->line++;
            const char *e = c->p;
            while (*e == ' ' || *e == '\t' || *e == '\r')
                e++;
            if (*e == '\n') {
                c->p = e;
                continue;
            }
            if (!*e)
                c->p = e;
            break;
        }
        if (!*c->p) {
            char msg[160];
            snprintf(msg, sizeof msg, "truncated motion: %d of %d frames", f, b->n_frames);
            return fail(c, "%s", msg);
        }
        if (f == cap) {
            cap = cap > b->n_frames / 2 ? b->n_frames : 2 * cap;
            double *nm = realloc(b->motion, sizeof(double) * (size_t)cap * (size_t)b->n_channels);
            if (!nm)
                return msyn_fail(c->err, c->n, MSYN_ENOMEM, "out of memory");
            b->motion = nm;
        }
        double *row = b->motion + (size_t)f * b->n_channels;
        int k = 0;
        for (;;) {
            // Any blank but the newline ('\f' or '\v' too: a token is never empty).
            while (*c->p != '\n' && isspace((unsigned char)*c->p))
                c->p++;
            if (!*c->p || *c->p == '\n')
                break;
            const char *s = c->p;
            while (*c->p && !isspace((unsigned char)*c->p))
                c->p++;
            char buf[128], *end;
            size_t len = (size_t)(c->p - s);
            if (len >= sizeof buf)
                len = sizeof buf - 1;
            memcpy(buf, s, len);
            buf[len] = '\0';
            errno = 0;
            double v = strtod(buf, &end);
            if (*end || errno == ERANGE || !isfinite(v)) {
                char msg[200];
                snprintf(msg, sizeof msg, "frame %d, value %d: '%.60s' is not a finite number", f,
                         k + 1, buf);
                return fail(c, "%s", msg);
            }
            if (k < b->n_channels)
                row[k] = v;
            k++;
        }
        if (k != b->n_channels) {
            char msg[160];
            snprintf(msg, sizeof msg, "frame %d has %d values, the hierarchy has %d channels", f, k,
                     b->n_channels);
            return fail(c, "%s", msg);
        }
    }
    skip_blank(c);
    if (*c->p)
        return fail(c, "%s", "extra data after the last frame (Frames count too small?)");
    return 0;
}

int msyn_bvh_parse(const char *text, const char *name, msyn_bvh *b, char *err, size_t n)
{
    memset(b, 0, sizeof *b);
    cursor c = {text, name, 1, err, n};
    int cap = 0, rc;
    if ((rc = expect(&c, "HIERARCHY")) || (rc = expect(&c, "ROOT")) ||
        (rc = parse_joint(&c, b, &cap, -1, 0)))
        goto out;
    skip_blank(&c);
    if (!strncmp(c.p, "ROOT", 4)) {
        rc = fail(&c, "%s", "more than one ROOT is not supported");
        goto out;
    }
    rc = parse_motion(&c, b);
out:
    if (rc)
        msyn_bvh_free(b);
    return rc;
}

int msyn_bvh_read(const char *path, msyn_bvh *b, char *err, size_t n)
{
    memset(b, 0, sizeof *b);
    int rc;
    char *buf = msyn_read_text_file(path, "BVH", err, n, &rc);
    if (!buf)
        return rc;
    rc = msyn_bvh_parse(buf, path, b, err, n);
    free(buf);
    return rc;
}

void msyn_bvh_free(msyn_bvh *b)
{
    free(b->joint);
    free(b->motion);
    memset(b, 0, sizeof *b);
}

int msyn_bvh_find(const msyn_bvh *b, const char *name)
{
    for (int j = 0; j < b->n_joints; j++)
        if (!strcmp(b->joint[j].name, name))
            return j;
    return -1;
}

void msyn_bvh_local_rotation(const msyn_bvh *b, int f, int j, double rot[9])
{
    const msyn_bvh_joint *jt = &b->joint[j];
    const double *row = b->motion + (size_t)f * b->n_channels + jt->first_channel;
    double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, m[9], t[9];
    for (int k = 0; k < jt->n_channels; k++) {
        if (jt->channel[k] < MSYN_BVH_XROT)
            continue;
        msyn_rot_coord((int)jt->channel[k] - MSYN_BVH_XROT, row[k] * M_PI / 180.0, m);
        msyn_rot_mul(r, m, t);
        memcpy(r, t, sizeof r);
    }
    memcpy(rot, r, sizeof r);
}

void msyn_bvh_fk(const msyn_bvh *b, int f, double *pos, double *rot, double *end)
{
    for (int j = 0; j < b->n_joints; j++) {
        const msyn_bvh_joint *jt = &b->joint[j];
        const double *row = b->motion + (size_t)f * b->n_channels + jt->first_channel;
        double off[3] = {jt->offset[0], jt->offset[1], jt->offset[2]}, loc[9];
        // Position channels add to the offset (CMU: root only, offset zero).
        for (int k = 0; k < jt->n_channels; k++)
            if (jt->channel[k] < MSYN_BVH_XROT)
                off[jt->channel[k]] += row[k];
        msyn_bvh_local_rotation(b, f, j, loc);
        if (jt->parent < 0) {
            memcpy(pos + 3 * j, off, sizeof off);
            memcpy(rot + 9 * j, loc, sizeof loc);
        } else {
            double w[3];
            msyn_rot_apply(rot + 9 * jt->parent, off, w);
            for (int k = 0; k < 3; k++)
                pos[3 * j + k] = pos[3 * jt->parent + k] + w[k];
            msyn_rot_mul(rot + 9 * jt->parent, loc, rot + 9 * j);
        }
        if (end && jt->has_end) {
            double w[3];
            msyn_rot_apply(rot + 9 * j, jt->end_offset, w);
            for (int k = 0; k < 3; k++)
                end[3 * j + k] = pos[3 * j + k] + w[k];
        }
    }
}
