#include "isb_angles.h"
#include "resample.h"
#include "rotation.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *const msyn_landmark_names[MSYN_LM_COUNT] = {"STER", "XIPH", "C7", "T8",   "AC",   "EL",
                                                        "EM",   "RS",   "US", "MCP2", "MCP5", "GH"};

const char *const msyn_isb_dof_names[MSYN_ISB_DOF] = {
    "r_shoulder_abduction", "r_shoulder_flexion", "r_shoulder_internal_rotation", "r_elbow_flexion",
    "r_elbow_pronation",    "r_wrist_flexion",    "r_wrist_radial_deviation"};

static void sub(const double a[3], const double b[3], double o[3])
{
    for (int k = 0; k < 3; k++)
        o[k] = a[k] - b[k];
}

static void mid(const double a[3], const double b[3], double o[3])
{
    for (int k = 0; k < 3; k++)
        o[k] = 0.5 * (a[k] + b[k]);
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static int unit(double a[3])
{
    double n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (!(n > 1e-12) || !isfinite(n))
        return -1;
    for (int k = 0; k < 3; k++)
        a[k] /= n;
    return 0;
}

// ISB axes Y (proximal/up, exact) and X (forward, made perpendicular), Z = X x Y
// (right); stored in the skeleton's axes: columns x = X, y = -Z, z = Y.
static int isb_frame(const double y_isb[3], const double x_isb[3], double R[9])
{
    double Y[3] = {y_isb[0], y_isb[1], y_isb[2]}, X[3] = {x_isb[0], x_isb[1], x_isb[2]}, Z[3];
    if (unit(Y))
        return -1;
    cross(X, Y, Z);
    if (unit(Z))
        return -1;
    cross(Y, Z, X);
    double mz[3] = {-Z[0], -Z[1], -Z[2]};
    msyn_rot_from_columns(X, mz, Y, R);
    return 0;
}

// A limb segment from its proximal point p and two distal landmarks, lateral
// (a) and medial (b) on the right arm: Y from their midpoint to p, X normal to
// the plane (a, b, p), forward: (b - a) x (p - a).
static int limb_frame(const double p[3], const double a[3], const double b[3], double R[9])
{
    double m[3], y[3], ba[3], pa[3], x[3];
    mid(a, b, m);
    sub(p, m, y);
    sub(b, a, ba);
    sub(p, a, pa);
    cross(ba, pa, x);
    return isb_frame(y, x, R);
}

int msyn_isb_frames(const double *lm, int has_gh, double gh_below_ac, double T[9], double U[9],
                    double F[9], double H[9])
{
#define L(i) (lm + 3 * (i))
    // Thorax (Wu 2005 §2.3.2): Y from mid(PX, T8) to mid(IJ, C7); Z normal to
    // the plane (IJ, C7, mid(PX, T8)), right; X forward.
    double up[3], lo[3], y[3], a[3], b[3], z[3], x[3];
    mid(L(MSYN_LM_STER), L(MSYN_LM_C7), up);
    mid(L(MSYN_LM_XIPH), L(MSYN_LM_T8), lo);
    sub(up, lo, y);
    sub(L(MSYN_LM_C7), L(MSYN_LM_STER), a);
    sub(lo, L(MSYN_LM_STER), b);
    cross(a, b, z);
    cross(y, z, x);
    if (isb_frame(y, x, T))
        return -1;
    // Glenohumeral centre: given, or AC moved down the thorax's long axis.
    double gh[3];
    for (int k = 0; k < 3; k++)
        gh[k] = has_gh ? L(MSYN_LM_GH)[k] : L(MSYN_LM_AC)[k] - gh_below_ac * T[3 * k + 2];
    // Humerus (§3.3.4, option 1): Y from mid(EL, EM) to GH, X normal to (EL, EM, GH).
    if (limb_frame(gh, L(MSYN_LM_EL), L(MSYN_LM_EM), U))
        return -1;
    // Forearm (§3.3.5): X normal to (RS, US, mid(EL, EM)); Y from the styloids'
    // midpoint (ISB: from US) to mid(EL, EM).
    double e[3], w[3];
    mid(L(MSYN_LM_EL), L(MSYN_LM_EM), e);
    if (limb_frame(e, L(MSYN_LM_RS), L(MSYN_LM_US), F))
        return -1;
    // Hand: Y from mid(MCP2, MCP5) to mid(RS, US), X normal to (MCP2, MCP5, wrist).
    mid(L(MSYN_LM_RS), L(MSYN_LM_US), w);
    return limb_frame(w, L(MSYN_LM_MCP2), L(MSYN_LM_MCP5), H);
#undef L
}

int msyn_isb_arm_angles(const double *lm, int has_gh, double gh_below_ac, const double *prev,
                        double q[MSYN_ISB_DOF])
{
    double T[9], U[9], F[9], H[9], R[9], a[3];
    if (msyn_isb_frames(lm, has_gh, gh_below_ac, T, U, F, H))
        return -1;
    static const int xyz[3] = {0, 1, 2}, yxz[3] = {1, 0, 2};
    // Shoulder: thorax -> humerus = Rx(-abduction) Ry(-flexion) Rz(internal rotation).
    msyn_rot_tmul(T, U, R);
    msyn_rot_tait_bryan(R, xyz, a);
    q[MSYN_ISB_SH_ABD] = -a[0], q[MSYN_ISB_SH_FLEX] = -a[1], q[MSYN_ISB_SH_ROT] = a[2];
    // Elbow: humerus -> forearm = Ry(-flexion) [Rx(carrying angle), not a DOF] Rz(pronation).
    msyn_rot_tmul(U, F, R);
    msyn_rot_tait_bryan(R, yxz, a);
    q[MSYN_ISB_EL_FLEX] = -a[0], q[MSYN_ISB_EL_PRON] = a[2];
    // Wrist: forearm -> hand = Ry(-flexion) Rx(-radial deviation) [Rz, not a DOF].
    msyn_rot_tmul(F, H, R);
    msyn_rot_tait_bryan(R, yxz, a);
    q[MSYN_ISB_WR_FLEX] = -a[0], q[MSYN_ISB_WR_DEV] = -a[1];
    if (prev)
        for (int d = 0; d < MSYN_ISB_DOF; d++)
            q[d] = msyn_unwrap_near(q[d], prev[d]);
    return 0;
}

int msyn_fill_gaps(double *y, int n, int stride, int max_gap, int *gap_first, int *gap_len)
{
    *gap_first = *gap_len = 0;
    int nv = 0;
    for (int i = 0; i < n; i++)
        nv += !isnan(y[(size_t)i * stride]);
    if (nv == n)
        return 0;
    if (nv < 2) {
        *gap_len = n;
        return -1;
    }
    // The first run that cannot be filled, if any.
    for (int i = 0; i < n;) {
        if (!isnan(y[(size_t)i * stride])) {
            i++;
            continue;
        }
        int j = i;
        while (j < n && isnan(y[(size_t)j * stride]))
            j++;
        if (i == 0 || j == n || j - i > max_gap) {
            *gap_first = i, *gap_len = j - i;
            return -1;
        }
        i = j;
    }
    double *t = malloc(sizeof(double) * (size_t)nv), *v = malloc(sizeof(double) * (size_t)nv);
    double *m2 = malloc(sizeof(double) * (size_t)nv);
    int rc = !t || !v || !m2 ? -2 : 0;
    for (int i = 0, k = 0; !rc && i < n; i++)
        if (!isnan(y[(size_t)i * stride]))
            t[k] = i, v[k++] = y[(size_t)i * stride];
    if (!rc && msyn_spline_init(t, v, nv, m2))
        rc = -2;
    for (int i = 0; !rc && i < n; i++)
        if (isnan(y[(size_t)i * stride]))
            y[(size_t)i * stride] = msyn_spline_eval(t, v, m2, nv, i, NULL);
    free(t), free(v), free(m2);
    if (rc)
        *gap_len = n;
    return rc ? -1 : 0;
}
