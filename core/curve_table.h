// Tabulated curves for the simulation step: the De Groote f_l (three
// Gaussians), f_p (an exponential) and f_v (an asinh) sampled on uniform knots with their exact
// derivatives and evaluated by cubic Hermite interpolation (C1, error below
// 2e-9 over the tabulated range, exact at knots, so f_l(1) = f_v(0) = 1 still
// hold exactly). Outside the range the exact formulas are used.
// The look-ups are inline definitions (C11; their one external definition is
// in curve_table.c) so the muscle layer's inner loop pays no calls for them.
#ifndef MSYN_CURVE_TABLE_H
#define MSYN_CURVE_TABLE_H

#include "curves.h"
#include "export.h"

MSYN_BEGIN_DECLS

/// One tabulated function on [lo, lo + (n - 1) h].
typedef struct msyn_curve_lut {
    double lo, hi, inv_h;
    int n;
    double *y, *dy; ///< values and derivatives times h at the n knots, then one zero knot
} msyn_curve_lut;

/// The tables one model shares among its muscles.
typedef struct msyn_curve_tables {
    msyn_curve_lut fl, fp, fv; ///< De Groote 2016 f_l, f_p and f_v
} msyn_curve_tables;

/// Build the tables (about 120 KB); 0 or MSYN_ENOMEM.
int msyn_curve_tables_build(msyn_curve_tables *t);
/// Free the tables.
void msyn_curve_tables_free(msyn_curve_tables *t);
/// Cubic Hermite interpolation of one table at x inside [lo, hi] (x = hi
/// reads the zero knot past the end with weight 0).
inline double msyn_lut_eval(const msyn_curve_lut *t, double x)
{
    double u = (x - t->lo) * t->inv_h;
    int i = (int)u;
    double s = u - i, s2 = s * s, r = 1.0 - s;
    return (1.0 + 2.0 * s) * r * r * t->y[i] + s * r * r * t->dy[i] +
           s2 * (3.0 - 2.0 * s) * t->y[i + 1] - s2 * r * t->dy[i + 1];
}

/// De Groote f_l(l) from the table (exact formula outside it).
inline double msyn_lut_fl(const msyn_curve_tables *t, double l)
{
    return l >= t->fl.lo && l <= t->fl.hi ? msyn_lut_eval(&t->fl, l)
                                          : msyn_curve_fl(MSYN_CURVES_DEGROOTE2016, l);
}

/// De Groote f_p(l) from the table (exact formula outside it).
inline double msyn_lut_fp(const msyn_curve_tables *t, double l)
{
    if (l <= 1.0)
        return 0.0;
    return l <= t->fp.hi ? msyn_lut_eval(&t->fp, l) : msyn_curve_fp(MSYN_CURVES_DEGROOTE2016, l);
}

/// De Groote f_v(v) from the table (exact formula outside it).
inline double msyn_lut_fv(const msyn_curve_tables *t, double v)
{
    return v >= t->fv.lo && v <= t->fv.hi ? msyn_lut_eval(&t->fv, v)
                                          : msyn_curve_fv(MSYN_CURVES_DEGROOTE2016, v);
}

MSYN_END_DECLS

#endif
