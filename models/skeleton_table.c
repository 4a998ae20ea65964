#include "skeleton_table.h"
#include "errors.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

// Dumas, Cheze & Verriest 2007, Table 2 (males): segment length (mm) of the
// reference sample, mass (% body mass), CoM along the segment (% length from
// the proximal joint) and radii of gyration (% length) about the segment's
// anterior (x), longitudinal (y) and lateral (z) axes.
//   head & neck 278 mm, 6.7 %, CoM 53.4 % (from C7/T1 up), r 28 21 30
//   torso       477 mm, 33.3 %, CoM 42.0 % (from C7/T1 down), r 27 25 28
//   arm         271 mm, 2.4 %, 45.2 %, r 31 14 32
//   forearm     283 mm, 1.7 %, 41.7 %, r 28 11 27
//   hand         80 mm, 0.6 %, 35.7 %, r 26 16 24
//   pelvis       94 mm, 14.2 %, 28.0 % (down from L5/S1), r 101 106 95
//   thigh       432 mm, 12.3 %, 42.9 %, r 29 15 30
//   leg         433 mm, 4.8 %, 41.0 %, r 28 10 28
//   foot        183 mm, 1.2 %, 38.2 % (along the foot), r 17 37 36
// Our splits (not in the table): torso = abdomen 40 % + thorax 57.6 % + two
// clavicles 1.2 % each of its mass, thorax CoM at 65 % so the torso CoM stays
// at 42 % from C7; head & neck = neck 18 % + head 82 %; foot = foot 83 % + toes
// 17 %. The published percentages sum to 100.2 %; they are normalised to 100 %.
enum { PELVIS, ABDOMEN, THORAX, NECK, HEAD, R_CLAV, R_UARM, R_FARM, R_HAND, L_CLAV, L_UARM,
       L_FARM, L_HAND, R_THIGH, R_SHANK, R_FOOT, R_TOES, L_THIGH, L_SHANK, L_FOOT, L_TOES };

#define NORM (1.0 / 100.2)
const double msyn_skeleton_mass_fraction[MSYN_SKEL_BODIES] = {
    14.2 * NORM, 13.32 * NORM, 19.18 * NORM, 1.2 * NORM, 5.5 * NORM,
    0.4 * NORM, 2.4 * NORM, 1.7 * NORM, 0.6 * NORM,
    0.4 * NORM, 2.4 * NORM, 1.7 * NORM, 0.6 * NORM,
    12.3 * NORM, 4.8 * NORM, 1.0 * NORM, 0.2 * NORM,
    12.3 * NORM, 4.8 * NORM, 1.0 * NORM, 0.2 * NORM};

const char *const msyn_skeleton_flexion_dofs[4] = {"r_shoulder_flexion", "r_elbow_flexion",
                                                   "r_wrist_flexion", NULL};

msyn_skeleton_dims msyn_skeleton_dims_dumas(double stature)
{
    // Dumas lengths (m) plus our ankle height, hip and shoulder placement and toes.
    msyn_skeleton_dims d = {
        .ankle_height = 0.075, .shank = {0.433, 0.433}, .thigh = {0.432, 0.432}, .pelvis = 0.094,
        .hip_half_width = {0.085, 0.085}, .hip_forward = 0.02, .abdomen = 0.45 * 0.477,
        .thorax = 0.55 * 0.477, .neck = 0.08, .head = 0.198, .shoulder_half_width = {0.18, 0.18},
        .shoulder_drop = 0.04, .shoulder_forward = 0.0, .upper_arm = {0.271, 0.271},
        .forearm = {0.283, 0.283}, .hand = {0.080, 0.080}, .foot = {0.183, 0.183},
        .toes = {0.05, 0.05}};
    double s = stature / msyn_skeleton_dims_stature(&d);
    double *p = &d.ankle_height;
    for (size_t i = 0; i < sizeof d / sizeof(double); i++)
        p[i] *= s;
    return d;
}

double msyn_skeleton_dims_stature(const msyn_skeleton_dims *d)
{
    return d->ankle_height + 0.5 * (d->shank[0] + d->shank[1] + d->thigh[0] + d->thigh[1]) +
           d->pelvis + d->abdomen + d->thorax + d->neck + d->head;
}

double msyn_skeleton_foot_pitch(const msyn_skeleton_dims *d, int side)
{
    // Foot: from the ankle forward and down to the metatarsal heads at 2 cm height.
    double H = msyn_skeleton_dims_stature(d), foot = d->foot[side];
    double drop = fmax(d->ankle_height - 0.02 * H / 1.86, 0.2 * foot);
    if (drop > 0.95 * foot)
        drop = 0.95 * foot;
    return acos(drop / foot);
}

static void set_axis(msyn_body_spec *s, int h, const char *name, double x, double y, double z,
                     double lo_deg, double hi_deg)
{
    s->axis[h][0] = x, s->axis[h][1] = y, s->axis[h][2] = z;
    snprintf(s->dof_name[h], MSYN_SK_NAME, "%s", name);
    s->lo[h] = lo_deg * M_PI / 180, s->hi[h] = hi_deg * M_PI / 180;
}

// One row: parent, joint, joint centre, segment vector, CoM fraction along it,
// radii of gyration (Dumas x, y = long, z), capsule radius.
static void row(msyn_body_spec *s, const char *name, int parent, msyn_joint_kind joint,
                const char *jname, const double jc[3], const double seg[3], double com_frac,
                const double rg[3], double radius, double mass)
{
    memset(s, 0, sizeof *s);
    snprintf(s->name, MSYN_SK_NAME, "%s", name);
    snprintf(s->joint_name, MSYN_SK_NAME, "%s", jname);
    s->parent = parent;
    s->joint = joint;
    double len = sqrt(seg[0] * seg[0] + seg[1] * seg[1] + seg[2] * seg[2]);
    for (int k = 0; k < 3; k++)
        s->joint_pos[k] = jc[k], s->seg[k] = seg[k], s->com[k] = jc[k] + com_frac * seg[k];
    s->mass = mass;
    // Dumas axes (x anterior, y longitudinal, z lateral) onto ours: a vertical
    // segment's long axis is our z, its lateral axis our y; a foot's long axis is x.
    double Ix = mass * pow(rg[0] * len, 2), Il = mass * pow(rg[1] * len, 2),
           Iz = mass * pow(rg[2] * len, 2);
    if (fabs(seg[2]) >= fabs(seg[0]) && fabs(seg[2]) >= fabs(seg[1]))
        s->inertia[0] = Ix, s->inertia[1] = Iz, s->inertia[2] = Il;
    else if (fabs(seg[1]) >= fabs(seg[0])) // lateral segment (clavicle): long axis y
        s->inertia[0] = Ix, s->inertia[1] = Il, s->inertia[2] = Iz;
    else // foot: Dumas x is already along the foot; r_y vertical, r_z lateral
        s->inertia[0] = Ix, s->inertia[1] = Iz, s->inertia[2] = Il;
    s->geom = MSYN_GEOM_CAPSULE;
    s->radius = radius;
}

int msyn_skeleton_table(const msyn_skeleton_dims *d, double mass,
                        msyn_body_spec out[MSYN_SKEL_BODIES], char *err, size_t n)
{
    if (!(mass > 0 && mass < 500))
        return msyn_fail(err, n, MSYN_EINVAL, "skeleton: body mass %g kg not in (0, 500)", mass);
    const double *p = &d->ankle_height;
    for (size_t i = 0; i < sizeof *d / sizeof(double); i++)
        if (!(fabs(p[i]) < 3))
            return msyn_fail(err, n, MSYN_EINVAL, "skeleton: dimension %zu = %g m out of range", i,
                             p[i]);
    double H = msyn_skeleton_dims_stature(d);
    if (!(H > 0.5 && H < 2.8))
        return msyn_fail(err, n, MSYN_EINVAL, "skeleton: stature %g m not in (0.5, 2.8)", H);
    const double *f = msyn_skeleton_mass_fraction;
    // Hip height from the mean leg; a shorter leg's foot just stops short of the floor.
    double zh = d->ankle_height + 0.5 * (d->shank[0] + d->shank[1] + d->thigh[0] + d->thigh[1]);
    double zl = zh + d->pelvis;
    double zt = zl + d->abdomen, zc = zt + d->thorax, za = zc + d->neck;
    double zs = zc - d->shoulder_drop;
    double xs = d->shoulder_forward, xh = d->hip_forward;
    static const double r_hn[3] = {.28, .21, .30}, r_to[3] = {.27, .25, .28},
                        r_ar[3] = {.31, .14, .32}, r_fa[3] = {.28, .11, .27},
                        r_ha[3] = {.26, .16, .24}, r_pe[3] = {1.01, 1.06, .95},
                        r_th[3] = {.29, .15, .30}, r_le[3] = {.28, .10, .28},
                        r_fo[3] = {.17, .37, .36}, r_small[3] = {.3, .3, .15};
    double torso = d->abdomen + d->thorax, hn = d->neck + d->head;
    // Radii as fractions of each part's own length that reproduce the Dumas
    // radius (in metres) of the whole torso / head-neck.
    double ra[3], rt[3], rn[3], rhd[3];
    for (int k = 0; k < 3; k++) {
        ra[k] = r_to[k] * torso / d->abdomen, rt[k] = r_to[k] * torso / d->thorax;
        rn[k] = r_hn[k] * hn / (d->neck > 0 ? d->neck : 1) * 0.5;
        rhd[k] = r_hn[k] * hn / d->head;
    }
    msyn_body_spec *o = out;
    {
        double jc[3] = {0, 0, zl}, seg[3] = {0, 0, -d->pelvis};
        row(&o[PELVIS], "pelvis", -1, MSYN_JOINT_FREE, "root", jc, seg, 0.28, r_pe, 0.12,
            f[PELVIS] * mass);
        o[PELVIS].com[0] += 0.028 * d->pelvis;
    }
    {
        double jc[3] = {0, 0, zl}, seg[3] = {0, 0, d->abdomen};
        row(&o[ABDOMEN], "abdomen", PELVIS, MSYN_JOINT_HINGES, "lumbar", jc, seg, 0.5, ra, 0.11,
            f[ABDOMEN] * mass);
        o[ABDOMEN].n_hinges = 2;
        set_axis(&o[ABDOMEN], 0, "flexion", 0, 1, 0, -30, 90);
        set_axis(&o[ABDOMEN], 1, "lateral_bending", 1, 0, 0, -40, 40);
    }
    {
        double jc[3] = {0, 0, zt}, seg[3] = {0, 0, d->thorax};
        row(&o[THORAX], "thorax", ABDOMEN, MSYN_JOINT_HINGES, "thoracic", jc, seg, 0.65, rt, 0.13,
            f[THORAX] * mass);
        o[THORAX].n_hinges = 1;
        set_axis(&o[THORAX], 0, "axial_rotation", 0, 0, 1, -70, 70);
    }
    {
        double jc[3] = {0, 0, zc}, seg[3] = {0, 0, d->neck};
        row(&o[NECK], "neck", THORAX, MSYN_JOINT_HINGES, "cervical", jc, seg, 0.5, rn, 0.05,
            f[NECK] * mass);
        o[NECK].n_hinges = 1;
        set_axis(&o[NECK], 0, "flexion", 0, 1, 0, -60, 70);
    }
    {
        double jc[3] = {0, 0, za}, seg[3] = {0, 0, d->head};
        row(&o[HEAD], "head", NECK, MSYN_JOINT_HINGES, "atlanto", jc, seg, 0.466, rhd, 0.09,
            f[HEAD] * mass);
        o[HEAD].n_hinges = 1;
        set_axis(&o[HEAD], 0, "flexion", 0, 1, 0, -40, 40);
    }
    for (int side = 0; side < 2; side++) {
        double y = side == 0 ? -1 : 1; // right is -y
        double sw = d->shoulder_half_width[side];
        int clav = side ? L_CLAV : R_CLAV, ua = side ? L_UARM : R_UARM;
        const char *pre = side ? "l_" : "r_";
        char name[MSYN_SK_NAME], jn[MSYN_SK_NAME];
        double cj[3] = {xs, y * 0.02 * H / 1.86, zc - 0.02 * H / 1.86};
        double cseg[3] = {0, y * sw - cj[1], zs - cj[2]};
        snprintf(name, sizeof name, "%sclavicle", pre), snprintf(jn, sizeof jn, "%ssternoclavicular", pre);
        row(&o[clav], name, THORAX, MSYN_JOINT_FIXED, jn, cj, cseg, 0.5, r_small, 0.025,
            f[clav] * mass);
        double sj[3] = {xs, y * sw, zs}, useg[3] = {0, 0, -d->upper_arm[side]};
        snprintf(name, sizeof name, "%supper_arm", pre), snprintf(jn, sizeof jn, "%sshoulder", pre);
        row(&o[ua], name, clav, MSYN_JOINT_HINGES, jn, sj, useg, 0.452, r_ar, 0.045,
            f[ua] * mass);
        double ej[3] = {xs, y * sw, zs - d->upper_arm[side]}, fseg[3] = {0, 0, -d->forearm[side]};
        snprintf(name, sizeof name, "%sforearm", pre), snprintf(jn, sizeof jn, "%selbow", pre);
        row(&o[ua + 1], name, ua, MSYN_JOINT_HINGES, jn, ej, fseg, 0.417, r_fa, 0.038,
            f[ua + 1] * mass);
        double wj[3] = {xs, y * sw, ej[2] - d->forearm[side]}, hseg[3] = {0, 0, -d->hand[side]};
        snprintf(name, sizeof name, "%shand", pre), snprintf(jn, sizeof jn, "%swrist", pre);
        row(&o[ua + 2], name, ua + 1, MSYN_JOINT_HINGES, jn, wj, hseg, 0.357, r_ha, 0.03,
            f[ua + 2] * mass);
        if (side == 0) {
            o[ua].n_hinges = 3;
            set_axis(&o[ua], 0, "abduction", -1, 0, 0, -45, 170);
            set_axis(&o[ua], 1, "flexion", 0, -1, 0, -90, 170);
            set_axis(&o[ua], 2, "internal_rotation", 0, 0, 1, -120, 120);
            o[ua + 1].n_hinges = 2;
            set_axis(&o[ua + 1], 0, "flexion", 0, -1, 0, -5, 150);
            set_axis(&o[ua + 1], 1, "pronation", 0, 0, 1, -120, 120);
            o[ua + 2].n_hinges = 2;
            set_axis(&o[ua + 2], 0, "flexion", 0, -1, 0, -80, 80);
            set_axis(&o[ua + 2], 1, "radial_deviation", -1, 0, 0, -40, 30);
        } else {
            o[ua].n_hinges = 2;
            set_axis(&o[ua], 0, "abduction", 1, 0, 0, -45, 170);
            set_axis(&o[ua], 1, "flexion", 0, -1, 0, -90, 170);
            o[ua + 1].n_hinges = 1;
            set_axis(&o[ua + 1], 0, "flexion", 0, -1, 0, -5, 150);
            o[ua + 2].n_hinges = 1;
            set_axis(&o[ua + 2], 0, "flexion", 0, -1, 0, -80, 80);
        }
    }
    for (int side = 0; side < 2; side++) {
        double y = side == 0 ? -1 : 1;
        double hw = d->hip_half_width[side], pitch = msyn_skeleton_foot_pitch(d, side);
        double drop = d->foot[side] * cos(pitch), fx = d->foot[side] * sin(pitch);
        double zk = zh - d->thigh[side], za_ = zk - d->shank[side];
        int th = side ? L_THIGH : R_THIGH;
        const char *pre = side ? "l_" : "r_";
        char name[MSYN_SK_NAME], jn[MSYN_SK_NAME];
        double hj[3] = {xh, y * hw, zh}, tseg[3] = {0, 0, -d->thigh[side]};
        snprintf(name, sizeof name, "%sthigh", pre), snprintf(jn, sizeof jn, "%ship", pre);
        row(&o[th], name, PELVIS, MSYN_JOINT_HINGES, jn, hj, tseg, 0.429, r_th, 0.07,
            f[th] * mass);
        o[th].n_hinges = 3;
        set_axis(&o[th], 0, "flexion", 0, -1, 0, -30, 130);
        set_axis(&o[th], 1, "abduction", y, 0, 0, -35, 60);
        set_axis(&o[th], 2, "internal_rotation", 0, 0, -y, -60, 60);
        double kj[3] = {xh, y * hw, zk}, sseg[3] = {0, 0, -d->shank[side]};
        snprintf(name, sizeof name, "%sshank", pre), snprintf(jn, sizeof jn, "%sknee", pre);
        row(&o[th + 1], name, th, MSYN_JOINT_HINGES, jn, kj, sseg, 0.410, r_le, 0.05,
            f[th + 1] * mass);
        o[th + 1].n_hinges = 1;
        set_axis(&o[th + 1], 0, "flexion", 0, 1, 0, -10, 160);
        double aj[3] = {xh, y * hw, za_}, fseg[3] = {fx, 0, -drop};
        snprintf(name, sizeof name, "%sfoot", pre), snprintf(jn, sizeof jn, "%sankle", pre);
        row(&o[th + 2], name, th + 1, MSYN_JOINT_HINGES, jn, aj, fseg, 0.382, r_fo, 0.035,
            f[th + 2] * mass);
        o[th + 2].n_hinges = 1;
        set_axis(&o[th + 2], 0, "dorsiflexion", 0, -1, 0, -60, 40);
        double tj[3] = {xh + fx, y * hw, aj[2] - drop}, toseg[3] = {d->toes[side], 0, 0};
        snprintf(name, sizeof name, "%stoes", pre), snprintf(jn, sizeof jn, "%smtp", pre);
        row(&o[th + 3], name, th + 2, MSYN_JOINT_FIXED, jn, tj, toseg, 0.5, r_small, 0.02,
            f[th + 3] * mass);
    }
    return 0;
}

msyn_skeleton *msyn_skeleton_create_default(double stature, double mass, dWorldID world,
                                            char *err, size_t n)
{
    msyn_body_spec specs[MSYN_SKEL_BODIES];
    msyn_skeleton_dims d = msyn_skeleton_dims_dumas(stature);
    if (!(stature > 0.5 && stature < 2.8)) {
        msyn_fail(err, n, MSYN_EINVAL, "skeleton: stature %g m not in (0.5, 2.8)", stature);
        return NULL;
    }
    if (msyn_skeleton_table(&d, mass, specs, err, n))
        return NULL;
    msyn_skeleton_def def = msyn_default_skeleton_def();
    def.bodies = specs;
    def.n_bodies = MSYN_SKEL_BODIES;
    def.world = world;
    return msyn_skeleton_create(&def, err, n);
}
