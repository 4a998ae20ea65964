// msyn simulate: forward simulation of the muscle model from given inputs
// (activations, excitations, or synergies W + coefficients C), no optimizer.
#include "arm_muscles.h"
#include "bench_arm.h"
#include "kinematic_drive.h"
#include "kinematics_input.h"
#include "skeleton_table.h"
#include "cli.h"
#include "csv_table.h"
#include "param_file.h"
#include "simulation.h"
#include "skeleton_bodies.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: msyn simulate --model arm|skeleton [--params P.json]\n"
            "         (--activations A.csv | --excitations U.csv | --synergies W.csv --coeffs C.csv)\n"
            "         [--kinematics K.csv | --bvh F.bvh] [--dt S] [--duration S] [--q0 S,E,W]\n"
            "         [--lock DOF,...] [--rate HZ] [--hold]\n"
            "         [--glb FILE.glb] --out traj.csv\n\n"
            "Forward simulation of the muscle layer from given inputs, no optimizer.\n"
            "  --model arm          the bench arm: three hinge links, shoulder fixed at 1.5 m,\n"
            "                       hanging straight down at zero angles; skeleton: the 21-body\n"
            "                       skeleton (1.86 m, 72 kg), right shoulder, elbow and wrist\n"
            "                       flexion muscle-driven, every other DOF kinematic\n"
            "  --kinematics K.csv   skeleton: the other DOF over time (<dof>_deg, root_t?_m), from\n"
            "                       time 0 (default: held in the reference pose)\n"
            "  --bvh F.bvh          skeleton: or follow a CMU BVH (time 0 = frame 1)\n"
            "  --params P.json      muscle parameters (default: the six default muscles)\n"
            "  --activations A.csv  time_s + one column per muscle, activations in [0, 1]\n"
            "  --excitations U.csv  time_s + one column per muscle, excitations in [0, 1],\n"
            "                       through activation dynamics (eq. 11)\n"
            "  --synergies W.csv    rows: muscle name, then one weight per synergy (>= 0)\n"
            "  --coeffs C.csv       time_s + one column per synergy (>= 0); A = W C, clipped to [0, 1]\n"
            "  --dt S               time step (default 0.001)\n"
            "  --duration S         simulated time (default: the input's last time)\n"
            "  --q0 S,E,W           initial shoulder, elbow, wrist flexion in degrees (default 0,0,0)\n"
            "  --lock DOF,...       hold these DOF (shoulder, elbow, wrist) at their --q0 angle\n"
            "  --rate HZ            output samples per second (default 100)\n"
            "  --hold               hold inputs between samples (default: linear interpolation)\n"
            "  --out traj.csv       time_s, the three flexion angles (deg) and rates (deg/s), and\n"
            "                       per muscle activation, force (N), fibre length (m), torque (N m);\n"
            "                       beside it (its folder) bodies.json + bodies.csv: every body's pose\n"
            "                       per sample (`msyn export`, `msyn view` on that folder)\n"
            "  --glb FILE.glb       also the run as glTF 2.0 (as `msyn export DIR --glb`)\n");
}

// The skeleton's other DOF follow the kinematics (or rest in the reference pose).
typedef struct skeleton_rig {
    msyn_skeleton *sk;
    msyn_kinematics kin;
    double *q, *qd;
    int cq, cqd;
} skeleton_rig;

static void skeleton_targets(skeleton_rig *r, double t)
{
    if (r->kin.n) {
        msyn_signal_at(&r->kin.q, t, r->q, &r->cq);
        msyn_signal_at(&r->kin.qd, t, r->qd, &r->cqd);
    }
}

static int skeleton_step(void *ctx, double t, double dt)
{
    skeleton_rig *r = ctx;
    skeleton_targets(r, t);
    msyn_skeleton_set_targets(r->sk, r->q, r->qd);
    msyn_skeleton_drive(r->sk, dt);
    return 0;
}

typedef struct recorder {
    int n_cols, rows, cap;
    double *data;
    run_bodies bodies;          // every body per sample (bodies.csv)
    const dBodyID *body;
    int muscle_dof[MSYN_PARAMS_MAX_MUSCLES]; // flexion DOF each muscle acts on, or -1
} recorder;

// The bodies' poses, the flexion angles and each DOF's largest activation.
static int record_bodies(recorder *r, double t, const msyn_state *st, const msyn_rig *rig)
{
    run_bodies *rb = &r->bodies;
    double *pq = malloc(sizeof(double) * 7 * (size_t)rb->n_bodies), cv[6] = {0};
    if (!pq)
        return MSYN_ENOMEM;
    msyn_gltf_sample_bodies(r->body, rb->n_bodies, pq, pq + 3 * rb->n_bodies);
    for (int k = 0; k < 3; k++)
        cv[k] = dJointGetHingeAngle(rig->dof[k]) * 180.0 / M_PI;
    for (int i = 0; i < st->n_muscles; i++)
        if (r->muscle_dof[i] >= 0)
            cv[3 + r->muscle_dof[i]] = fmax(cv[3 + r->muscle_dof[i]], st->activation[i]);
    int rc = run_bodies_add(rb, t, pq, pq + 3 * rb->n_bodies, cv);
    free(pq);
    return rc;
}

static int record(void *ctx, double t, const msyn_model *m, const msyn_state *st, const msyn_rig *rig)
{
    recorder *r = ctx;
    if (r->rows == r->cap) {
        int cap = r->cap ? 2 * r->cap : 1024;
        double *d = realloc(r->data, sizeof(double) * (size_t)cap * (size_t)r->n_cols);
        if (!d)
            return MSYN_ENOMEM;
        r->data = d, r->cap = cap;
    }
    double *row = r->data + (size_t)r->rows++ * (size_t)r->n_cols;
    *row++ = t;
    for (int k = 0; k < rig->n_dofs; k++)
        *row++ = dJointGetHingeAngle(rig->dof[k]) * 180.0 / M_PI;
    for (int k = 0; k < rig->n_dofs; k++)
        *row++ = dJointGetHingeAngleRate(rig->dof[k]) * 180.0 / M_PI;
    for (int i = 0; i < m->n_muscles; i++) {
        *row++ = st->activation[i];
        *row++ = st->force[i];
        *row++ = st->fiber_length[i];
        *row++ = st->torque[i];
    }
    return r->body ? record_bodies(r, t, st, rig) : 0;
}

// The input table's columns, in the model's muscle order, checked to lie in [lo, hi].
static int muscle_columns(const msyn_table *t, const char *path, const msyn_param_set *ps, double lo,
                          double hi, double *out)
{
    for (int c = 1; c < t->n_cols; c++) {
        int known = 0;
        for (int i = 0; i < ps->n_muscles; i++)
            known |= strcmp(ps->names[i], t->names[c]) == 0;
        if (!known) {
            fprintf(stderr, "msyn simulate: %s:1:%d: column '%s' names no muscle of the model\n", path,
                    c + 1, t->names[c]);
            return -1;
        }
    }
    for (int i = 0; i < ps->n_muscles; i++) {
        int c = msyn_table_column(t, ps->names[i]);
        if (c < 1) {
            fprintf(stderr, "msyn simulate: %s:1: no column for muscle '%s'\n", path, ps->names[i]);
            return -1;
        }
        for (int r = 0; r < t->n_rows; r++) {
            double v = t->data[(size_t)r * (size_t)t->n_cols + (size_t)c];
            if (v < lo || v > hi) {
                fprintf(stderr, "msyn simulate: %s:%d:%d (%s): %g is outside [%g, %g]\n", path,
                        msyn_table_line(t, r), c + 1, t->names[c], v, lo, hi);
                return -1;
            }
            out[(size_t)r * (size_t)ps->n_muscles + (size_t)i] = v;
        }
    }
    return 0;
}

// W rows for the model's muscles, from a W.csv whose label column names muscles.
static int synergy_rows(const msyn_table *w, const char *path, const msyn_param_set *ps, double *W)
{
    for (int r = 0; r < w->n_rows; r++)
        for (int c = 0; c < w->n_cols; c++)
            if (w->data[(size_t)r * (size_t)w->n_cols + (size_t)c] < 0.0) {
                fprintf(stderr, "msyn simulate: %s:%d:%d (%s): weight %g is negative\n", path,
                        msyn_table_line(w, r), c + 2, w->names[c],
                        w->data[(size_t)r * (size_t)w->n_cols + (size_t)c]);
                return -1;
            }
    for (int i = 0; i < ps->n_muscles; i++) {
        int r = 0;
        while (r < w->n_rows && strcmp(w->row_label[r], ps->names[i]) != 0)
            r++;
        if (r == w->n_rows) {
            fprintf(stderr, "msyn simulate: %s: no row for muscle '%s' (rows name muscles)\n", path,
                    ps->names[i]);
            return -1;
        }
        memcpy(W + (size_t)i * (size_t)w->n_cols, w->data + (size_t)r * (size_t)w->n_cols,
               sizeof(double) * (size_t)w->n_cols);
    }
    return 0;
}

// "elbow,wrist" -> locked[1] = locked[2] = 1.
static int parse_lock(const char *text, int locked[3])
{
    char buf[128];
    snprintf(buf, sizeof buf, "%s", text);
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        int k = 0;
        while (k < 3 && strcmp(tok, msyn_arm_dof_short[k]) != 0)
            k++;
        if (k == 3) {
            fprintf(stderr, "msyn simulate: --lock: '%s' is not shoulder, elbow or wrist\n", tok);
            return -1;
        }
        locked[k] = 1;
    }
    return 0;
}

static int parse_q0(const char *text, double q0[3])
{
    char *end;
    const char *p = text;
    for (int k = 0; k < 3; k++) {
        q0[k] = strtod(p, &end);
        if (end == p || !isfinite(q0[k]) || (k < 2 && *end != ',') || (k == 2 && *end))
            return -1;
        p = end + 1;
    }
    return 0;
}

// The command line.
typedef struct sim_args {
    const char *model_name, *params, *acts, *excs, *syn, *coeffs, *out, *kin_csv, *bvh, *glb;
    double dt, duration, rate, q0deg[3];
    int hold, locked[3];
} sim_args;

// One run (on the heap): the arguments, the inputs, the rig, the model, the rows recorded.
typedef struct sim_job {
    sim_args a;
    msyn_param_set ps;
    msyn_table in, wt;
    double *values, *W, *times;
    int n_ch, skeleton;
    msyn_bench_arm arm;
    skeleton_rig sr;
    dJointID hinge[3];
    dWorldID world;
    msyn_model *model;
    msyn_state *st;
    recorder rec;
} sim_job;

static void free_job(sim_job *j)
{
    free(j->rec.data);
    run_bodies_free(&j->rec.bodies);
    msyn_state_destroy(j->st);
    msyn_model_destroy(j->model);
    if (j->sr.sk)
        msyn_skeleton_destroy(j->sr.sk);
    msyn_kinematics_free(&j->sr.kin);
    free(j->sr.q), free(j->sr.qd);
    if (j->arm.world)
        msyn_bench_arm_destroy(&j->arm);
    free(j->times), free(j->values), free(j->W);
    msyn_table_free(&j->in);
    msyn_table_free(&j->wt);
}

// One option into a; 0 or an exit status.
static int parse_option(sim_args *a, int c, const char *arg)
{
    switch (c) {
    case 'm': a->model_name = arg; return 0;
    case 'p': a->params = arg; return 0;
    case 'a': a->acts = arg; return 0;
    case 'e': a->excs = arg; return 0;
    case 'w': a->syn = arg; return 0;
    case 'c': a->coeffs = arg; return 0;
    case 'o': a->out = arg; return 0;
    case 'G': a->glb = arg; return 0;
    case 'H': a->hold = 1; return 0;
    case 'k': a->kin_csv = arg; return 0;
    case 'b': a->bvh = arg; return 0;
    case 'L': return parse_lock(arg, a->locked) ? MSYN_EXIT_BAD_INPUT : 0;
    case 't': return msyn_cli_double("simulate", "dt", arg, &a->dt) ? MSYN_EXIT_BAD_INPUT : 0;
    case 'd': return msyn_cli_double("simulate", "duration", arg, &a->duration) ? MSYN_EXIT_BAD_INPUT : 0;
    case 'r': return msyn_cli_double("simulate", "rate", arg, &a->rate) ? MSYN_EXIT_BAD_INPUT : 0;
    case 'q':
        if (parse_q0(arg, a->q0deg)) {
            fprintf(stderr, "msyn simulate: --q0: '%s' is not three numbers S,E,W\n", arg);
            return MSYN_EXIT_BAD_INPUT;
        }
        return 0;
    case 'h': help(stdout); return MSYN_EXIT_OK;
    default: help(stderr); return MSYN_EXIT_BAD_INPUT;
    }
}

// The options into a; -1 to go on, else the exit status.
static int parse_args(sim_args *a, int argc, char **argv)
{
    static const struct option opts[] = {
        {"lock", required_argument, 0, 'L'},        {"kinematics", required_argument, 0, 'k'},
        {"bvh", required_argument, 0, 'b'},
        {"model", required_argument, 0, 'm'},       {"params", required_argument, 0, 'p'},
        {"activations", required_argument, 0, 'a'}, {"excitations", required_argument, 0, 'e'},
        {"synergies", required_argument, 0, 'w'},   {"coeffs", required_argument, 0, 'c'},
        {"dt", required_argument, 0, 't'},          {"duration", required_argument, 0, 'd'},
        {"q0", required_argument, 0, 'q'},          {"rate", required_argument, 0, 'r'},
        {"hold", no_argument, 0, 'H'},              {"out", required_argument, 0, 'o'},
        {"help", no_argument, 0, 'h'},              {"glb", required_argument, 0, 'G'},
        {0, 0, 0, 0}};
    optind = 1;
    for (int c; (c = getopt_long(argc, argv, "h", opts, NULL)) != -1;) {
        int status = parse_option(a, c, optarg);
        if (status || c == 'h')
            return status;
    }
    const char *bad = NULL;
    if (optind < argc)
        bad = "unexpected argument";
    else if (!a->model_name)
        bad = "--model is required";
    else if (strcmp(a->model_name, "arm") != 0 && strcmp(a->model_name, "skeleton") != 0)
        bad = "--model must be 'arm' or 'skeleton'";
    else if ((a->kin_csv || a->bvh) && strcmp(a->model_name, "skeleton") != 0)
        bad = "--kinematics and --bvh drive the skeleton's other DOF: they need --model skeleton";
    else if (a->kin_csv && a->bvh)
        bad = "give --kinematics or --bvh, not both";
    else if (!a->out)
        bad = "--out is required";
    else if (!!a->acts + !!a->excs + !!(a->syn || a->coeffs) != 1)
        bad = "give exactly one of --activations, --excitations, --synergies with --coeffs";
    else if (!!a->syn != !!a->coeffs)
        bad = "--synergies and --coeffs go together";
    else if (!(a->dt > 0))
        bad = "--dt must be > 0";
    else if (!(a->rate > 0) || a->rate * a->dt > 1.0 + 1e-9)
        bad = "--rate must be > 0 and at most 1/dt";
    if (bad) {
        fprintf(stderr, "msyn simulate: %s%s%s\n", bad, optind < argc ? ": " : "",
                optind < argc ? argv[optind] : "");
        return MSYN_EXIT_BAD_INPUT;
    }
    return -1;
}

// The input table (and W), as values (rows x n_ch) and times; 0 or an exit status.
static int load_inputs(sim_job *j)
{
    char err[512];
    const sim_args *a = &j->a;
    const char *in_path = a->acts ? a->acts : a->excs ? a->excs : a->coeffs;
    j->n_ch = j->ps.n_muscles;
    if (msyn_table_read(in_path, 0, &j->in, err, sizeof err) ||
        msyn_table_check_time(&j->in, in_path, 1, err, sizeof err) ||
        (a->syn && msyn_table_read(a->syn, 1, &j->wt, err, sizeof err))) {
        fprintf(stderr, "msyn simulate: %s\n", err);
        return MSYN_EXIT_BAD_INPUT;
    }
    const msyn_table *in = &j->in;
    if (a->syn && in->n_cols - 1 != (j->n_ch = j->wt.n_cols)) {
        fprintf(stderr, "msyn simulate: %s has %d coefficient columns, %s has %d synergies\n",
                a->coeffs, in->n_cols - 1, a->syn, j->n_ch);
        return MSYN_EXIT_BAD_INPUT;
    }
    if (a->syn)
        j->W = malloc(sizeof(double) * (size_t)j->ps.n_muscles * (size_t)j->n_ch);
    j->values = malloc(sizeof(double) * (size_t)in->n_rows * (size_t)j->n_ch);
    j->times = malloc(sizeof(double) * (size_t)in->n_rows);
    if (!j->values || !j->times || (a->syn && !j->W))
        return MSYN_EXIT_INTERNAL;
    for (int r = 0; r < in->n_rows; r++)
        j->times[r] = in->data[(size_t)r * (size_t)in->n_cols];
    if (!a->syn)
        return muscle_columns(in, in_path, &j->ps, 0.0, 1.0, j->values) ? MSYN_EXIT_BAD_INPUT : 0;
    if (synergy_rows(&j->wt, a->syn, &j->ps, j->W))
        return MSYN_EXIT_BAD_INPUT;
    for (int r = 0; r < in->n_rows; r++)
        for (int c = 0; c < j->n_ch; c++) {
            double v = in->data[(size_t)r * (size_t)in->n_cols + (size_t)c + 1];
            if (v < 0) {
                fprintf(stderr, "msyn simulate: %s:%d:%d (%s): coefficient %g is negative\n",
                        a->coeffs, msyn_table_line(in, r), c + 2, in->names[c + 1], v);
                return MSYN_EXIT_BAD_INPUT;
            }
            j->values[(size_t)r * (size_t)j->n_ch + (size_t)c] = v;
        }
    return 0;
}

// The rig: the bench arm, or the skeleton with its other DOF kinematic; 0 or an exit status.
static int make_rig(sim_job *j, double duration)
{
    char err[512];
    if (!j->skeleton) {
        if (msyn_bench_arm_create(&j->arm))
            return MSYN_EXIT_INTERNAL;
        memcpy(j->hinge, j->arm.joint, sizeof j->hinge);
        j->world = j->arm.world;
        return 0;
    }
    skeleton_rig *sr = &j->sr;
    sr->sk = msyn_skeleton_create_default(1.86, 72.0, 0, err, sizeof err);
    if (!sr->sk) {
        fprintf(stderr, "msyn simulate: %s\n", err);
        return MSYN_EXIT_INTERNAL;
    }
    const char *dyn[4] = {msyn_skeleton_flexion_dofs[0], msyn_skeleton_flexion_dofs[1],
                          msyn_skeleton_flexion_dofs[2], NULL};
    msyn_skeleton_set_all_kinematic_except(sr->sk, dyn);
    for (int k = 0; k < 3; k++)
        j->hinge[k] = msyn_skeleton_hinge(sr->sk, msyn_skeleton_flexion_dofs[k]);
    j->world = sr->sk->world;
    sr->q = calloc((size_t)sr->sk->n_dof, sizeof(double));
    sr->qd = calloc((size_t)sr->sk->n_dof, sizeof(double));
    if (j->a.kin_csv || j->a.bvh)
        return msyn_kinematics_load("simulate", j->a.kin_csv, j->a.bvh, sr->sk, 0.0, duration,
                                    j->a.dt, 0, &sr->kin);
    return 0;
}

// q0 within the hinges' ranges, the muscles bound to them; 0 or an exit status.
static int make_model(sim_job *j)
{
    char err[512];
    for (int k = 0; k < 3; k++) {
        double lo = dJointGetHingeParam(j->hinge[k], dParamLoStop) * 180 / M_PI;
        double hi = dJointGetHingeParam(j->hinge[k], dParamHiStop) * 180 / M_PI;
        if (j->a.q0deg[k] < lo - 1e-9 || j->a.q0deg[k] > hi + 1e-9) {
            fprintf(stderr, "msyn simulate: --q0: %s %g deg is outside the joint's range [%g, %g]\n",
                    msyn_arm_dof_names[k], j->a.q0deg[k], lo, hi);
            return MSYN_EXIT_BAD_INPUT;
        }
    }
    if (msyn_param_set_bind(&j->ps, msyn_arm_dof_names, j->hinge, 3, err, sizeof err)) {
        fprintf(stderr, "msyn simulate: %s: %s\n", j->a.params ? j->a.params : "defaults", err);
        return MSYN_EXIT_BAD_INPUT;
    }
    msyn_model_def md = msyn_param_set_model_def(&j->ps);
    md.synergies = j->W;
    md.n_synergies = j->a.syn ? j->n_ch : 0;
    j->model = msyn_model_create(&md, err, sizeof err);
    if (!j->model) {
        fprintf(stderr, "msyn simulate: %s\n", err);
        return MSYN_EXIT_BAD_INPUT;
    }
    j->st = msyn_state_create(j->model);
    return 0;
}

// The start pose q0 (and the other DOF's first sample); locked DOF held there.
static void set_start(sim_job *j)
{
    double q0[3];
    for (int k = 0; k < 3; k++)
        q0[k] = j->a.q0deg[k] * M_PI / 180.0;
    if (j->skeleton) {
        skeleton_rig *sr = &j->sr;
        skeleton_targets(sr, 0.0);
        for (int k = 0; k < 3; k++)
            sr->q[msyn_skeleton_find_dof(sr->sk, msyn_skeleton_flexion_dofs[k])] = q0[k],
            sr->qd[msyn_skeleton_find_dof(sr->sk, msyn_skeleton_flexion_dofs[k])] = 0.0;
        msyn_skeleton_set_pose(sr->sk, sr->q, sr->qd);
    } else {
        msyn_bench_arm_set_pose(&j->arm, q0, NULL);
    }
    for (int k = 0; k < 3; k++)
        if (j->a.locked[k]) {
            dJointSetHingeParam(j->hinge[k], dParamLoStop, q0[k]);
            dJointSetHingeParam(j->hinge[k], dParamHiStop, q0[k]);
        }
}

// The simulation (msyn_simulate), its rows into j->rec; 0 or an exit status.
static int run(sim_job *j, double duration)
{
    char err[512];
    const sim_args *a = &j->a;
    msyn_rig rig = {.world = j->world, .n_dofs = 3, .before_step = j->skeleton ? skeleton_step : NULL,
                    .ctx = &j->sr};
    for (int k = 0; k < 3; k++)
        rig.dof[k] = j->hinge[k], rig.dof_name[k] = msyn_arm_dof_names[k];
    msyn_signal sig = {.n_samples = j->in.n_rows, .n_channels = j->n_ch, .time = j->times,
                       .value = j->values, .hold = a->hold};
    msyn_sim_options o = msyn_default_sim_options();
    o.dt = a->dt;
    o.rate = a->rate;
    o.duration = duration;
    o.drive = a->acts ? MSYN_DRIVE_ACTIVATIONS : a->excs ? MSYN_DRIVE_EXCITATIONS : MSYN_DRIVE_SYNERGIES;
    j->rec.n_cols = 1 + 2 * rig.n_dofs + 4 * j->ps.n_muscles;
    int rc = msyn_simulate(j->model, j->st, &rig, &sig, &o, record, &j->rec, err, sizeof err);
    if (!rc)
        return 0;
    fprintf(stderr, "msyn simulate: %s\n", rc == MSYN_ENOMEM ? "out of memory" : err);
    return rc == MSYN_EDIVERGED || rc == MSYN_EINVAL ? MSYN_EXIT_BAD_INPUT : MSYN_EXIT_INTERNAL;
}

// The recorded rows to --out with their column names; 0 or an exit status.
static int write_output(sim_job *j)
{
    char err[512];
    recorder *rec = &j->rec;
    char **names = malloc(sizeof(char *) * (size_t)rec->n_cols);
    char *store = malloc((size_t)rec->n_cols * 64);
    int k = 0, rc = names && store ? 0 : msyn_fail(err, sizeof err, MSYN_ENOMEM, "out of memory");
    if (!rc) {
        names[k++] = "time_s";
        for (int d = 0; d < 3; d++)
            snprintf(names[k] = store + 64 * k, 64, "%s_deg", msyn_arm_dof_names[d]), k++;
        for (int d = 0; d < 3; d++)
            snprintf(names[k] = store + 64 * k, 64, "%s_rate_dps", msyn_arm_dof_names[d]), k++;
        static const char *const what[4] = {"activation", "force_N", "fiber_length_m", "torque_Nm"};
        for (int i = 0; i < j->ps.n_muscles; i++)
            for (int w = 0; w < 4; w++)
                snprintf(names[k] = store + 64 * k, 64, "%s_%s", j->ps.names[i], what[w]), k++;
    }
    msyn_table t;
    if (!rc)
        rc = msyn_table_init(&t, 0, rec->n_cols, (const char *const *)names, NULL, NULL);
    free(names), free(store);
    if (!rc) {
        free(t.data);
        t.data = rec->data, t.n_rows = rec->rows;
        rec->data = NULL;
        rc = msyn_table_write(j->a.out, &t, 10, err, sizeof err);
        msyn_table_free(&t);
    }
    if (rc) {
        fprintf(stderr, "msyn simulate: %s\n", err);
        return MSYN_EXIT_INTERNAL;
    }
    return 0;
}

// The bodies to record: the skeleton's segments or the bench arm's links; 0 or an exit status.
static int setup_bodies(sim_job *j)
{
    static const char *const curves[6] = {"shoulder_deg", "elbow_deg", "wrist_deg",
                                          "activation_shoulder", "activation_elbow", "activation_wrist"};
    static const char *const links[3] = {"r_upper_arm", "r_forearm", "r_hand"};
    static const int act[3] = {3, 4, 5};
    recorder *r = &j->rec;
    int rc;
    for (int i = 0; i < j->ps.n_muscles; i++) {
        r->muscle_dof[i] = -1;
        for (int d = 0; d < 3; d++)
            if (!strcmp(j->ps.joints[i], msyn_arm_dof_names[d]))
                r->muscle_dof[i] = d;
    }
    if (j->skeleton) {
        rc = skeleton_bodies_init(&r->bodies, j->sr.sk, 0, NULL, 0, curves, 6, act);
        r->body = j->sr.sk->body;
    } else {
        msyn_gltf_body b[MSYN_BENCH_LINKS];
        for (int i = 0; i < MSYN_BENCH_LINKS; i++) {
            b[i] = msyn_gltf_default_body(links[i], MSYN_GLTF_CAPSULE, msyn_bench_radius[i],
                                          msyn_bench_length[i], 0);
            b[i].activation_curve = act[i];
            run_bodies_paint(b + i);
        }
        rc = run_bodies_init(&r->bodies, b, MSYN_BENCH_LINKS, curves, 6, 3);
        r->body = j->arm.body;
    }
    if (rc)
        fprintf(stderr, "msyn simulate: out of memory\n");
    return rc ? MSYN_EXIT_INTERNAL : 0;
}

// bodies.json + bodies.csv in the folder of --out, and --glb; 0 or an exit status.
static int write_bodies(sim_job *j)
{
    char dir[4096], err[512];
    snprintf(dir, sizeof dir, "%s", j->a.out);
    char *slash = strrchr(dir, '/');
    if (slash)
        *slash = 0;
    else
        snprintf(dir, sizeof dir, ".");
    int rc = run_bodies_write(&j->rec.bodies, dir, err, sizeof err);
    msyn_gltf_motion m = run_bodies_motion(&j->rec.bodies);
    if (!rc && j->a.glb)
        rc = msyn_gltf_write(&m, j->a.glb, err, sizeof err);
    if (rc)
        fprintf(stderr, "msyn simulate: %s\n", err);
    return rc ? MSYN_EXIT_INTERNAL : 0;
}

// Parse, load, build, simulate, write; the exit status.
static int simulate_main(sim_job *j, int argc, char **argv)
{
    int status = parse_args(&j->a, argc, argv);
    if (status >= 0)
        return status;
    char err[512];
    if (j->a.params) {
        if (msyn_param_set_read(j->a.params, &j->ps, err, sizeof err)) {
            fprintf(stderr, "msyn simulate: %s\n", err);
            return MSYN_EXIT_BAD_INPUT;
        }
    } else {
        msyn_arm_param_defaults(&j->ps);
    }
    if ((status = load_inputs(j)))
        return status;
    j->skeleton = !strcmp(j->a.model_name, "skeleton");
    double duration = j->a.duration >= 0 ? j->a.duration : j->times[j->in.n_rows - 1];
    if ((status = make_rig(j, duration)) || (status = make_model(j)) || (status = setup_bodies(j)))
        return status;
    set_start(j);
    if ((status = run(j, duration)) || (status = write_output(j)) || (status = write_bodies(j)))
        return status;
    return MSYN_EXIT_OK;
}

int msyn_cmd_simulate(int argc, char **argv)
{
    sim_job *j = calloc(1, sizeof *j);
    if (!j) {
        fprintf(stderr, "msyn simulate: out of memory\n");
        return MSYN_EXIT_INTERNAL;
    }
    j->a.dt = 0.001, j->a.duration = -1, j->a.rate = 100;
    int status = simulate_main(j, argc, argv);
    free_job(j);
    free(j);
    return status;
}
