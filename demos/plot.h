// PNG figures for people to look at (PLplot's cairo driver): panels of line
// series, and grouped bar charts. Files appear complete or not at all.
#ifndef MSYN_PLOT_H
#define MSYN_PLOT_H

#include <stddef.h>

/// One curve: n points (x[i], y[i]); dashed draws it dashed; color indexes a palette.
typedef struct msyn_series {
    const char *label;
    const double *x, *y;
    int n;
    int dashed;
    int color;
} msyn_series;

/// One panel of a figure.
typedef struct msyn_panel {
    const char *title, *xlabel, *ylabel;
    const msyn_series *series;
    int n_series;
} msyn_panel;

/// Panels laid out in `cols` columns, in a width x height PNG at path.
int msyn_plot_lines(const char *path, int width, int height, const msyn_panel *panels,
                    int n_panels, int cols, char *err, size_t err_len);

/// One bar panel per group (rows of a matrix): values[g][b] for bar b of group g,
/// bars named labels[b], groups titled group_titles[g], stacked vertically.
int msyn_plot_bars(const char *path, int width, int height, const char *title,
                   const char *const *labels, int n_bars, const double *const *values,
                   const char *const *group_titles, int n_groups, char *err, size_t err_len);

#endif
