// Constants checked against the original publications:
//  De Groote F, Kinney AL, Rao AV, Fregly BJ (2016) Evaluation of direct
//  collocation optimal control problem formulations for solving the muscle
//  redundancy problem. Ann Biomed Eng 44:2922-2936, Table 1 / appendix.
//  (Rounded copies quote b11 = 0.814 and b21 = 1.06; the paper prints 0.815 and
//  1.055, which are used here.) The published fits give f_l(1) = 0.99933 and
//  f_v(0) = 1.00232; both are divided out so that F0 is the force at optimal
//  length and zero velocity exactly, as eq. 9 assumes.
//  Thelen DG (2003) Adjustment of muscle mechanics model parameters to
//  simulate dynamic contractions in older adults. J Biomech Eng 125:70-77:
//  gamma = 0.45, k_PE = 5, eps0 = 0.6, A_f = 0.25, F_len = 1.8 (young adults).
#include "curves.h"

#include <math.h>
#include <string.h>

static const double dg_b[3][4] = {
    {0.815, 1.055, 0.162, 0.063},
    {0.433, 0.717, -0.030, 0.200},
    {0.1, 1.0, 0.35355339059327373, 0.0}, // b33 = 0.5 sqrt(0.5)
};
static const double dg_d1 = -0.318, dg_d2 = -8.149, dg_d3 = -0.374, dg_d4 = 0.886;
// Raw published curves at the reference point (tested against the formulas).
static const double dg_fl_at_1 = 0.9993334763221878;
static const double dg_fv_at_0 = 1.002320622548512;

static const double th_gamma = 0.45, th_kpe = 5.0, th_eps0 = 0.6;
static const double th_af = 0.25, th_flen = 1.8;

static double dg_fl_raw(double l)
{
    double f = 0.0;
    for (int i = 0; i < 3; i++) {
        double z = (l - dg_b[i][1]) / (dg_b[i][2] + dg_b[i][3] * l);
        f += dg_b[i][0] * exp(-0.5 * z * z);
    }
    return f;
}

static double dg_fv_raw(double v)
{
    // d1 ln(x + sqrt(x^2 + 1)) + d4 with x = d2 v + d3, i.e. d1 asinh(x) + d4
    return dg_d1 * asinh(dg_d2 * v + dg_d3) + dg_d4;
}

double msyn_curve_fl(msyn_curve_set set, double l)
{
    if (set == MSYN_CURVES_THELEN2003) {
        double d = l - 1.0;
        return exp(-d * d / th_gamma);
    }
    return dg_fl_raw(l) / dg_fl_at_1;
}

double msyn_curve_fp(msyn_curve_set set, double l)
{
    if (l <= 1.0)
        return 0.0;
    if (set == MSYN_CURVES_THELEN2003) // expm1(5) = e^5 - 1
        return expm1(th_kpe * (l - 1.0) / th_eps0) / 147.4131591025766;
    return expm1(4.0 * (l - 1.0) / 0.6) / 53.598150033144236; // expm1(4)
}

double msyn_curve_fv(msyn_curve_set set, double v)
{
    if (set == MSYN_CURVES_THELEN2003) {
        if (v <= -1.0)
            return 0.0;
        if (v <= 0.0) // concentric: Hill hyperbola, inverse of Thelen's eq. 6
            return (1.0 + v) / (1.0 - v / th_af);
        // eccentric: inverse of Thelen's eq. 7 (slope at 0 is 2 + 2/A_f)
        double k = (2.0 + 2.0 / th_af) / (th_flen - 1.0);
        return (1.0 + v * k * th_flen) / (1.0 + v * k);
    }
    double f = dg_fv_raw(v) / dg_fv_at_0;
    return f > 0.0 ? f : 0.0;
}

double msyn_curve_fl_slope(msyn_curve_set set, double l)
{
    if (set == MSYN_CURVES_THELEN2003)
        return -2.0 * (l - 1.0) / th_gamma * msyn_curve_fl(set, l);
    double d = 0.0;
    for (int i = 0; i < 3; i++) {
        double s = dg_b[i][2] + dg_b[i][3] * l, z = (l - dg_b[i][1]) / s;
        double dz = (dg_b[i][2] + dg_b[i][3] * dg_b[i][1]) / (s * s);
        d -= dg_b[i][0] * exp(-0.5 * z * z) * z * dz;
    }
    return d / dg_fl_at_1;
}

double msyn_curve_fp_slope(msyn_curve_set set, double l)
{
    if (l < 1.0)
        return 0.0;
    if (set == MSYN_CURVES_THELEN2003)
        return th_kpe / th_eps0 * exp(th_kpe * (l - 1.0) / th_eps0) / 147.4131591025766;
    return 4.0 / 0.6 * exp(4.0 * (l - 1.0) / 0.6) / 53.598150033144236;
}

double msyn_curve_fv_slope(msyn_curve_set set, double v)
{
    if (set == MSYN_CURVES_THELEN2003) {
        if (v <= -1.0)
            return 0.0;
        if (v < 0.0) {
            double den = 1.0 - v / th_af;
            return (den + (1.0 + v) / th_af) / (den * den);
        }
        double k = (2.0 + 2.0 / th_af) / (th_flen - 1.0), den = 1.0 + v * k;
        return k * (th_flen - 1.0) / (den * den);
    }
    if (msyn_curve_fv(set, v) <= 0.0)
        return 0.0;
    double x = dg_d2 * v + dg_d3;
    return dg_d1 * dg_d2 / sqrt(x * x + 1.0) / dg_fv_at_0;
}

int msyn_curve_set_from_name(const char *name)
{
    if (name && strcmp(name, "degroote2016") == 0)
        return MSYN_CURVES_DEGROOTE2016;
    if (name && strcmp(name, "thelen2003") == 0)
        return MSYN_CURVES_THELEN2003;
    return -1;
}

const char *msyn_curve_set_name(msyn_curve_set set)
{
    return set == MSYN_CURVES_THELEN2003 ? "thelen2003" : "degroote2016";
}
