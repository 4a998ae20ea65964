// Tabulated curves for the simulation step: the De Groote f_l (three
// Gaussians), f_p (an exponential) and f_v (an asinh) sampled on uniform knots with their exact
// derivatives and evaluated by cubic Hermite interpolation (C1, error below
// 2e-9 over the tabulated range, exact at knots, so f_l(1) = f_v(0) = 1 still
// hold exactly). Outside the range the exact formulas are used.
#ifndef MSYN_CURVE_TABLE_H
#define MSYN_CURVE_TABLE_H

#include "export.h"

MSYN_BEGIN_DECLS

/// One tabulated function on [lo, lo + (n - 1) h].
typedef struct msyn_curve_lut {
    double lo, hi, inv_h;
    int n;
    double *y, *dy; ///< values and derivatives times h at the knots
} msyn_curve_lut;

/// The tables one model shares among its muscles.
typedef struct msyn_curve_tables {
    msyn_curve_lut fl, fp, fv; ///< De Groote 2016 f_l, f_p and f_v
} msyn_curve_tables;

/// Build the tables (about 120 KB); 0 or MSYN_ENOMEM.
int msyn_curve_tables_build(msyn_curve_tables *t);
/// Free the tables.
void msyn_curve_tables_free(msyn_curve_tables *t);
/// De Groote f_l(l) from the table (exact formula outside it).
double msyn_lut_fl(const msyn_curve_tables *t, double l);
/// De Groote f_p(l) from the table (exact formula outside it).
double msyn_lut_fp(const msyn_curve_tables *t, double l);
/// De Groote f_v(v) from the table (exact formula outside it).
double msyn_lut_fv(const msyn_curve_tables *t, double v);

MSYN_END_DECLS

#endif
