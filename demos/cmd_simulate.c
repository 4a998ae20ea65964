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
            "         --out traj.csv\n\n"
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
            "                       per muscle activation, force (N), fibre length (m), torque (N m)\n");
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
} recorder;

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
    return 0;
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

int msyn_cmd_simulate(int argc, char **argv)
{
    const char *model_name = NULL, *params = NULL, *acts = NULL, *excs = NULL, *syn = NULL,
               *coeffs = NULL, *out = NULL;
    double dt = 0.001, duration = -1, rate = 100, q0deg[3] = {0, 0, 0};
    int hold = 0, locked[3] = {0, 0, 0};
    const char *kin_csv = NULL, *bvh = NULL;
    static const struct option opts[] = {
        {"lock", required_argument, 0, 'L'},        {"kinematics", required_argument, 0, 'k'},
        {"bvh", required_argument, 0, 'b'},
        {"model", required_argument, 0, 'm'},       {"params", required_argument, 0, 'p'},
        {"activations", required_argument, 0, 'a'}, {"excitations", required_argument, 0, 'e'},
        {"synergies", required_argument, 0, 'w'},   {"coeffs", required_argument, 0, 'c'},
        {"dt", required_argument, 0, 't'},          {"duration", required_argument, 0, 'd'},
        {"q0", required_argument, 0, 'q'},          {"rate", required_argument, 0, 'r'},
        {"hold", no_argument, 0, 'H'},              {"out", required_argument, 0, 'o'},
        {"help", no_argument, 0, 'h'},              {0, 0, 0, 0}};
    optind = 1;
    for (int c; (c = getopt_long(argc, argv, "h", opts, NULL)) != -1;) {
        switch (c) {
        case 'm': model_name = optarg; break;
        case 'p': params = optarg; break;
        case 'a': acts = optarg; break;
        case 'e': excs = optarg; break;
        case 'w': syn = optarg; break;
        case 'c': coeffs = optarg; break;
        case 'o': out = optarg; break;
        case 'H': hold = 1; break;
        case 'k': kin_csv = optarg; break;
        case 'b': bvh = optarg; break;
        case 'L':
            if (parse_lock(optarg, locked))
                return MSYN_EXIT_BAD_INPUT;
            break;
        case 't':
            if (msyn_cli_double("simulate", "dt", optarg, &dt))
                return MSYN_EXIT_BAD_INPUT;
            break;
        case 'd':
            if (msyn_cli_double("simulate", "duration", optarg, &duration))
                return MSYN_EXIT_BAD_INPUT;
            break;
        case 'r':
            if (msyn_cli_double("simulate", "rate", optarg, &rate))
                return MSYN_EXIT_BAD_INPUT;
            break;
        case 'q':
            if (parse_q0(optarg, q0deg)) {
                fprintf(stderr, "msyn simulate: --q0: '%s' is not three numbers S,E,W\n", optarg);
                return MSYN_EXIT_BAD_INPUT;
            }
            break;
        case 'h': help(stdout); return MSYN_EXIT_OK;
        default: help(stderr); return MSYN_EXIT_BAD_INPUT;
        }
    }
    const char *bad = NULL;
    if (optind < argc)
        bad = "unexpected argument";
    else if (!model_name)
        bad = "--model is required";
    else if (strcmp(model_name, "arm") != 0 && strcmp(model_name, "skeleton") != 0)
        bad = "--model must be 'arm' or 'skeleton'";
    else if ((kin_csv || bvh) && strcmp(model_name, "skeleton") != 0)
        bad = "--kinematics and --bvh drive the skeleton's other DOF: they need --model skeleton";
    else if (kin_csv && bvh)
        bad = "give --kinematics or --bvh, not both";
    else if (!out)
        bad = "--out is required";
    else if (!!acts + !!excs + !!(syn || coeffs) != 1)
        bad = "give exactly one of --activations, --excitations, --synergies with --coeffs";
    else if (!!syn != !!coeffs)
        bad = "--synergies and --coeffs go together";
    else if (!(dt > 0))
        bad = "--dt must be > 0";
    else if (!(rate > 0) || rate * dt > 1.0 + 1e-9)
        bad = "--rate must be > 0 and at most 1/dt";
    if (bad) {
        fprintf(stderr, "msyn simulate: %s%s%s\n", bad, optind < argc ? ": " : "",
                optind < argc ? argv[optind] : "");
        return MSYN_EXIT_BAD_INPUT;
    }
    char err[512];
    static msyn_param_set ps;
    if (params) {
        if (msyn_param_set_read(params, &ps, err, sizeof err)) {
            fprintf(stderr, "msyn simulate: %s\n", err);
            return MSYN_EXIT_BAD_INPUT;
        }
    } else {
        msyn_arm_param_defaults(&ps);
    }

    // inputs
    const char *in_path = acts ? acts : excs ? excs : coeffs;
    msyn_table in = {0}, wt = {0};
    double *values = NULL, *W = NULL;
    int status = MSYN_EXIT_BAD_INPUT, n_ch = ps.n_muscles;
    if (msyn_table_read(in_path, 0, &in, err, sizeof err) ||
        msyn_table_check_time(&in, in_path, 1, err, sizeof err)) {
        fprintf(stderr, "msyn simulate: %s\n", err);
        goto done;
    }
    if (syn) {
        if (msyn_table_read(syn, 1, &wt, err, sizeof err)) {
            fprintf(stderr, "msyn simulate: %s\n", err);
            goto done;
        }
        n_ch = wt.n_cols;
        if (in.n_cols - 1 != n_ch) {
            fprintf(stderr, "msyn simulate: %s has %d coefficient columns, %s has %d synergies\n",
                    coeffs, in.n_cols - 1, syn, n_ch);
            goto done;
        }
        W = malloc(sizeof(double) * (size_t)ps.n_muscles * (size_t)n_ch);
    }
    values = malloc(sizeof(double) * (size_t)in.n_rows * (size_t)n_ch);
    double *times = malloc(sizeof(double) * (size_t)in.n_rows);
    if (!values || !times || (syn && !W)) {
        free(times);
        status = MSYN_EXIT_INTERNAL;
        goto done;
    }
    for (int r = 0; r < in.n_rows; r++)
        times[r] = in.data[(size_t)r * (size_t)in.n_cols];
    if (syn) {
        if (synergy_rows(&wt, syn, &ps, W)) {
            free(times);
            goto done;
        }
        for (int r = 0; r < in.n_rows; r++)
            for (int c = 0; c < n_ch; c++) {
                double v = in.data[(size_t)r * (size_t)in.n_cols + (size_t)c + 1];
                if (v < 0) {
                    fprintf(stderr, "msyn simulate: %s:%d:%d (%s): coefficient %g is negative\n",
                            coeffs, msyn_table_line(&in, r), c + 2, in.names[c + 1], v);
                    free(times);
                    goto done;
                }
                values[(size_t)r * (size_t)n_ch + (size_t)c] = v;
            }
    } else if (muscle_columns(&in, in_path, &ps, 0.0, 1.0, values)) {
        free(times);
        goto done;
    }

    // the rig: the bench arm, or the skeleton with its other DOF kinematic
    int skeleton = !strcmp(model_name, "skeleton");
    double sim_duration = duration >= 0 ? duration : times[in.n_rows - 1];
    msyn_bench_arm arm = {0};
    static skeleton_rig sr;
    memset(&sr, 0, sizeof sr);
    dJointID hinge[3];
    dWorldID world;
    if (skeleton) {
        sr.sk = msyn_skeleton_create_default(1.86, 72.0, 0, err, sizeof err);
        if (!sr.sk) {
            fprintf(stderr, "msyn simulate: %s\n", err);
            free(times);
            status = MSYN_EXIT_INTERNAL;
            goto done;
        }
        const char *dyn[4] = {msyn_skeleton_flexion_dofs[0], msyn_skeleton_flexion_dofs[1],
                              msyn_skeleton_flexion_dofs[2], NULL};
        msyn_skeleton_set_all_kinematic_except(sr.sk, dyn);
        for (int k = 0; k < 3; k++)
            hinge[k] = msyn_skeleton_hinge(sr.sk, msyn_skeleton_flexion_dofs[k]);
        world = sr.sk->world;
        sr.q = calloc((size_t)sr.sk->n_dof, sizeof(double));
        sr.qd = calloc((size_t)sr.sk->n_dof, sizeof(double));
        if ((kin_csv || bvh) &&
            (status = msyn_kinematics_load("simulate", kin_csv, bvh, sr.sk, 0.0, sim_duration, dt, 0,
                                           &sr.kin)) != 0) {
            free(times);
            msyn_skeleton_destroy(sr.sk);
            free(sr.q), free(sr.qd);
            goto done;
        }
        status = MSYN_EXIT_BAD_INPUT;
    } else {
        if (msyn_bench_arm_create(&arm)) {
            free(times);
            status = MSYN_EXIT_INTERNAL;
            goto done;
        }
        memcpy(hinge, arm.joint, sizeof hinge);
        world = arm.world;
    }
    msyn_model *model = NULL;
    msyn_state *st = NULL;
    recorder rec = {0};
    for (int k = 0; k < 3; k++) {
        double lo = dJointGetHingeParam(hinge[k], dParamLoStop) * 180 / M_PI;
        double hi = dJointGetHingeParam(hinge[k], dParamHiStop) * 180 / M_PI;
        if (q0deg[k] < lo - 1e-9 || q0deg[k] > hi + 1e-9) {
            fprintf(stderr, "msyn simulate: --q0: %s %g deg is outside the joint's range [%g, %g]\n",
                    msyn_arm_dof_names[k], q0deg[k], lo, hi);
            goto sim_done;
        }
    }
    if (msyn_param_set_bind(&ps, msyn_arm_dof_names, hinge, 3, err, sizeof err)) {
        fprintf(stderr, "msyn simulate: %s: %s\n", params ? params : "defaults", err);
        goto sim_done;
    }
    msyn_model_def md = msyn_param_set_model_def(&ps);
    md.synergies = W;
    md.n_synergies = syn ? n_ch : 0;
    model = msyn_model_create(&md, err, sizeof err);
    if (!model) {
        fprintf(stderr, "msyn simulate: %s\n", err);
        goto sim_done;
    }
    st = msyn_state_create(model);
    double q0[3];
    for (int k = 0; k < 3; k++)
        q0[k] = q0deg[k] * M_PI / 180.0;
    if (skeleton) {
        skeleton_targets(&sr, 0.0);
        for (int k = 0; k < 3; k++)
            sr.q[msyn_skeleton_find_dof(sr.sk, msyn_skeleton_flexion_dofs[k])] = q0[k],
            sr.qd[msyn_skeleton_find_dof(sr.sk, msyn_skeleton_flexion_dofs[k])] = 0.0;
        msyn_skeleton_set_pose(sr.sk, sr.q, sr.qd);
    } else {
        msyn_bench_arm_set_pose(&arm, q0, NULL);
    }
    for (int k = 0; k < 3; k++)
        if (locked[k]) {
            dJointSetHingeParam(hinge[k], dParamLoStop, q0[k]);
            dJointSetHingeParam(hinge[k], dParamHiStop, q0[k]);
        }
    msyn_rig rig = {.world = world, .n_dofs = 3, .before_step = skeleton ? skeleton_step : NULL,
                    .ctx = &sr};
    for (int k = 0; k < 3; k++)
        rig.dof[k] = hinge[k], rig.dof_name[k] = msyn_arm_dof_names[k];
    msyn_signal sig = {.n_samples = in.n_rows, .n_channels = n_ch, .time = times, .value = values,
                       .hold = hold};
    msyn_sim_options o = msyn_default_sim_options();
    o.dt = dt;
    o.rate = rate;
    o.duration = sim_duration;
    o.drive = acts ? MSYN_DRIVE_ACTIVATIONS : excs ? MSYN_DRIVE_EXCITATIONS : MSYN_DRIVE_SYNERGIES;
    rec.n_cols = 1 + 2 * rig.n_dofs + 4 * ps.n_muscles;
    int rc = msyn_simulate(model, st, &rig, &sig, &o, record, &rec, err, sizeof err);
    if (rc) {
        fprintf(stderr, "msyn simulate: %s\n", rc == MSYN_ENOMEM ? "out of memory" : err);
        status = rc == MSYN_EDIVERGED || rc == MSYN_EINVAL ? MSYN_EXIT_BAD_INPUT : MSYN_EXIT_INTERNAL;
        goto sim_done;
    }
    {
        char **names = malloc(sizeof(char *) * (size_t)rec.n_cols);
        char *store = malloc((size_t)rec.n_cols * 64);
        int k = 0;
        names[k++] = "time_s";
        for (int d = 0; d < 3; d++)
            snprintf(names[k] = store + 64 * k, 64, "%s_deg", msyn_arm_dof_names[d]), k++;
        for (int d = 0; d < 3; d++)
            snprintf(names[k] = store + 64 * k, 64, "%s_rate_dps", msyn_arm_dof_names[d]), k++;
        static const char *const what[4] = {"activation", "force_N", "fiber_length_m", "torque_Nm"};
        for (int i = 0; i < ps.n_muscles; i++)
            for (int w = 0; w < 4; w++)
                snprintf(names[k] = store + 64 * k, 64, "%s_%s", ps.names[i], what[w]), k++;
        msyn_table t;
        rc = msyn_table_init(&t, 0, rec.n_cols, (const char *const *)names, NULL, NULL);
        free(names);
        free(store);
        if (!rc) {
            free(t.data);
            t.data = rec.data, t.n_rows = rec.rows;
            rec.data = NULL;
            rc = msyn_table_write(out, &t, 10, err, sizeof err);
            msyn_table_free(&t);
        }
        if (rc) {
            fprintf(stderr, "msyn simulate: %s\n", err);
            status = MSYN_EXIT_INTERNAL;
            goto sim_done;
        }
        status = MSYN_EXIT_OK;
    }
sim_done:
    free(rec.data);
    free(times);
    msyn_state_destroy(st);
    msyn_model_destroy(model);
    if (skeleton) {
        msyn_skeleton_destroy(sr.sk);
        msyn_kinematics_free(&sr.kin);
        free(sr.q), free(sr.qd);
    } else {
        msyn_bench_arm_destroy(&arm);
    }
done:
    free(values);
    free(W);
    msyn_table_free(&in);
    msyn_table_free(&wt);
    return status;
}
