#include "throw_frames.h"
#include "atomic_write.h"
#include "cli.h"

#include <cairo.h>
#include <gif_lib.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void msyn_frames_capture(void *ctx, const msyn_skel_throw *s, double t)
{
    msyn_frames *f = ctx;
    if (t < f->t_from - 1e-9 || f->n >= MSYN_FRAMES_MAX)
        return;
    const msyn_ball_def *bd = &s->ball_def;
    const msyn_skeleton *sk = s->sk;
    int k = f->n++, m = sk->n_bodies < MSYN_FRAME_SEGS ? sk->n_bodies : MSYN_FRAME_SEGS;
    f->n_seg = m;
    f->time[k] = t;
    for (int b = 0; b < m; b++) {
        double a[3], e[3];
        msyn_skeleton_joint_centre(sk, b, a);
        msyn_skeleton_distal_end(sk, b, e);
        double *q = f->seg[k][b];
        q[0] = (a[0] - bd->origin[0]) * bd->direction[0] + (a[1] - bd->origin[1]) * bd->direction[1];
        q[1] = a[2];
        q[2] = (e[0] - bd->origin[0]) * bd->direction[0] + (e[1] - bd->origin[1]) * bd->direction[1];
        q[3] = e[2];
        f->radius[b] = sk->spec[b].geom == MSYN_GEOM_BOX ? 0.5 * sk->spec[b].box[2] : sk->spec[b].radius;
        f->right[b] = sk->spec[b].name[0] == 'r' && sk->spec[b].name[1] == '_';
    }
    const dReal *p = s->ball_live ? dBodyGetPosition(s->ball.body) : NULL;
    f->ball[k][0] = p ? (p[0] - bd->origin[0]) * bd->direction[0] + (p[1] - bd->origin[1]) * bd->direction[1] : NAN;
    f->ball[k][1] = p ? p[2] : NAN;
    f->ball_radius = bd->radius;
    f->target_u = s->ball.def.target_distance;
    f->target_radius = s->ball.def.target_radius;
}

enum { W = 1000, H = 320 };

// World (u ahead, z up) to pixels: u from -1 m to the scene's far end.
typedef struct view {
    double scale, u0;
} view;

static double X(const view *v, double u) { return (u - v->u0) * v->scale; }
static double Y(const view *v, double z) { return H - 30 - z * v->scale; }

static void draw_pose(cairo_t *cr, const view *v, const msyn_frames *f, int k, double alpha)
{
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (int pass = 0; pass < 2; pass++) // left side and trunk first, the right arm on top
        for (int b = 0; b < f->n_seg; b++) {
            if (f->right[b] != pass)
                continue;
            const double *q = f->seg[k][b];
            cairo_set_source_rgba(cr, pass ? 0.8 : 0.45, pass ? 0.25 : 0.45, pass ? 0.2 : 0.5, alpha);
            cairo_set_line_width(cr, fmax(2.0, 2 * f->radius[b] * v->scale));
            cairo_move_to(cr, X(v, q[0]), Y(v, q[1]));
            cairo_line_to(cr, X(v, q[2]), Y(v, q[3]));
            cairo_stroke(cr);
        }
    if (isfinite(f->ball[k][0])) {
        cairo_set_source_rgba(cr, 0.55, 0.3, 0.1, alpha);
        cairo_arc(cr, X(v, f->ball[k][0]), Y(v, f->ball[k][1]), f->ball_radius * v->scale, 0, 2 * M_PI);
        cairo_fill(cr);
    }
}

static void draw_ground(cairo_t *cr, const view *v, const msyn_frames *f, int upto, const char *text)
{
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_set_source_rgb(cr, 0.5, 0.45, 0.4);
    cairo_set_line_width(cr, 2);
    cairo_move_to(cr, 0, Y(v, 0)), cairo_line_to(cr, W, Y(v, 0)), cairo_stroke(cr);
    for (int m = 0; m <= (int)(W / v->scale) + 1; m++) { // metre ticks
        double u = ceil(v->u0) + m;
        cairo_move_to(cr, X(v, u), Y(v, 0)), cairo_line_to(cr, X(v, u), Y(v, 0) + 6), cairo_stroke(cr);
        char lab[16];
        snprintf(lab, sizeof lab, "%g m", u);
        cairo_move_to(cr, X(v, u) - 8, Y(v, 0) + 20);
        cairo_show_text(cr, lab);
    }
    if (f->target_u > 0) {
        cairo_set_source_rgb(cr, 0.2, 0.6, 0.25);
        cairo_set_line_width(cr, 6);
        cairo_move_to(cr, X(v, f->target_u - f->target_radius), Y(v, 0) - 3);
        cairo_line_to(cr, X(v, f->target_u + f->target_radius), Y(v, 0) - 3);
        cairo_stroke(cr);
    }
    cairo_set_source_rgb(cr, 0.55, 0.3, 0.1);
    cairo_set_line_width(cr, 1.5);
    int started = 0;
    for (int k = 0; k <= upto && k < f->n; k++) {
        if (!isfinite(f->ball[k][0]))
            continue;
        if (!started)
            cairo_move_to(cr, X(v, f->ball[k][0]), Y(v, f->ball[k][1])), started = 1;
        else
            cairo_line_to(cr, X(v, f->ball[k][0]), Y(v, f->ball[k][1]));
    }
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, 10, 20);
    cairo_show_text(cr, text);
}

static int save(cairo_surface_t *sf, const char *path, char *err, size_t n)
{
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    cairo_status_t st = cairo_surface_write_to_png(sf, tmp);
    if (st != CAIRO_STATUS_SUCCESS || rename(tmp, path)) {
        remove(tmp);
        return msyn_fail(err, n, MSYN_EIO, "%s: cannot write (%s)", path, cairo_status_to_string(st));
    }
    return 0;
}

// --- animated GIF -----------------------------------------------------------
// Each frame has its own 256-colour map: the frame's most frequent colours, exact
// (the fills and strokes drawn), the rarer antialiased shades mapped to the
// nearest of them. Distinct colours are counted in an open-addressing table.
enum { GIF_BITS = 19, GIF_SLOTS = 1 << GIF_BITS };
_Static_assert(W * H < GIF_SLOTS / 4 * 3, "every colour of a frame fits the table");

typedef struct gif_out {
    msyn_atomic_file af;
    GifFileType *gif;
    ColorMapObject *map;
    uint32_t *key;    // per slot: 0 empty, else 1 << 24 | RGB
    int *val;         // per slot: pixel count, then palette index
    uint64_t *rank;   // the distinct colours as count << 24 | RGB
    GifPixelType row[W];
} gif_out;

static size_t slot(const uint32_t *key, uint32_t k)
{
    size_t s = (uint32_t)(k * 2654435761u) >> (32 - GIF_BITS);
    while (key[s] && key[s] != k)
        s = (s + 1) & (GIF_SLOTS - 1);
    return s;
}

static int by_count_down(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x < y) - (x > y);
}

static int gif_put(GifFileType *gif, const GifByteType *b, int len)
{
    return (int)fwrite(b, 1, (size_t)len, gif->UserData);
}

static int gif_fail(gif_out *g, int code, char *err, size_t n)
{
    return msyn_fail(err, n, MSYN_EIO, "%s: cannot write the GIF (%s)", g->af.path, GifErrorString(code));
}

// Finish the GIF (rc == 0) or drop its temporary (rc != 0); returns rc or the error.
static int gif_end(gif_out *g, int rc, char *err, size_t n)
{
    int e = 0;
    if (g->gif && EGifCloseFile(g->gif, &e) == GIF_ERROR && !rc)
        rc = gif_fail(g, e, err, n);
    GifFreeMapObject(g->map);
    free(g->key), free(g->val), free(g->rank);
    g->gif = NULL, g->map = NULL, g->key = NULL, g->val = NULL, g->rank = NULL; // a second call is harmless
    if (g->af.fp && !rc)
        rc = msyn_atomic_commit(&g->af, err, n);
    else if (g->af.fp)
        msyn_atomic_abort(&g->af);
    return rc;
}

// Open the temporary, write the header and the loop-forever block (NETSCAPE2.0).
static int gif_open(gif_out *g, const char *path, char *err, size_t n)
{
    static const GifByteType loop[3] = {1, 0, 0}; // sub-block 1: loop count 0 = forever
    int rc = msyn_atomic_open(&g->af, path, err, n), e = 0;
    if (rc)
        return rc;
    g->key = malloc(GIF_SLOTS * sizeof *g->key);
    g->val = malloc(GIF_SLOTS * sizeof *g->val);
    g->rank = malloc((size_t)W * H * sizeof *g->rank);
    g->map = GifMakeMapObject(256, NULL);
    if (!g->key || !g->val || !g->rank || !g->map)
        return gif_end(g, msyn_fail(err, n, MSYN_ENOMEM, "%s: out of memory", path), err, n);
    if (!(g->gif = EGifOpen(g->af.fp, gif_put, &e)))
        return gif_end(g, gif_fail(g, e, err, n), err, n);
    EGifSetGifVersion(g->gif, true);
    if (EGifPutScreenDesc(g->gif, W, H, 8, 0, NULL) == GIF_ERROR ||
        EGifPutExtensionLeader(g->gif, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
        EGifPutExtensionBlock(g->gif, 11, "NETSCAPE2.0") == GIF_ERROR ||
        EGifPutExtensionBlock(g->gif, 3, loop) == GIF_ERROR || EGifPutExtensionTrailer(g->gif) == GIF_ERROR)
        return gif_end(g, gif_fail(g, g->gif->Error, err, n), err, n);
    return 0;
}

// One frame of the surface, shown for delay_cs hundredths of a second.
static int gif_frame(gif_out *g, cairo_surface_t *sf, int delay_cs, char *err, size_t n)
{
    cairo_surface_flush(sf);
    const unsigned char *data = cairo_image_surface_get_data(sf);
    int stride = cairo_image_surface_get_stride(sf), m = 0;
#define PIXEL(x, y) ((((const uint32_t *)(data + (size_t)(y) * stride))[x] & 0xffffffu) | 1u << 24)
    memset(g->key, 0, GIF_SLOTS * sizeof *g->key);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            size_t s = slot(g->key, PIXEL(x, y));
            if (!g->key[s])
                g->key[s] = PIXEL(x, y), g->val[s] = 0;
            g->val[s]++;
        }
    for (size_t s = 0; s < GIF_SLOTS; s++)
        if (g->key[s])
            g->rank[m++] = (uint64_t)g->val[s] << 24 | (g->key[s] & 0xffffffu);
    qsort(g->rank, (size_t)m, sizeof *g->rank, by_count_down);
    GifColorType *c = g->map->Colors;
    memset(c, 0, 256 * sizeof *c);
    for (int i = 0; i < m; i++) {
        uint32_t rgb = g->rank[i] & 0xffffffu;
        int r = rgb >> 16, gr = rgb >> 8 & 255, b = rgb & 255, best = i;
        if (i < 256)
            c[i] = (GifColorType){(GifByteType)r, (GifByteType)gr, (GifByteType)b};
        else
            for (int j = 0, d2 = INT32_MAX; j < 256; j++) {
                int d = (c[j].Red - r) * (c[j].Red - r) + (c[j].Green - gr) * (c[j].Green - gr) +
                        (c[j].Blue - b) * (c[j].Blue - b);
                if (d < d2)
                    d2 = d, best = j;
            }
        g->val[slot(g->key, rgb | 1u << 24)] = best;
    }
    GraphicsControlBlock gcb = {.DisposalMode = DISPOSE_DO_NOT, .DelayTime = delay_cs,
                                .TransparentColor = NO_TRANSPARENT_COLOR};
    GifByteType ext[4];
    int bad = EGifPutExtension(g->gif, GRAPHICS_EXT_FUNC_CODE, (int)EGifGCBToExtension(&gcb, ext), ext) ==
                  GIF_ERROR ||
              EGifPutImageDesc(g->gif, 0, 0, W, H, false, g->map) == GIF_ERROR;
    for (int y = 0; !bad && y < H; y++) {
        for (int x = 0; x < W; x++)
            g->row[x] = (GifPixelType)g->val[slot(g->key, PIXEL(x, y))];
        bad = EGifPutLine(g->gif, g->row, W) == GIF_ERROR;
    }
#undef PIXEL
    return bad ? gif_fail(g, g->gif->Error, err, n) : 0;
}

// Real time from sample k to the next frame's (the last frame: from the previous one), in 1/100 s.
static int frame_delay_cs(const msyn_frames *f, int k, int step)
{
    double d = k + step < f->n ? f->time[k + step] - f->time[k]
               : k >= step       ? f->time[k] - f->time[k - step]
                                 : 0.1;
    long cs = lround(100 * d);
    return cs < 1 ? 1 : (int)cs;
}

int msyn_frames_write(const msyn_frames *f, const char *dir, int every, const char *strip_path,
                      const char *gif_path, const char *title, char *err, size_t n)
{
    if (f->n < 1)
        return msyn_fail(err, n, MSYN_EINVAL, "frames: nothing captured");
    double umax = f->target_u + 1.0;
    for (int k = 0; k < f->n; k++)
        if (isfinite(f->ball[k][0]))
            umax = fmax(umax, f->ball[k][0] + 0.5);
    view v = {.u0 = -1.0};
    v.scale = fmin(W / (umax - v.u0), (H - 50) / 2.3);
    cairo_surface_t *sf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
    cairo_t *cr = cairo_create(sf);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 13);
    int rc = 0, idx = 0, step = every > 0 ? every : 1;
    char path[4096], text[256];
    gif_out g = {0};
    if (gif_path)
        rc = gif_open(&g, gif_path, err, n);
    for (int k = 0; !rc && (dir || gif_path) && k < f->n; k += step) {
        snprintf(text, sizeof text, "%s   t = %.2f s", title, f->time[k]);
        draw_ground(cr, &v, f, k, text);
        draw_pose(cr, &v, f, k, 1.0);
        char name[32];
        snprintf(name, sizeof name, "frame_%03d.png", idx++);
        if (dir)
            rc = save(sf, msyn_cli_path(path, sizeof path, dir, name), err, n);
        if (!rc && gif_path)
            rc = gif_frame(&g, sf, frame_delay_cs(f, k, step), err, n);
    }
    if (gif_path)
        rc = gif_end(&g, rc, err, n);
    if (!rc && strip_path) { // six poses from the start to the last captured sample, older fainter
        draw_ground(cr, &v, f, f->n - 1, title);
        for (int i = 0; i < 6; i++) {
            int k = (int)lround((double)i * (f->n - 1) / 5);
            draw_pose(cr, &v, f, k, 0.25 + 0.15 * i);
        }
        rc = save(sf, strip_path, err, n);
    }
    cairo_destroy(cr);
    cairo_surface_destroy(sf);
    return rc;
}
