// Normalised Hill-muscle curves: active force-length f_l, passive f_p and
// force-velocity f_v, as functions of normalised fibre length l = l_m/l_o and
// normalised velocity v = (dl_m/dt)/(v_max l_o) (v < 0 shortening).
#ifndef MSYN_CURVES_H
#define MSYN_CURVES_H

#include "export.h"

MSYN_BEGIN_DECLS

/// The curve families a muscle can use.
typedef enum msyn_curve_set {
    MSYN_CURVES_DEGROOTE2016 = 0, ///< De Groote et al. 2016 (default; smooth)
    MSYN_CURVES_THELEN2003 = 1    ///< Thelen 2003 (Gaussian f_l, Hill hyperbola f_v)
} msyn_curve_set;

/// Active force-length f_l(l); 1 at l = 1.
double msyn_curve_fl(msyn_curve_set set, double l);
/// Passive force-length f_p(l); 0 for l <= 1, 1 at l = 1.6.
double msyn_curve_fp(msyn_curve_set set, double l);
/// Force-velocity f_v(v); 1 at v = 0, about 0 at v = -1, non-negative.
double msyn_curve_fv(msyn_curve_set set, double v);
/// Derivative df_l/dl.
double msyn_curve_fl_slope(msyn_curve_set set, double l);
/// Derivative df_p/dl (from above at l = 1).
double msyn_curve_fp_slope(msyn_curve_set set, double l);
/// Derivative df_v/dv (one-sided from above at Thelen's kink at v = 0).
double msyn_curve_fv_slope(msyn_curve_set set, double v);
/// Curve set by name ("degroote2016" or "thelen2003"); -1 if unknown.
int msyn_curve_set_from_name(const char *name);
/// Name of a curve set, as accepted by msyn_curve_set_from_name.
const char *msyn_curve_set_name(msyn_curve_set set);

MSYN_END_DECLS

#endif
