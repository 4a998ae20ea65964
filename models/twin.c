#include "twin.h"
#include "arm_muscles.h"
#include "atomic_write.h"
#include "cmu_mapping.h"
#include "csv_table.h"
#include "data_path.h"
#include "emg.h"
#include "json_file.h"
#include "kinematic_drive.h"
#include "resample.h"
#include "simulation.h"

#include <json.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *const msyn_twin_muscles[MSYN_TWIN_MUSCLES] = {
    "DeltP", "DeltA", "DeltM", "PecC", "PecS", "Bic", "TrpLg", "TrpLt", "WrstE", "WrstF"};
const char *const msyn_twin_model_channels[6] = {"DeltA", "DeltP", "Bic", "TrpLg", "WrstF", "WrstE"};

// Nominal W* (rows as msyn_twin_muscles; columns wind-up, cocking, acceleration,
// release, follow-through): who is active in each phase of an overhead throw.
static const double w_nominal[MSYN_TWIN_MUSCLES][MSYN_TWIN_SYNERGIES] = {
    {1.00, 0.50, 0.05, 0.05, 0.80}, // DeltP: arm back, then braking
    {0.10, 0.20, 1.00, 0.60, 0.10}, // DeltA: arm forward
    {0.30, 1.00, 0.30, 0.20, 0.30}, // DeltM
    {0.05, 0.10, 0.90, 0.50, 0.10}, // PecC
    {0.05, 0.10, 0.80, 0.40, 0.05}, // PecS
    {0.60, 0.80, 0.10, 0.05, 0.50}, // Bic: elbow cocked, then braking
    {0.20, 0.10, 0.90, 0.60, 0.10}, // TrpLg: elbow extension
    {0.10, 0.10, 0.80, 1.00, 0.10}, // TrpLt
    {0.50, 0.60, 0.10, 0.10, 0.30}, // WrstE: wrist cocked
    {0.05, 0.10, 0.30, 0.40, 0.20}, // WrstF: wrist snap
};
// C*(tau): a Gaussian bump per phase (centre, width in tau) and its height.
static const double phase_c[5] = {0.20, 0.38, 0.56, 0.68, 0.82};
static const double phase_w[5] = {0.07, 0.07, 0.05, 0.04, 0.07};
static const double phase_a[5] = {0.35, 0.45, 0.80, 0.60, 0.25};
// Ranges of motion of the flexion DOF (deg), for the moment-arm variation.
static const double rom_deg[3] = {270.0, 155.0, 160.0};
static const double preroll = 2.0; // s of settling before the recorded throw
// The right arm's other DOF, held in a throwing posture (deg).
static const char *const held_dofs[4] = {"r_shoulder_abduction", "r_shoulder_internal_rotation",
                                         "r_elbow_pronation", "r_wrist_radial_deviation"};
static const double held_deg[4] = {20.0, 0.0, 0.0, 0.0};

msyn_twin_def msyn_default_twin_def(void)
{
    return (msyn_twin_def){.seed = 1, .n_throws = 22, .duration = 1.5, .emg_rate = 1000.0,
                           .target_rate = 100.0, .noise_deg = 0.5,
                           .bvh_path = NULL, .bvh_start = 2.3};
}

// splitmix64: tiny, seedable, the same numbers on every machine.
typedef struct rng {
    uint64_t s;
} rng;

static uint64_t next(rng *r)
{
    uint64_t z = (r->s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static double uniform(rng *r, double a, double b)
{
    return a + (b - a) * (double)(next(r) >> 11) * 0x1.0p-53;
}

static double gauss(rng *r)
{
    double u = uniform(r, 1e-300, 1.0), v = uniform(r, 0.0, 1.0);
    return sqrt(-2.0 * log(u)) * cos(2.0 * M_PI * v);
}

double msyn_twin_coeff(const msyn_twin *tw, int j, double tau)
{
    double z = (tau - tw->phase_centre[j]) / tw->phase_width[j];
    return tw->phase_amp[j] * exp(-0.5 * z * z);
}

// Excitations of the six model muscles at normalised time tau (amplitude a).
static void model_excitation(const msyn_twin *tw, double tau, double a, double *u)
{
    for (int i = 0; i < 6; i++) {
        int row = 0;
        while (strcmp(msyn_twin_muscles[row], msyn_twin_model_channels[i]) != 0)
            row++;
        double s = 0.0;
        for (int j = 0; j < MSYN_TWIN_SYNERGIES; j++)
            s += tw->W[row * MSYN_TWIN_SYNERGIES + j] * a * msyn_twin_coeff(tw, j, tau);
        u[i] = s < 0.0 ? 0.0 : s > 1.0 ? 1.0 : s;
    }
}

static void make_truth(msyn_twin *tw, rng *r)
{
    for (int j = 0; j < MSYN_TWIN_SYNERGIES; j++) {
        tw->phase_centre[j] = phase_c[j] + uniform(r, -0.015, 0.015);
        tw->phase_width[j] = phase_w[j] * uniform(r, 0.9, 1.1);
        tw->phase_amp[j] = phase_a[j] * uniform(r, 0.9, 1.1);
        double top = 0.0;
        for (int m = 0; m < MSYN_TWIN_MUSCLES; m++) {
            double w = w_nominal[m][j] * uniform(r, 0.85, 1.15);
            tw->W[m * MSYN_TWIN_SYNERGIES + j] = w;
            top = fmax(top, w);
        }
        for (int m = 0; m < MSYN_TWIN_MUSCLES; m++) // unit max columns, as extraction gives
            tw->W[m * MSYN_TWIN_SYNERGIES + j] /= top;
    }
    msyn_arm_param_defaults(&tw->truth);
    double dq[3];
    for (int k = 0; k < 3; k++)
        dq[k] = uniform(r, -20.0, 20.0) * M_PI / 180.0;
    for (int i = 0; i < tw->truth.n_muscles; i++) {
        msyn_muscle_def *d = &tw->truth.muscles[i];
        int k = msyn_arm_muscle_dof[i];
        d->f0 *= uniform(r, 0.7, 1.3);
        d->moment_arm *= uniform(r, 0.8, 1.2);
        d->l_rest = d->l_opt * uniform(r, 0.85, 1.15);
        d->q_rest += dq[k];
        d->curves = MSYN_CURVES_THELEN2003;
        // r changes by up to +-20% across the range of motion
        double s = 0.4 / (rom_deg[k] * M_PI / 180.0);
        d->moment_arm_slope = uniform(r, 0.5, 1.0) * s * (next(r) & 1 ? 1.0 : -1.0);
    }
}

static int make_emg(msyn_twin *tw, rng *r, char *err, size_t n)
{
    const msyn_twin_def *d = &tw->def;
    double t = 0.0;
    int total = 0, counts[MSYN_TWIN_MAX_THROWS];
    for (int i = 0; i < tw->n_throws; i++) {
        tw->throw_duration[i] = d->duration * uniform(r, 0.9, 1.1);
        tw->throw_amplitude[i] = uniform(r, 0.9, 1.1);
        tw->throw_start[i] = t;
        counts[i] = (int)lround(tw->throw_duration[i] * d->emg_rate);
        tw->throw_duration[i] = counts[i] / d->emg_rate;
        t += tw->throw_duration[i];
        total += counts[i];
    }
    tw->n_emg = total;
    tw->emg = malloc(sizeof(double) * (size_t)total * MSYN_TWIN_MUSCLES);
    double *carrier = malloc(sizeof(double) * (size_t)total);
    if (!tw->emg || !carrier) {
        free(carrier);
        return msyn_fail(err, n, MSYN_ENOMEM, "twin: out of memory");
    }
    msyn_iir band;
    int rc = msyn_butter(4, MSYN_BUTTER_BANDPASS, 20.0, 400.0, d->emg_rate, &band, err, n);
    for (int m = 0; m < MSYN_TWIN_MUSCLES && !rc; m++) {
        double gain = uniform(r, 0.3e-3, 1.5e-3), base = 0.01 * gain; // volts
        double z[MSYN_IIR_MAX_ORDER] = {0}, ss = 0.0;
        for (int k = 0; k < total; k++)
            carrier[k] = gauss(r);
        msyn_lfilter(&band, carrier, total, carrier, z);
        for (int k = 0; k < total; k++)
            ss += carrier[k] * carrier[k];
        double unit = 1.0 / sqrt(ss / total);
        int k = 0;
        for (int i = 0; i < tw->n_throws; i++)
            for (int s = 0; s < counts[i]; s++, k++) {
                double e = 0.0;
                for (int j = 0; j < MSYN_TWIN_SYNERGIES; j++)
                    e += tw->W[m * MSYN_TWIN_SYNERGIES + j] * tw->throw_amplitude[i] *
                         msyn_twin_coeff(tw, j, (double)s / counts[i]);
                e = fmin(e, 1.0);
                tw->emg[(size_t)k * MSYN_TWIN_MUSCLES + (size_t)m] =
                    gain * e * carrier[k] * unit + base * gauss(r);
            }
    }
    free(carrier);
    return rc;
}

// Non-muscle DOF: the BVH window resampled to the target rate (cubic spline).
static int make_kinematics(msyn_twin *tw, msyn_skeleton *sk, char *err, size_t n)
{
    const msyn_twin_def *d = &tw->def;
    char bundled[4096];
    const char *path = d->bvh_path;
    if (!path) {
        int rc = msyn_data_path("cmu/124_01.bvh", bundled, sizeof bundled, err, n);
        if (rc)
            return rc;
        path = bundled;
    }
    msyn_bvh bvh;
    int rc = msyn_bvh_read(path, &bvh, err, n);
    if (rc)
        return rc;
    msyn_mocap mc;
    rc = msyn_mocap_init(&mc, &bvh, &msyn_cmu_map, err, n);
    int f0 = (int)floor(d->bvh_start / bvh.frame_time) - 2;
    int f1 = (int)ceil((d->bvh_start + d->duration) / bvh.frame_time) + 3;
    if (!rc && (f0 < 1 || f1 > bvh.n_frames))
        rc = msyn_fail(err, n, MSYN_EINVAL, "%s: the window %g..%g s is outside the motion",
                       path, d->bvh_start, d->bvh_start + d->duration);
    int nf = f1 - f0, nd = sk->n_dof;
    double *q = rc ? NULL : malloc(sizeof(double) * (size_t)nf * MSYN_SKEL_DOF);
    double *ft = rc ? NULL : malloc(sizeof(double) * (size_t)nf);
    double *col = rc ? NULL : malloc(sizeof(double) * (size_t)nf);
    double *tt = malloc(sizeof(double) * (size_t)tw->n_target);
    double *out = malloc(sizeof(double) * (size_t)tw->n_target);
    if (!rc && (!q || !ft || !col || !tt || !out))
        rc = msyn_fail(err, n, MSYN_ENOMEM, "twin: out of memory");
    if (!rc) {
        msyn_mocap_dofs(&mc, f0, f1, q);
        for (int f = 0; f < nf; f++)
            ft[f] = (f0 + f) * bvh.frame_time - d->bvh_start;
        for (int k = 0; k < tw->n_target; k++)
            tt[k] = k / d->target_rate;
        for (int j = 0; j < nd && !rc; j++) {
            for (int f = 0; f < nf; f++)
                col[f] = q[(size_t)f * MSYN_SKEL_DOF + (size_t)j];
            rc = msyn_resample_cubic(ft, col, nf, tt, tw->n_target, out, NULL);
            for (int k = 0; k < tw->n_target; k++)
                tw->kinematics[(size_t)k * (size_t)nd + (size_t)j] = out[k];
        }
        // The right arm's non-flexion DOF are held: in this pitch their
        // decomposition from the markers swings by 100+ deg within 0.1 s (the
        // arm leaves the sagittal plane, data/README), which would whip a
        // simulated arm whose flexions are not the recorded ones.
        for (int k = 0; k < tw->n_target; k++) {
            double *row = tw->kinematics + (size_t)k * (size_t)nd;
            for (int j = 0; j < 3; j++)
                row[msyn_skeleton_find_dof(sk, msyn_skeleton_flexion_dofs[j])] = 0.0;
            for (int h = 0; h < 4; h++)
                row[msyn_skeleton_find_dof(sk, held_dofs[h])] = held_deg[h] * M_PI / 180.0;
        }
    }
    free(q), free(ft), free(col), free(tt), free(out);
    msyn_bvh_free(&bvh);
    return rc;
}

// The recorded throw: rig driving the skeleton's other DOF from the kinematics.
typedef struct twin_rig {
    msyn_skeleton *sk;
    const double *kq, *kqd; // at the simulation rate, n_sim x n_dof
    int n_sim;
    double dt;
    dJointID flex[3];
    msyn_twin *tw;
    int recorded;
} twin_rig;

static int before_step(void *ctx, double t, double dt)
{
    twin_rig *r = ctx;
    long i = lround((t - preroll) / r->dt);
    int still = i < 0;
    i = i < 0 ? 0 : i >= r->n_sim ? r->n_sim - 1 : i;
    int nd = r->sk->n_dof;
    msyn_skeleton_set_targets(r->sk, r->kq + (size_t)i * (size_t)nd, still ? NULL : r->kqd + (size_t)i * (size_t)nd);
    msyn_skeleton_drive(r->sk, dt);
    // Settle the free arm until the throw starts: a zero-velocity motor softened by
    // CFM is an implicit viscous damper (an explicit one is unstable on the light
    // link bodies of the wrist), then off.
    for (int j = 0; j < 3; j++) {
        dJointSetHingeParam(r->flex[j], dParamVel, 0.0);
        dJointSetHingeParam(r->flex[j], dParamFMax, still ? 1e3 : 0.0);
        dJointSetHingeParam(r->flex[j], dParamCFM, still ? 5.0 : dWorldGetCFM(r->sk->world));
    }
    return 0;
}

static int record(void *ctx, double t, const msyn_model *m, const msyn_state *st, const msyn_rig *rig)
{
    (void)m, (void)st;
    twin_rig *r = ctx;
    if (t < preroll - 1e-9 || r->recorded >= r->tw->n_target)
        return 0;
    for (int j = 0; j < 3; j++)
        r->tw->target_clean[3 * r->recorded + j] = dJointGetHingeAngle(rig->dof[j]);
    r->recorded++;
    return 0;
}

static int simulate(msyn_twin *tw, msyn_skeleton *sk, char *err, size_t n)
{
    const msyn_twin_def *d = &tw->def;
    const double dt = 0.001;
    int nd = sk->n_dof, n_sim = (int)lround(d->duration / dt) + 1;
    double *kq = malloc(sizeof(double) * (size_t)n_sim * (size_t)nd);
    double *kqd = malloc(sizeof(double) * (size_t)n_sim * (size_t)nd);
    double *tk = malloc(sizeof(double) * (size_t)tw->n_target), *ts = malloc(sizeof(double) * (size_t)n_sim);
    double *col = malloc(sizeof(double) * (size_t)tw->n_target);
    double *yq = malloc(sizeof(double) * (size_t)n_sim), *yd = malloc(sizeof(double) * (size_t)n_sim);
    int n_in = (int)lround((preroll + d->duration) / dt) + 1;
    double *ut = malloc(sizeof(double) * (size_t)n_in), *uv = malloc(sizeof(double) * (size_t)n_in * 6);
    int rc = 0;
    if (!kq || !kqd || !tk || !ts || !col || !yq || !yd || !ut || !uv)
        rc = msyn_fail(err, n, MSYN_ENOMEM, "twin: out of memory");
    // kinematics at 1 kHz with exact spline rates, as the pipeline will rebuild them
    for (int k = 0; !rc && k < tw->n_target; k++)
        tk[k] = k / d->target_rate;
    for (int s = 0; !rc && s < n_sim; s++)
        ts[s] = s * dt;
    for (int j = 0; !rc && j < nd; j++) {
        for (int k = 0; k < tw->n_target; k++)
            col[k] = tw->kinematics[(size_t)k * (size_t)nd + (size_t)j];
        rc = msyn_resample_cubic(tk, col, tw->n_target, ts, n_sim, yq, yd);
        for (int s = 0; s < n_sim; s++)
            kq[(size_t)s * (size_t)nd + (size_t)j] = yq[s], kqd[(size_t)s * (size_t)nd + (size_t)j] = yd[s];
    }
    // excitations: held at the throw's first value while settling, then the nominal throw
    for (int s = 0; !rc && s < n_in; s++) {
        ut[s] = s * dt;
        double tau = fmax(0.0, (ut[s] - preroll) / d->duration);
        model_excitation(tw, fmin(tau, 1.0), 1.0, uv + 6 * (size_t)s);
    }
    msyn_model *model = NULL;
    msyn_state *st = NULL;
    dJointID flex[3];
    for (int j = 0; j < 3; j++)
        flex[j] = msyn_skeleton_hinge(sk, msyn_skeleton_flexion_dofs[j]);
    msyn_param_set *ps = malloc(sizeof *ps); // large (64 muscles): not on the stack
    if (!rc && !ps)
        rc = msyn_fail(err, n, MSYN_ENOMEM, "twin: out of memory");
    if (!rc) {
        msyn_param_set_copy(ps, &tw->truth);
        rc = msyn_param_set_bind(ps, msyn_arm_dof_names, flex, 3, err, n);
    }
    if (!rc) {
        msyn_model_def md = msyn_param_set_model_def(ps);
        model = msyn_model_create(&md, err, n);
        st = model ? msyn_state_create(model) : NULL;
        if (!st)
            rc = MSYN_EINVAL;
    }
    if (!rc) {
        const char *dyn[4] = {msyn_skeleton_flexion_dofs[0], msyn_skeleton_flexion_dofs[1],
                              msyn_skeleton_flexion_dofs[2], NULL};
        msyn_skeleton_set_all_kinematic_except(sk, dyn);
        // start: the throw's first pose, arm hanging slightly flexed
        double *q0 = malloc(sizeof(double) * (size_t)nd);
        memcpy(q0, kq, sizeof(double) * (size_t)nd);
        const double start[3] = {0.2, 0.6, 0.0};
        for (int j = 0; j < 3; j++)
            q0[msyn_skeleton_find_dof(sk, msyn_skeleton_flexion_dofs[j])] = start[j];
        msyn_skeleton_set_pose(sk, q0, NULL);
        free(q0);
        msyn_set_excitations(st, uv);
        for (int i = 0; i < 6; i++) // activation already in steady state with the excitation
            st->activation[i] = st->neural[i] = uv[i];
        twin_rig r = {.sk = sk, .kq = kq, .kqd = kqd, .n_sim = n_sim, .dt = dt, .tw = tw};
        memcpy(r.flex, flex, sizeof flex);
        msyn_rig rig = {.world = sk->world, .n_dofs = 3, .before_step = before_step, .ctx = &r};
        for (int j = 0; j < 3; j++)
            rig.dof[j] = flex[j], rig.dof_name[j] = msyn_arm_dof_names[j];
        msyn_signal sig = {.n_samples = n_in, .n_channels = 6, .time = ut, .value = uv};
        msyn_sim_options o = msyn_default_sim_options();
        o.dt = dt;
        o.duration = preroll + d->duration;
        o.rate = d->target_rate;
        o.drive = MSYN_DRIVE_EXCITATIONS;
        o.max_rate = 200.0;
        rc = msyn_simulate(model, st, &rig, &sig, &o, record, &r, err, n);
        if (!rc && r.recorded != tw->n_target)
            rc = msyn_fail(err, n, MSYN_EINVAL, "twin: recorded %d of %d samples", r.recorded,
                           tw->n_target);
    }
    msyn_state_destroy(st);
    msyn_model_destroy(model);
    free(ps);
    free(kq), free(kqd), free(tk), free(ts), free(col), free(yq), free(yd), free(ut), free(uv);
    return rc;
}

int msyn_twin_make(const msyn_twin_def *def, msyn_twin *tw, char *err, size_t n)
{
    memset(tw, 0, sizeof *tw);
    tw->def = *def;
    if (def->n_throws < 1 || def->n_throws > MSYN_TWIN_MAX_THROWS || !(def->duration > 0.2) ||
        !(def->emg_rate >= 1000.0) || !(def->target_rate > 0.0) || !(def->noise_deg >= 0.0))
        return msyn_fail(err, n, MSYN_EINVAL,
                         "twin: throws 1..%d, duration > 0.2 s, EMG rate >= 1 kHz, noise >= 0",
                         MSYN_TWIN_MAX_THROWS);
    rng r = {def->seed * 0x2545f4914f6cdd1dULL + 1};
    tw->n_throws = def->n_throws;
    make_truth(tw, &r);
    int rc = make_emg(tw, &r, err, n);
    if (rc)
        return rc;
    msyn_skeleton *sk = msyn_skeleton_create_default(1.86, 72.0, 0, err, n);
    if (!sk)
        return MSYN_EINVAL;
    tw->n_dof = sk->n_dof;
    tw->n_target = (int)lround(def->duration * def->target_rate) + 1;
    tw->target = malloc(sizeof(double) * 3 * (size_t)tw->n_target);
    tw->target_clean = malloc(sizeof(double) * 3 * (size_t)tw->n_target);
    tw->kinematics = malloc(sizeof(double) * (size_t)tw->n_target * (size_t)sk->n_dof);
    tw->dof_name = malloc(sizeof *tw->dof_name * (size_t)sk->n_dof);
    if (!tw->target || !tw->target_clean || !tw->kinematics || !tw->dof_name)
        rc = msyn_fail(err, n, MSYN_ENOMEM, "twin: out of memory");
    if (!rc) {
        memcpy(tw->dof_name, sk->dof_name, sizeof *tw->dof_name * (size_t)sk->n_dof);
        rc = make_kinematics(tw, sk, err, n);
    }
    if (!rc)
        rc = simulate(tw, sk, err, n);
    msyn_skeleton_destroy(sk);
    for (int k = 0; !rc && k < 3 * tw->n_target; k++)
        tw->target[k] = tw->target_clean[k] + def->noise_deg * M_PI / 180.0 * gauss(&r);
    return rc;
}

void msyn_twin_free(msyn_twin *tw)
{
    free(tw->emg), free(tw->target), free(tw->target_clean), free(tw->kinematics), free(tw->dof_name);
    memset(tw, 0, sizeof *tw);
}

static int is_flexion(const char *name)
{
    for (int j = 0; j < 3; j++)
        if (strcmp(name, msyn_skeleton_flexion_dofs[j]) == 0)
            return 1;
    return 0;
}

static int write_truth(const msyn_twin *tw, const char *path, char *err, size_t n)
{
    json_object *root = json_object_new_object();
    json_object_object_add(root, "seed", json_object_new_int64((int64_t)tw->def.seed));
    char *ps = msyn_param_set_to_json(&tw->truth);
    json_object_object_add(root, "params", ps ? json_tokener_parse(ps) : NULL);
    free(ps);
    json_object *w = json_object_new_object(), *rows = json_object_new_array();
    json_object *names = json_object_new_array();
    for (int m = 0; m < MSYN_TWIN_MUSCLES; m++) {
        json_object_array_add(names, json_object_new_string(msyn_twin_muscles[m]));
        json_object *row = json_object_new_array();
        for (int j = 0; j < MSYN_TWIN_SYNERGIES; j++)
            json_object_array_add(row, json_object_new_double(tw->W[m * MSYN_TWIN_SYNERGIES + j]));
        json_object_array_add(rows, row);
    }
    json_object_object_add(w, "muscles", names);
    json_object_object_add(w, "values", rows);
    json_object_object_add(root, "W", w);
    json_object *c = json_object_new_object(), *ct = json_object_new_array(), *cv = json_object_new_array();
    for (int k = 0; k < tw->n_target; k++) {
        double tau = (double)k / (tw->n_target - 1);
        json_object_array_add(ct, json_object_new_double(k / tw->def.target_rate));
        json_object *row = json_object_new_array();
        for (int j = 0; j < MSYN_TWIN_SYNERGIES; j++)
            json_object_array_add(row, json_object_new_double(msyn_twin_coeff(tw, j, tau)));
        json_object_array_add(cv, row);
    }
    json_object_object_add(c, "time_s", ct);
    json_object_object_add(c, "values", cv);
    json_object_object_add(root, "C", c);
    json_object *th = json_object_new_array();
    for (int i = 0; i < tw->n_throws; i++) {
        json_object *o = json_object_new_object();
        json_object_object_add(o, "start_s", json_object_new_double(tw->throw_start[i]));
        json_object_object_add(o, "duration_s", json_object_new_double(tw->throw_duration[i]));
        json_object_object_add(o, "amplitude", json_object_new_double(tw->throw_amplitude[i]));
        json_object_array_add(th, o);
    }
    json_object_object_add(root, "throws", th);
    json_object_object_add(root, "model_channels", json_object_new_string(
                                                       "m1=DeltA,m2=DeltP,m3=Bic,m4=TrpLg,m5=WrstF,m6=WrstE"));
    int rc = msyn_json_write_file(path, root, err, n);
    json_object_put(root);
    return rc;
}

int msyn_twin_write(const msyn_twin *tw, const char *dir, char *err, size_t n)
{
    char path[4200];
    msyn_table t;
    // emg.csv: time_s + the ten channels, volts
    const char *en[1 + MSYN_TWIN_MUSCLES] = {"time_s"};
    for (int m = 0; m < MSYN_TWIN_MUSCLES; m++)
        en[1 + m] = msyn_twin_muscles[m];
    int rc = msyn_table_init(&t, tw->n_emg, 1 + MSYN_TWIN_MUSCLES, en, NULL, NULL);
    for (int k = 0; !rc && k < tw->n_emg; k++) {
        t.data[(size_t)k * (1 + MSYN_TWIN_MUSCLES)] = k / tw->def.emg_rate;
        memcpy(t.data + (size_t)k * (1 + MSYN_TWIN_MUSCLES) + 1, tw->emg + (size_t)k * MSYN_TWIN_MUSCLES,
               sizeof(double) * MSYN_TWIN_MUSCLES);
    }
    snprintf(path, sizeof path, "%s/emg.csv", dir);
    if (!rc)
        rc = msyn_table_write(path, &t, 6, err, n);
    msyn_table_free(&t);
    // target.csv: the design's trajectory file, degrees
    const char *tn[4] = {"time_s", "shoulder_flexion_deg", "elbow_flexion_deg", "wrist_flexion_deg"};
    if (!rc)
        rc = msyn_table_init(&t, tw->n_target, 4, tn, NULL, NULL);
    for (int k = 0; !rc && k < tw->n_target; k++) {
        t.data[4 * k] = k / tw->def.target_rate;
        for (int j = 0; j < 3; j++)
            t.data[4 * k + 1 + j] = tw->target[3 * k + j] * 180.0 / M_PI;
    }
    snprintf(path, sizeof path, "%s/target.csv", dir);
    if (!rc)
        rc = msyn_table_write(path, &t, 10, err, n);
    msyn_table_free(&t);
    // kinematics.csv: every other DOF, degrees (root translations in metres)
    char names[64][MSYN_SK_NAME + 8];
    const char *kn[64] = {"time_s"};
    int cols = 1, src[64];
    for (int d = 0; d < tw->n_dof && cols < 64; d++) {
        if (is_flexion(tw->dof_name[d]))
            continue;
        snprintf(names[cols], sizeof names[cols], "%s_%s", tw->dof_name[d], d < 3 ? "m" : "deg");
        kn[cols] = names[cols];
        src[cols++] = d;
    }
    if (!rc)
        rc = msyn_table_init(&t, tw->n_target, cols, kn, NULL, NULL);
    for (int k = 0; !rc && k < tw->n_target; k++) {
        t.data[(size_t)k * (size_t)cols] = k / tw->def.target_rate;
        for (int c = 1; c < cols; c++) {
            double v = tw->kinematics[(size_t)k * (size_t)tw->n_dof + (size_t)src[c]];
            t.data[(size_t)k * (size_t)cols + (size_t)c] = src[c] < 3 ? v : v * 180.0 / M_PI;
        }
    }
    snprintf(path, sizeof path, "%s/kinematics.csv", dir);
    if (!rc)
        rc = msyn_table_write(path, &t, 12, err, n);
    msyn_table_free(&t);
    snprintf(path, sizeof path, "%s/truth.json", dir);
    if (!rc)
        rc = write_truth(tw, path, err, n);
    return rc;
}

void msyn_twin_throw_parts(const msyn_twin *tw, double *time, double *C, double *W)
{
    int nt = tw->n_target, N = MSYN_TWIN_SYNERGIES;
    for (int k = 0; k < nt; k++) {
        time[k] = k / tw->def.target_rate;
        for (int j = 0; j < N; j++)
            C[k * N + j] = msyn_twin_coeff(tw, j, (double)k / (nt - 1));
    }
    for (int i = 0; i < 6; i++) {
        int row = 0;
        while (strcmp(msyn_twin_muscles[row], msyn_twin_model_channels[i]) != 0)
            row++;
        for (int j = 0; j < N; j++)
            W[i * N + j] = tw->W[row * N + j];
    }
}
