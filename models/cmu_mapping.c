#include "cmu_mapping.h"
#include "errors.h"
#include "resample.h"
#include "rotation.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const msyn_bvh_map msyn_cmu_map = {
    .joint = {"Hips", "Spine", "Spine1", "Neck1", "Head", "Head",
              "RightArm", "RightForeArm", "RightHand", "RightHandIndex1", "RThumb",
              "LeftArm", "LeftForeArm", "LeftHand", "LeftHandIndex1",
              "RightUpLeg", "RightLeg", "RightFoot", "RightToeBase", "RightToeBase",
              "LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToeBase", "LeftToeBase"},
    .end = {[MSYN_MAP_HEAD_END] = 1, [MSYN_MAP_R_THUMB_END] = 1, [MSYN_MAP_R_TOE_END] = 1,
            [MSYN_MAP_L_TOE_END] = 1},
    .unit = 0.0254 / 0.45,
    .first_frame = 1};

const char *const msyn_map_point_names[MSYN_MAP_POINTS] = {
    "hips", "spine", "spine_top", "neck", "head", "head_end",
    "r_shoulder", "r_elbow", "r_wrist", "r_hand_tip", "r_thumb_end",
    "l_shoulder", "l_elbow", "l_wrist", "l_hand_tip",
    "r_hip", "r_knee", "r_ankle", "r_toe", "r_toe_end",
    "l_hip", "l_knee", "l_ankle", "l_toe", "l_toe_end"};

// DOF indices of the 21-body table (checked by name in tests/test_cmu_mapping.c).
enum { TX, TY, TZ, YAW, PITCH, ROLL, LUMBAR_FLEX, LUMBAR_LAT, THORAX_AXIAL, NECK_FLEX, HEAD_FLEX,
       RSH_ABD, RSH_FLEX, RSH_ROT, REL_FLEX, REL_PRON, RWR_FLEX, RWR_DEV,
       LSH_ABD, LSH_FLEX, LEL_FLEX, LWR_FLEX,
       RHIP_FLEX, RHIP_ABD, RHIP_ROT, RKNEE, RANKLE, LHIP_FLEX, LHIP_ABD, LHIP_ROT, LKNEE, LANKLE };

int msyn_mocap_init(msyn_mocap *m, const msyn_bvh *bvh, const msyn_bvh_map *map, char *err,
                    size_t n)
{
    m->bvh = bvh;
    m->map = *map;
    if (!(map->unit > 0))
        return msyn_fail(err, n, MSYN_EINVAL, "mapping: unit must be > 0");
    if (map->first_frame < 0 || map->first_frame >= bvh->n_frames)
        return msyn_fail(err, n, MSYN_EINVAL, "mapping: first frame %d but the file has %d frames",
                         map->first_frame, bvh->n_frames);
    if (bvh->n_joints > 64)
        return msyn_fail(err, n, MSYN_EINVAL, "mapping: more than 64 BVH joints");
    for (int i = 0; i < MSYN_MAP_POINTS; i++) {
        m->index[i] = msyn_bvh_find(bvh, map->joint[i]);
        if (m->index[i] < 0)
            return msyn_fail(err, n, MSYN_EINVAL, "mapping: BVH joint '%s' (for %s) not found",
                             map->joint[i], msyn_map_point_names[i]);
        if (map->end[i] && !bvh->joint[m->index[i]].has_end)
            return msyn_fail(err, n, MSYN_EINVAL, "mapping: BVH joint '%s' has no End Site (for %s)",
                             map->joint[i], msyn_map_point_names[i]);
    }
    msyn_mocap_fit_dims(m, &m->dims);
    m->foot_pitch[0] = msyn_skeleton_foot_pitch(&m->dims, 0);
    m->foot_pitch[1] = msyn_skeleton_foot_pitch(&m->dims, 1);
    return 0;
}

// BVH (x, y, z) -> ours (z, x, y), scaled.
static void to_ours(const double *b, double unit, double *o)
{
    o[0] = b[2] * unit, o[1] = b[0] * unit, o[2] = b[1] * unit;
}

static void fk(const msyn_mocap *m, int f, double *pts, double *hand_rot)
{
    int nj = m->bvh->n_joints;
    double buf[64 * 15];
    double *pos = buf, *end = buf + 3 * nj, *rot = buf + 6 * nj;
    msyn_bvh_fk(m->bvh, f, pos, rot, end);
    for (int i = 0; i < MSYN_MAP_POINTS; i++)
        to_ours((m->map.end[i] ? end : pos) + 3 * m->index[i], m->map.unit, pts + 3 * i);
    if (hand_rot) {
        // P R P^T with P the axis permutation of to_ours.
        const double *r = rot + 9 * m->index[MSYN_MAP_R_WRIST];
        static const int p[3] = {2, 0, 1};
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                hand_rot[3 * i + j] = r[3 * p[i] + p[j]];
    }
}

// The BVH root's global rotation in our axes (rest: Y up, Z forward = ours z, x).
static void root_frame(const msyn_mocap *m, int f, double Rp[9])
{
    double Rb[9];
    msyn_bvh_local_rotation(m->bvh, f, m->index[MSYN_MAP_HIPS], Rb);
    // The root may have ancestors only if the mapping's hips is not the BVH root.
    for (int j = m->bvh->joint[m->index[MSYN_MAP_HIPS]].parent; j >= 0; j = m->bvh->joint[j].parent) {
        double L[9], t[9];
        msyn_bvh_local_rotation(m->bvh, f, j, L);
        msyn_rot_mul(L, Rb, t);
        memcpy(Rb, t, sizeof t);
    }
    static const int p[3] = {2, 0, 1};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            Rp[3 * i + j] = Rb[3 * p[i] + p[j]];
}

void msyn_mocap_points(const msyn_mocap *m, int f, double *pts)
{
    fk(m, f, pts, NULL);
}

static void sub(const double *pts, int a, int b, double v[3])
{
    for (int k = 0; k < 3; k++)
        v[k] = pts[3 * b + k] - pts[3 * a + k];
}
static double dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static double norm(const double a[3])
{
    return sqrt(dot(a, a));
}
static void unit(double a[3])
{
    double l = norm(a);
    if (l > 0)
        a[0] /= l, a[1] /= l, a[2] /= l;
}
static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}
// a minus its component along unit u, normalised.
static void perp(const double a[3], const double u[3], double o[3])
{
    double d = dot(a, u);
    for (int k = 0; k < 3; k++)
        o[k] = a[k] - d * u[k];
    unit(o);
}

// Thorax frame of the reference CSV: up = spine_top - spine, right = R - L
// shoulder orthogonalised, forward = up x right; columns (fwd, left, up).
static void thorax_frame(const double *pts, double T[9])
{
    double up[3], right[3], fwd[3], left[3];
    sub(pts, MSYN_MAP_SPINE, MSYN_MAP_SPINE_TOP, up), unit(up);
    double lr[3];
    sub(pts, MSYN_MAP_L_SHOULDER, MSYN_MAP_R_SHOULDER, lr);
    perp(lr, up, right);
    cross(up, right, fwd);
    for (int k = 0; k < 3; k++)
        left[k] = -right[k];
    msyn_rot_from_columns(fwd, left, up, T);
}

// Segment frame with long axis along -z = dir and hinge axis y along axis
// (orthogonalised): columns (y x z, y, z).
static void seg_frame(const double dir[3], const double axis[3], double R[9])
{
    double z[3] = {-dir[0], -dir[1], -dir[2]}, y[3], x[3];
    unit(z);
    perp(axis, z, y);
    cross(y, z, x);
    msyn_rot_from_columns(x, y, z, R);
}

// Hinge axis of a limb's middle joint: along a x b (rotation a -> b), with a
// small pull toward fallback so it stays defined when the limb is straight.
static void hinge_axis(const double a[3], const double b[3], const double fallback[3],
                       double out[3])
{
    double an[3] = {a[0], a[1], a[2]}, bn[3] = {b[0], b[1], b[2]}, fb[3];
    unit(an), unit(bn);
    cross(an, bn, out);
    perp(fallback, an, fb);
    double s = norm(out);
    // Blend only below ~6 degrees of flexion, where the plane is ill-defined.
    double w = s < 0.1 ? (0.1 - s) * 10 : 0;
    for (int k = 0; k < 3; k++)
        out[k] = out[k] + w * 0.1 * fb[k];
    perp(out, an, out);
}

static double angle_between(const double a[3], const double b[3])
{
    double c[3];
    cross(a, b, c);
    return atan2(norm(c), dot(a, b));
}

void msyn_mocap_fit_dims(const msyn_mocap *m, msyn_skeleton_dims *d)
{
    const msyn_bvh *b = m->bvh;
    int f0 = m->map.first_frame, nf = b->n_frames - f0;
    double pts[3 * MSYN_MAP_POINTS];
    double acc[36] = {0}, side_acc[2][2] = {{0, 0}, {0, 0}};
    for (int f = f0; f < b->n_frames; f++) {
        fk(m, f, pts, NULL);
        double v[3], T[9], w[3];
        // Right side in acc[i], left in acc[i + 12].
#define LEN(i, a, c) (sub(pts, a, c, v), acc[i] += norm(v))
        LEN(0, MSYN_MAP_R_KNEE, MSYN_MAP_R_ANKLE), LEN(12, MSYN_MAP_L_KNEE, MSYN_MAP_L_ANKLE);
        LEN(1, MSYN_MAP_R_HIP, MSYN_MAP_R_KNEE), LEN(13, MSYN_MAP_L_HIP, MSYN_MAP_L_KNEE);
        LEN(2, MSYN_MAP_HIPS, MSYN_MAP_SPINE);
        LEN(3, MSYN_MAP_SPINE, MSYN_MAP_NECK);
        LEN(4, MSYN_MAP_NECK, MSYN_MAP_HEAD);
        LEN(5, MSYN_MAP_HEAD, MSYN_MAP_HEAD_END);
        LEN(6, MSYN_MAP_R_SHOULDER, MSYN_MAP_R_ELBOW), LEN(18, MSYN_MAP_L_SHOULDER, MSYN_MAP_L_ELBOW);
        LEN(7, MSYN_MAP_R_ELBOW, MSYN_MAP_R_WRIST), LEN(19, MSYN_MAP_L_ELBOW, MSYN_MAP_L_WRIST);
        LEN(8, MSYN_MAP_R_WRIST, MSYN_MAP_R_HAND_TIP), LEN(20, MSYN_MAP_L_WRIST, MSYN_MAP_L_HAND_TIP);
        LEN(9, MSYN_MAP_R_ANKLE, MSYN_MAP_R_TOE), LEN(21, MSYN_MAP_L_ANKLE, MSYN_MAP_L_TOE);
        LEN(10, MSYN_MAP_R_TOE, MSYN_MAP_R_TOE_END), LEN(22, MSYN_MAP_L_TOE, MSYN_MAP_L_TOE_END);
#undef LEN
        // Shoulder centres relative to our C7 (on the thorax axis) in the thorax frame.
        thorax_frame(pts, T);
        for (int s = 0; s < 2; s++) {
            sub(pts, MSYN_MAP_HIPS, s ? MSYN_MAP_L_SHOULDER : MSYN_MAP_R_SHOULDER, v);
            msyn_rot_tapply(T, v, w); // in thorax axes, from the root point
            acc[24] += w[0], side_acc[0][s] += fabs(w[1]), acc[25] += w[2];
        }
        // Pelvis: hip centres are fixed offsets in the root frame; average both sides.
        double P[9];
        root_frame(m, f, P);
        for (int s = 0; s < 2; s++) {
            sub(pts, MSYN_MAP_HIPS, s ? MSYN_MAP_L_HIP : MSYN_MAP_R_HIP, v);
            msyn_rot_tapply(P, v, w);
            acc[26] += w[0], side_acc[1][s] += fabs(w[1]), acc[27] += -w[2];
        }
        acc[28] += pts[3 * MSYN_MAP_R_ANKLE + 2] - pts[3 * MSYN_MAP_R_TOE + 2];
    }
    double inv = 1.0 / nf;
    for (int s = 0; s < 2; s++) {
        d->shank[s] = acc[0 + 12 * s] * inv, d->thigh[s] = acc[1 + 12 * s] * inv;
        d->upper_arm[s] = acc[6 + 12 * s] * inv, d->forearm[s] = acc[7 + 12 * s] * inv;
        d->hand[s] = acc[8 + 12 * s] * inv, d->foot[s] = acc[9 + 12 * s] * inv;
        d->toes[s] = acc[10 + 12 * s] * inv;
        d->shoulder_half_width[s] = side_acc[0][s] * inv;
        d->hip_half_width[s] = side_acc[1][s] * inv;
    }
    d->abdomen = acc[2] * inv, d->thorax = acc[3] * inv;
    d->neck = acc[4] * inv, d->head = acc[5] * inv;
    double top = d->abdomen + d->thorax;
    d->shoulder_forward = 0.5 * acc[24] * inv;
    d->shoulder_drop = top - 0.5 * acc[25] * inv;
    d->hip_forward = 0.5 * acc[26] * inv;
    d->pelvis = 0.5 * acc[27] * inv;
    d->ankle_height = fmax(acc[28] * inv + 0.02, 0.05);
}

void msyn_mocap_frame_dofs(const msyn_mocap *m, int f, const double *prev, double q[MSYN_SKEL_DOF])
{
    double pts[3 * MSYN_MAP_POINTS];
    fk(m, f, pts, NULL);
    memset(q, 0, sizeof(double) * MSYN_SKEL_DOF);
    // Root: the BVH root frame (rest: Y up, Z forward = ours z up, x forward).
    double Rp[9];
    root_frame(m, f, Rp);
    static const int zyx[3] = {2, 1, 0}, yxz[3] = {1, 0, 2}, xyz[3] = {0, 1, 2};
    double a[3];
    for (int k = 0; k < 3; k++)
        q[TX + k] = pts[3 * MSYN_MAP_HIPS + k];
    msyn_rot_tait_bryan(Rp, zyx, a);
    q[YAW] = a[0], q[PITCH] = a[1], q[ROLL] = a[2];

    // Trunk: thorax frame relative to the pelvis = Ry(flex) Rx(lat) Rz(axial).
    double T[9], R[9];
    thorax_frame(pts, T);
    msyn_rot_tmul(Rp, T, R);
    msyn_rot_tait_bryan(R, yxz, a);
    q[LUMBAR_FLEX] = a[0], q[LUMBAR_LAT] = a[1], q[THORAX_AXIAL] = a[2];

    // Neck and head: sagittal angles in the thorax frame.
    double v[3], w[3];
    sub(pts, MSYN_MAP_NECK, MSYN_MAP_HEAD, v), msyn_rot_tapply(T, v, w);
    q[NECK_FLEX] = atan2(w[0], w[2]);
    sub(pts, MSYN_MAP_HEAD, MSYN_MAP_HEAD_END, v), msyn_rot_tapply(T, v, w);
    q[HEAD_FLEX] = atan2(w[0], w[2]) - q[NECK_FLEX];

    // Right arm.
    double u[3], fa[3], h[3], rad[3], n[3], U[9], F[9], Hd[9];
    sub(pts, MSYN_MAP_R_SHOULDER, MSYN_MAP_R_ELBOW, u);
    sub(pts, MSYN_MAP_R_ELBOW, MSYN_MAP_R_WRIST, fa);
    sub(pts, MSYN_MAP_R_WRIST, MSYN_MAP_R_HAND_TIP, h);
    sub(pts, MSYN_MAP_R_WRIST, MSYN_MAP_R_THUMB_END, rad);
    {
        // Elbow flexion axis is -y of the upper arm: y = -(u x f).
        // Fallback: the thumb (radial) direction, the flexion axis at zero pronation.
        hinge_axis(u, fa, rad, n);
        double my[3] = {-n[0], -n[1], -n[2]};
        seg_frame(u, my, U);
    }
    msyn_rot_tmul(T, U, R);
    // Rx(-abd) Ry(-flex) Rz(rot): flexion = asin(u . forward) stays in [-90, 90] and
    // continuous; abduction and rotation flip together where the arm points
    // straight forward or back (gimbal lock of this chain), leaving the
    // orientation continuous.
    msyn_rot_tait_bryan(R, xyz, a);
    q[RSH_ABD] = -a[0], q[RSH_FLEX] = -a[1], q[RSH_ROT] = a[2];
    q[REL_FLEX] = angle_between(u, fa);
    {
        // Forearm frame: long axis along fa, y = -(radial axis) (thumb lateral = -y at rest).
        double my[3] = {-rad[0], -rad[1], -rad[2]};
        seg_frame(fa, my, F);
        double Ry[9], Fp[9], yl[3], yF[3] = {F[1], F[4], F[7]};
        msyn_rot_coord(1, -q[REL_FLEX], Ry);
        msyn_rot_mul(U, Ry, Fp);
        msyn_rot_tapply(Fp, yF, yl);
        q[REL_PRON] = atan2(-yl[0], yl[1]);
        double myh[3] = {-rad[0], -rad[1], -rad[2]};
        seg_frame(h, myh, Hd);
    }
    msyn_rot_tmul(F, Hd, R);
    msyn_rot_tait_bryan(R, yxz, a); // Ry(-flex) Rx(-dev)
    q[RWR_FLEX] = -a[0], q[RWR_DEV] = -a[1];

    // Left arm: 2-DOF shoulder (direction only), elbow and wrist flexion.
    {
        double ul[3], fl[3], hl[3], x[3];
        sub(pts, MSYN_MAP_L_SHOULDER, MSYN_MAP_L_ELBOW, ul);
        sub(pts, MSYN_MAP_L_ELBOW, MSYN_MAP_L_WRIST, fl);
        sub(pts, MSYN_MAP_L_WRIST, MSYN_MAP_L_HAND_TIP, hl);
        msyn_rot_tapply(T, ul, x), unit(x);
        q[LSH_FLEX] = asin(fmax(-1, fmin(1, x[0])));
        q[LSH_ABD] = atan2(x[1], -x[2]);
        // Without humeral rotation the elbow's plane is fixed by the two shoulder
        // angles: elbow flexion is the forearm's angle projected on that plane
        // (closest wrist), wrist flexion likewise in the forearm's frame.
        double A[9], B[9], Ry1[9], Rx1[9], Ry2[9], FL[9], hlc[3], flc[3];
        msyn_rot_coord(0, q[LSH_ABD], Rx1), msyn_rot_coord(1, -q[LSH_FLEX], Ry1);
        msyn_rot_mul(T, Rx1, A), msyn_rot_mul(A, Ry1, B);
        msyn_rot_tapply(B, fl, flc);
        q[LEL_FLEX] = atan2(flc[0], -flc[2]);
        msyn_rot_coord(1, -q[LEL_FLEX], Ry2);
        msyn_rot_mul(B, Ry2, FL);
        msyn_rot_tapply(FL, hl, hlc);
        q[LWR_FLEX] = atan2(hlc[0], -hlc[2]);
    }

    // Legs: thigh frame from thigh and shank (knee axis +y = t x s), hip =
    // Ry(-flex) Rx(side abd) Rz(-side rot); knee included angle; ankle sagittal.
    for (int s = 0; s < 2; s++) {
        double side = s ? 1 : -1; // +y is left
        int hip = s ? MSYN_MAP_L_HIP : MSYN_MAP_R_HIP;
        int o = s ? LHIP_FLEX : RHIP_FLEX;
        double t[3], sh[3], ft[3], nk[3], Th[9], Sh[9], fb[3];
        sub(pts, hip, hip + 1, t), sub(pts, hip + 1, hip + 2, sh), sub(pts, hip + 2, hip + 3, ft);
        cross(ft, t, fb);
        hinge_axis(t, sh, fb, nk);
        seg_frame(t, nk, Th);
        msyn_rot_tmul(Rp, Th, R);
        msyn_rot_tait_bryan(R, yxz, a);
        q[o] = -a[0], q[o + 1] = side * a[1], q[o + 2] = -side * a[2];
        q[o + 3] = angle_between(t, sh);
        double Ryk[9], fl[3];
        msyn_rot_coord(1, q[o + 3], Ryk);
        msyn_rot_mul(Th, Ryk, Sh);
        msyn_rot_tapply(Sh, ft, fl);
        // Relative to the table's rest foot direction (pitched down by foot_pitch).
        q[o + 4] = atan2(fl[0], -fl[2]) - m->foot_pitch[s];
    }
    if (prev)
        for (int d = YAW; d < MSYN_SKEL_DOF; d++)
            q[d] = msyn_unwrap_near(q[d], prev[d]);
}

void msyn_mocap_dofs(const msyn_mocap *m, int f0, int f1, double *q)
{
    for (int f = f0; f < f1; f++)
        msyn_mocap_frame_dofs(m, f, f > f0 ? q + (size_t)(f - f0 - 1) * MSYN_SKEL_DOF : NULL,
                              q + (size_t)(f - f0) * MSYN_SKEL_DOF);
}

void msyn_mocap_reference_flexion(const msyn_mocap *m, int f, double out[3])
{
    double pts[3 * MSYN_MAP_POINTS], H[9], T[9], u[3], fa[3], w[3];
    fk(m, f, pts, H);
    thorax_frame(pts, T);
    sub(pts, MSYN_MAP_R_SHOULDER, MSYN_MAP_R_ELBOW, u);
    sub(pts, MSYN_MAP_R_ELBOW, MSYN_MAP_R_WRIST, fa);
    msyn_rot_tapply(T, u, w);
    out[0] = atan2(w[0], -w[2]);
    out[1] = angle_between(u, fa);
    // Hand frame of the CMU RightHand joint: forearm axis = its offset direction,
    // radial = thumb End Site direction (orthogonalised), palm = radial x axis.
    const msyn_bvh_joint *jh = &m->bvh->joint[m->index[MSYN_MAP_R_WRIST]];
    const msyn_bvh_joint *jt = &m->bvh->joint[m->index[MSYN_MAP_R_THUMB_END]];
    double a0[3], r0[3], ax[3], r[3], p[3], h[3];
    to_ours(jh->offset, 1, a0), unit(a0);
    to_ours(jt->end_offset, 1, r0), unit(r0);
    msyn_rot_apply(H, a0, ax), msyn_rot_apply(H, r0, r);
    perp(r, ax, r);
    cross(r, ax, p);
    sub(pts, MSYN_MAP_R_WRIST, MSYN_MAP_R_HAND_TIP, h);
    double d = dot(h, r);
    for (int k = 0; k < 3; k++)
        h[k] -= d * r[k];
    out[2] = atan2(dot(h, p), dot(h, ax));
}

void msyn_trajectory_free(msyn_trajectory *t)
{
    free(t->q);
    free(t->qd);
    memset(t, 0, sizeof *t);
}

int msyn_mocap_trajectory(const msyn_mocap *m, double from_s, double to_s, double rate_hz,
                          msyn_trajectory *out, char *err, size_t n)
{
    memset(out, 0, sizeof *out);
    const msyn_bvh *b = m->bvh;
    int f0 = m->map.first_frame, nf = b->n_frames - f0;
    double ft = b->frame_time, end = (nf - 1) * ft;
    if (to_s < 0)
        to_s = end;
    if (!(rate_hz > 0 && rate_hz <= 1e5))
        return msyn_fail(err, n, MSYN_EINVAL, "rate %g Hz not in (0, 1e5]", rate_hz);
    if (!(from_s >= 0 && to_s <= end + 1e-9 && to_s > from_s))
        return msyn_fail(err, n, MSYN_EINVAL,
                         "time window [%g, %g] s not inside the motion [0, %g] s", from_s, to_s, end);
    if (nf < 2)
        return msyn_fail(err, n, MSYN_EINVAL, "need at least 2 motion frames");
    double dt = 1.0 / rate_hz;
    int ns = (int)floor((to_s - from_s) / dt + 1e-9) + 1;
    double *all = malloc(sizeof(double) * (size_t)nf * MSYN_SKEL_DOF);
    double *tin = malloc(sizeof(double) * (size_t)nf), *col = malloc(sizeof(double) * (size_t)nf);
    double *tout = malloc(sizeof(double) * (size_t)ns), *yo = malloc(sizeof(double) * (size_t)ns);
    double *dyo = malloc(sizeof(double) * (size_t)ns);
    out->q = malloc(sizeof(double) * (size_t)ns * MSYN_SKEL_DOF);
    out->qd = malloc(sizeof(double) * (size_t)ns * MSYN_SKEL_DOF);
    int rc = 0;
    if (!all || !tin || !col || !tout || !yo || !dyo || !out->q || !out->qd) {
        rc = msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
        goto done;
    }
    msyn_mocap_dofs(m, f0, b->n_frames, all);
    for (int i = 0; i < nf; i++)
        tin[i] = i * ft;
    for (int i = 0; i < ns; i++)
        tout[i] = from_s + i * dt;
    for (int d = 0; d < MSYN_SKEL_DOF && !rc; d++) {
        for (int i = 0; i < nf; i++)
            col[i] = all[(size_t)i * MSYN_SKEL_DOF + d];
        // A spline across a gimbal flip (shoulder abduction/rotation jumping by
        // ~180 deg in one frame) would ring for several frames: fit each
        // continuous piece on its own and hold its end value up to the flip.
        int a = 0, o = 0;
        while (!rc && a < nf) {
            int b = a + 1;
            while (b < nf && fabs(col[b] - col[b - 1]) < M_PI / 2)
                b++;
            int o_end = o;
            double t_next = b < nf ? tin[b] : INFINITY;
            while (o_end < ns && tout[o_end] < t_next)
                o_end++;
            if (o_end > o) {
                if (b - a >= 2) {
                    rc = msyn_resample_cubic(tin + a, col + a, b - a, tout + o, o_end - o, yo + o,
                                             dyo + o);
                } else {
                    for (int i = o; i < o_end; i++)
                        yo[i] = col[a], dyo[i] = 0;
                }
            }
            o = o_end, a = b;
        }
        for (int i = 0; i < ns && !rc; i++) {
            out->q[(size_t)i * MSYN_SKEL_DOF + d] = yo[i];
            out->qd[(size_t)i * MSYN_SKEL_DOF + d] = dyo[i];
        }
    }
    if (rc)
        rc = msyn_fail(err, n, rc, "resampling failed");
    out->n = ns, out->n_dof = MSYN_SKEL_DOF, out->dt = dt, out->t0 = from_s;
done:
    free(all), free(tin), free(col), free(tout), free(yo), free(dyo);
    if (rc)
        msyn_trajectory_free(out);
    return rc;
}
