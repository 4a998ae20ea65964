#include "plot.h"
#include "errors.h"

#include <math.h>
#include <plplot.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

// A palette readable on white: blue, orange, green, red, purple, brown, pink, grey.
static const int palette[][3] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40},
                                 {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127}};
enum { N_PALETTE = sizeof palette / sizeof palette[0], INK = 15, FIRST_COLOR = 1 };

static void begin(const char *tmp, int width, int height, int cols, int rows)
{
    plsdev("pngcairo");
    plsfnam(tmp);
    plspage(0, 0, width, height, 0, 0);
    plscol0(0, 255, 255, 255); // background
    plscol0(INK, 0, 0, 0);
    for (int i = 0; i < N_PALETTE; i++)
        plscol0(FIRST_COLOR + i, palette[i][0], palette[i][1], palette[i][2]);
    plssub(cols, rows);
    plinit();
    // characters shrink with the number of rows so labels and titles never collide
    plschr(0.0, rows > 3 ? 0.9 * 3.0 / rows + 0.1 : 0.9);
}

static int finish(const char *tmp, const char *path, char *err, size_t n)
{
    plend();
    if (access(tmp, F_OK) != 0 || rename(tmp, path) != 0) {
        remove(tmp);
        return msyn_fail(err, n, MSYN_EIO, "%s: could not write the figure", path);
    }
    return 0;
}

static void range(const msyn_panel *p, double *x0, double *x1, double *y0, double *y1)
{
    *x0 = *y0 = INFINITY;
    *x1 = *y1 = -INFINITY;
    for (int s = 0; s < p->n_series; s++)
        for (int i = 0; i < p->series[s].n; i++) {
            double x = p->series[s].x[i], y = p->series[s].y[i];
            if (!isfinite(x) || !isfinite(y))
                continue;
            *x0 = fmin(*x0, x), *x1 = fmax(*x1, x), *y0 = fmin(*y0, y), *y1 = fmax(*y1, y);
        }
    if (!(*x0 < *x1))
        *x0 = isfinite(*x0) ? *x0 - 1 : 0, *x1 = isfinite(*x1) ? *x1 + 1 : 1;
    if (!(*y0 < *y1))
        *y0 = isfinite(*y0) ? *y0 - 1 : 0, *y1 = isfinite(*y1) ? *y1 + 1 : 1;
    double pad = 0.05 * (*y1 - *y0);
    *y0 -= pad, *y1 += pad;
}

// The labelled series' legend (unlabelled ones are left out).
static void legend(const msyn_panel *p)
{
    int n = 0;
    PLINT opt[16], tcol[16], lcol[16], lsty[16];
    PLFLT lwid[16];
    const char *text[16];
    for (int s = 0; s < p->n_series && n < 16; s++) {
        if (!p->series[s].label)
            continue;
        opt[n] = PL_LEGEND_LINE;
        tcol[n] = INK;
        lcol[n] = FIRST_COLOR + p->series[s].color % N_PALETTE;
        lsty[n] = p->series[s].dashed ? 2 : 1;
        lwid[n] = 2.0;
        text[n++] = p->series[s].label;
    }
    if (!n)
        return;
    PLFLT w, h;
    pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_TOP | PL_POSITION_RIGHT |
             PL_POSITION_INSIDE, 0.01, 0.01, 0.08, 0, INK, 1, 0, 0, n, opt, 1.0, 0.8, 2.0, 1.0, tcol,
             text, NULL, NULL, NULL, NULL, lcol, lsty, lwid, NULL, NULL, NULL, NULL);
}

// The panel's plot area inside its subpage with margins in character heights,
// so the vertical tick labels and the axis labels fit at any size: 7 on the
// left (tick labels written horizontally, then the label), 4.5 below, 3 above
// (the title), 2.5 on the right (the last x tick label's right half).
static void margins_viewport(void)
{
    PLFLT def, ht, x0, x1, y0, y1;
    plgchr(&def, &ht);
    plgspa(&x0, &x1, &y0, &y1);
    double w = x1 - x0, h = y1 - y0;
    double l = fmin(fmax(7.0 * ht / w, 0.06), 0.3), r = fmin(fmax(2.5 * ht / w, 0.02), 0.1);
    double b = fmin(fmax(4.5 * ht / h, 0.08), 0.3), t = fmin(fmax(3.0 * ht / h, 0.06), 0.2);
    plvpor(l, 1 - r, b, 1 - t);
}

static int plot_lines(const char *path, int width, int height, const msyn_panel *panels,
                      int n_panels, int cols, char *err, size_t n)
{
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.tmp%ld", path, (long)getpid());
    int rows = (n_panels + cols - 1) / cols;
    begin(tmp, width, height, cols, rows);
    for (int k = 0; k < n_panels; k++) {
        const msyn_panel *p = &panels[k];
        double x0, x1, y0, y1;
        range(p, &x0, &x1, &y0, &y1);
        pladv(0);
        margins_viewport();
        plwind(x0, x1, y0, y1);
        plcol0(INK);
        plwidth(1.0);
        plbox("bcnst", 0, 0, "bcnstv", 0, 0);
        pllab(p->xlabel ? p->xlabel : "", p->ylabel ? p->ylabel : "", p->title ? p->title : "");
        for (int s = 0; s < p->n_series; s++) {
            const msyn_series *se = &p->series[s];
            plcol0(FIRST_COLOR + se->color % N_PALETTE);
            pllsty(se->dashed ? 2 : 1);
            plwidth(2.0);
            plline(se->n, se->x, se->y);
        }
        pllsty(1);
        plwidth(1.0);
        legend(p);
    }
    return finish(tmp, path, err, n);
}

static int plot_bars(const char *path, int width, int height, const char *title,
                     const char *const *labels, int n_bars, const double *const *values,
                     const char *const *group_titles, int n_groups, char *err, size_t n)
{
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.tmp%ld", path, (long)getpid());
    begin(tmp, width, height, 1, n_groups);
    for (int g = 0; g < n_groups; g++) {
        double top = 0.0;
        for (int b = 0; b < n_bars; b++)
            top = fmax(top, values[g][b]);
        top = top > 0.0 ? 1.1 * top : 1.0;
        pladv(0);
        plvpor(0.08, 0.97, g + 1 == n_groups ? 0.35 : 0.15, 0.85);
        plwind(-0.5, n_bars - 0.5, 0.0, top);
        plcol0(INK);
        plbox("bc", 0, 0, "bcnstv", 0, 0);
        char head[256];
        snprintf(head, sizeof head, "%s%s%s", g == 0 && title ? title : "", g == 0 && title ? "  " : "",
                 group_titles && group_titles[g] ? group_titles[g] : "");
        pllab("", "", head);
        plcol0(FIRST_COLOR + g % N_PALETTE);
        for (int b = 0; b < n_bars; b++) {
            PLFLT x[4] = {b - 0.35, b - 0.35, b + 0.35, b + 0.35};
            PLFLT y[4] = {0, values[g][b], values[g][b], 0};
            plfill(4, x, y);
        }
        if (g + 1 == n_groups) {
            plcol0(INK);
            for (int b = 0; b < n_bars; b++)
                plmtex("b", 1.0, (b + 0.5) / n_bars, 0.5, labels[b]);
        }
    }
    return finish(tmp, path, err, n);
}

// PLplot keeps one current stream for the process: a batch's jobs, figuring
// on several threads at once, take turns.
static pthread_mutex_t plplot_lock = PTHREAD_MUTEX_INITIALIZER;

int msyn_plot_lines(const char *path, int width, int height, const msyn_panel *panels,
                    int n_panels, int cols, char *err, size_t n)
{
    pthread_mutex_lock(&plplot_lock);
    int rc = plot_lines(path, width, height, panels, n_panels, cols, err, n);
    pthread_mutex_unlock(&plplot_lock);
    return rc;
}

int msyn_plot_bars(const char *path, int width, int height, const char *title,
                   const char *const *labels, int n_bars, const double *const *values,
                   const char *const *group_titles, int n_groups, char *err, size_t n)
{
    pthread_mutex_lock(&plplot_lock);
    int rc = plot_bars(path, width, height, title, labels, n_bars, values, group_titles,
                       n_groups, err, n);
    pthread_mutex_unlock(&plplot_lock);
    return rc;
}
