#include "contact_sheet.h"
#include "errors.h"

#include <cairo.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

static const double colour[3][3] = {{0.45, 0.45, 0.5}, {0.8, 0.25, 0.2}, {0.2, 0.4, 0.8}};

// Project p on the view plane: horizontal coordinate along h, vertical z.
static void project(const double p[3], const double h[3], double *x, double *y)
{
    *x = p[0] * h[0] + p[1] * h[1] + p[2] * h[2];
    *y = p[2];
}

static void draw_view(cairo_t *cr, const msyn_sheet_frame *f, const double h[3],
                      const double depth[3], double cx, double base, double scale, double ground)
{
    // Far segments first (painter's order: depth grows toward the viewer).
    int order[128], n = f->n_seg < 128 ? f->n_seg : 128;
    double key[128];
    for (int i = 0; i < n; i++) {
        const msyn_sheet_segment *s = &f->seg[i];
        key[i] = 0;
        for (int k = 0; k < 3; k++)
            key[i] += 0.5 * (s->a[k] + s->b[k]) * depth[k];
        order[i] = i;
    }
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && key[order[j]] < key[order[j - 1]]; j--) {
            int t = order[j];
            order[j] = order[j - 1], order[j - 1] = t;
        }
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (int oi = 0; oi < n; oi++) {
        const msyn_sheet_segment *s = &f->seg[order[oi]];
        double x0, y0, x1, y1;
        project(s->a, h, &x0, &y0), project(s->b, h, &x1, &y1);
        double X0 = cx + scale * x0, Y0 = base - scale * (y0 - ground);
        double X1 = cx + scale * x1, Y1 = base - scale * (y1 - ground);
        const double *c = colour[s->group % 3];
        double w = fmax(2.0, 2 * s->radius * scale);
        // Dark outline, then the fill, then a light core for a shaded look.
        cairo_set_source_rgb(cr, 0.15 * c[0], 0.15 * c[1], 0.15 * c[2]);
        cairo_set_line_width(cr, w + 2);
        cairo_move_to(cr, X0, Y0), cairo_line_to(cr, X1, Y1), cairo_stroke(cr);
        cairo_set_source_rgb(cr, c[0], c[1], c[2]);
        cairo_set_line_width(cr, w);
        cairo_move_to(cr, X0, Y0), cairo_line_to(cr, X1, Y1), cairo_stroke(cr);
        cairo_set_source_rgba(cr, 1, 1, 1, 0.35);
        cairo_set_line_width(cr, w * 0.35);
        cairo_move_to(cr, X0, Y0), cairo_line_to(cr, X1, Y1), cairo_stroke(cr);
    }
}

int msyn_contact_sheet(const char *path, const char *title, const msyn_sheet_frame *frames,
                       int n_frames, const double fwd[3], char *err, size_t n)
{
    if (n_frames < 1)
        return msyn_fail(err, n, MSYN_EINVAL, "contact sheet: no frames");
    double left[3] = {-fwd[1], fwd[0], 0};
    // Scale from the largest extent over all frames and both views.
    double zmin = INFINITY, zmax = -INFINITY, span = 0;
    for (int f = 0; f < n_frames; f++) {
        double c0 = 0, c1 = 0;
        int m = 0;
        for (int i = 0; i < frames[f].n_seg; i++)
            for (int e = 0; e < 2; e++) {
                const double *p = e ? frames[f].seg[i].b : frames[f].seg[i].a;
                zmin = fmin(zmin, p[2]), zmax = fmax(zmax, p[2]);
                c0 += p[0] * fwd[0] + p[1] * fwd[1], c1 += p[0] * left[0] + p[1] * left[1], m++;
            }
        c0 /= m, c1 /= m;
        for (int i = 0; i < frames[f].n_seg; i++)
            for (int e = 0; e < 2; e++) {
                const double *p = e ? frames[f].seg[i].b : frames[f].seg[i].a;
                span = fmax(span, fabs(p[0] * fwd[0] + p[1] * fwd[1] - c0));
                span = fmax(span, fabs(p[0] * left[0] + p[1] * left[1] - c1));
            }
    }
    const int cw = 210, ch = 300, top = 40, label = 18;
    int W = cw * n_frames, H = top + 2 * (ch + label);
    double height = zmax - zmin + 0.1;
    double scale = fmin((ch - 20) / height, (cw - 10) / (2 * span + 0.3));
    cairo_surface_t *sf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
    cairo_t *cr = cairo_create(sf);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    cairo_set_font_size(cr, 16);
    cairo_move_to(cr, 10, 24);
    cairo_show_text(cr, title ? title : "");
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    for (int row = 0; row < 2; row++) {
        // Side: seen from the character's right, forward to the image's right.
        // Front: seen from ahead, so the character's left is on the image's right.
        const double *h = row == 0 ? fwd : left;
        // Depth: toward the viewer is drawn last. Side view: the viewer is on
        // the character's right (so forward points to the image's right).
        double depth[3] = {row == 0 ? -left[0] : fwd[0], row == 0 ? -left[1] : fwd[1], 0};
        for (int f = 0; f < n_frames; f++) {
            double cx0 = f * cw, cy0 = top + row * (ch + label);
            // Centre each figure on its own pelvis-ish mean.
            double c = 0;
            int m = 0;
            for (int i = 0; i < frames[f].n_seg; i++)
                for (int e = 0; e < 2; e++) {
                    const double *p = e ? frames[f].seg[i].b : frames[f].seg[i].a;
                    c += p[0] * h[0] + p[1] * h[1], m++;
                }
            c /= m;
            double base = cy0 + ch - 10;
            cairo_set_source_rgb(cr, 0.93, 0.93, 0.9);
            cairo_rectangle(cr, cx0 + 2, cy0, cw - 4, ch);
            cairo_fill(cr);
            cairo_set_source_rgb(cr, 0.5, 0.45, 0.4);
            cairo_set_line_width(cr, 2);
            cairo_move_to(cr, cx0 + 6, base), cairo_line_to(cr, cx0 + cw - 6, base), cairo_stroke(cr);
            draw_view(cr, &frames[f], h, depth, cx0 + cw / 2.0 - scale * c, base, scale, zmin);
            char text[64];
            snprintf(text, sizeof text, "%s  t = %.2f s", row == 0 ? "side" : "front", frames[f].time);
            cairo_set_source_rgb(cr, 0, 0, 0);
            cairo_set_font_size(cr, 12);
            cairo_move_to(cr, cx0 + 8, cy0 + ch + 14);
            cairo_show_text(cr, text);
        }
    }
    cairo_destroy(cr);
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.tmp%ld.png", path, (long)getpid());
    cairo_status_t st = cairo_surface_write_to_png(sf, tmp);
    cairo_surface_destroy(sf);
    if (st != CAIRO_STATUS_SUCCESS || rename(tmp, path) != 0) {
        remove(tmp);
        return msyn_fail(err, n, MSYN_EIO, "%s: cannot write PNG (%s)", path,
                         cairo_status_to_string(st));
    }
    return 0;
}
