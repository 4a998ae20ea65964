#include "throw_frames.h"
#include "cli.h"

#include <cairo.h>
#include <math.h>
#include <stdio.h>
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

int msyn_frames_write(const msyn_frames *f, const char *dir, int every, const char *strip_path,
                      const char *title, char *err, size_t n)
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
    int rc = 0, idx = 0;
    char path[4096], text[256];
    for (int k = 0; !rc && dir && k < f->n; k += every > 0 ? every : 1) {
        snprintf(text, sizeof text, "%s   t = %.2f s", title, f->time[k]);
        draw_ground(cr, &v, f, k, text);
        draw_pose(cr, &v, f, k, 1.0);
        char name[32];
        snprintf(name, sizeof name, "frame_%03d.png", idx++);
        rc = save(sf, msyn_cli_path(path, sizeof path, dir, name), err, n);
    }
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
