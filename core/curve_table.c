#include "curve_table.h"
#include "curves.h"
#include "errors.h"

#include <math.h>
#include <stdlib.h>

enum { KNOTS_PER_UNIT = 1024 };

static int build(msyn_curve_lut *t, double lo, double hi, double (*f)(double),
                 double (*df)(double))
{
    double h = 1.0 / KNOTS_PER_UNIT;
    t->n = (int)lround((hi - lo) * KNOTS_PER_UNIT) + 1;
    t->lo = lo;
    t->hi = lo + (t->n - 1) * h;
    t->inv_h = KNOTS_PER_UNIT;
    // one zero knot past hi: at x = hi the look-up takes interval n - 1 with
    // s = 0, where the weights of the knot past the end are exactly 0
    t->y = malloc(sizeof(double) * (size_t)(t->n + 1));
    t->dy = malloc(sizeof(double) * (size_t)(t->n + 1));
    if (!t->y || !t->dy)
        return MSYN_ENOMEM;
    for (int i = 0; i < t->n; i++) {
        double x = lo + i * h; // exact: h is a power of two
        t->y[i] = f(x);
        t->dy[i] = df(x) * h;
    }
    t->y[t->n] = t->dy[t->n] = 0.0;
    return 0;
}

static double fl_exact(double l) { return msyn_curve_fl(MSYN_CURVES_DEGROOTE2016, l); }
static double fv_exact(double v) { return msyn_curve_fv(MSYN_CURVES_DEGROOTE2016, v); }
static double fp_exact(double l) { return msyn_curve_fp(MSYN_CURVES_DEGROOTE2016, l); }
static double fp_slope(double l) { return msyn_curve_fp_slope(MSYN_CURVES_DEGROOTE2016, l); }
static double fl_slope(double l) { return msyn_curve_fl_slope(MSYN_CURVES_DEGROOTE2016, l); }
static double fv_slope(double v) { return msyn_curve_fv_slope(MSYN_CURVES_DEGROOTE2016, v); }

int msyn_curve_tables_build(msyn_curve_tables *t)
{
    t->fl.y = t->fl.dy = t->fp.y = t->fp.dy = t->fv.y = t->fv.dy = NULL;
    // f_l over the fibre lengths a joint's range reaches; f_v over +-1.5 v_max,
    // inside the range where the raw f_v stays positive (it crosses 0 near v = -1.07).
    if (build(&t->fl, 0.25, 2.25, fl_exact, fl_slope) ||
        build(&t->fp, 1.0, 2.25, fp_exact, fp_slope) ||
        build(&t->fv, -1.0, 1.5, fv_exact, fv_slope)) {
        msyn_curve_tables_free(t);
        return MSYN_ENOMEM;
    }
    return 0;
}

void msyn_curve_tables_free(msyn_curve_tables *t)
{
    msyn_curve_lut *all[3] = {&t->fl, &t->fp, &t->fv};
    for (int i = 0; i < 3; i++) {
        free(all[i]->y);
        free(all[i]->dy);
        all[i]->y = all[i]->dy = NULL;
    }
}

// The external definitions of the header's inline look-ups.
extern inline double msyn_lut_eval(const msyn_curve_lut *t, double x);
extern inline double msyn_lut_fl(const msyn_curve_tables *t, double l);
extern inline double msyn_lut_fp(const msyn_curve_tables *t, double l);
extern inline double msyn_lut_fv(const msyn_curve_tables *t, double v);
