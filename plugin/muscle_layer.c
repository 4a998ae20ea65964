#include "muscle_layer.h"
#include "synergy.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { STATE_ARRAYS = 9, MAX_AXES = 3 };

// One ODE joint the model drives: read once and given one torque call per step,
// with every axis that muscles act on.
struct msyn_ode_joint {
    dJointID joint;
    int type;          // dJointTypeHinge, dJointTypeUniversal or dJointTypeAMotor
    int n_axes;        // the joint's rotational axes: 1, 2 or 3
    int dof[MAX_AXES]; // the model's DOF index of each axis, -1 where no muscle acts
};

// n_muscles doubles for each of the STATE_ARRAYS arrays, then three per joint.
static size_t state_doubles(const msyn_state *s)
{
    return (size_t)(STATE_ARRAYS * s->n_muscles + 3 * s->n_joints);
}

msyn_muscle_def msyn_default_muscle_def(void)
{
    // Biceps long head of the design's table (MoBL-ARMS 4.1); joint must be set.
    return (msyn_muscle_def){
        .name = "muscle", .joint = NULL, .axis_sign = 1, .axis = 0, .f0 = 525.1, .l_opt = 0.1157,
        .l_tendon = 0.2723, .l_rest = 0.1157, .moment_arm = 0.03, .q_rest = 0.0,
        .v_max = 10.0, .curves = MSYN_CURVES_DEGROOTE2016};
}

msyn_model_def msyn_default_model_def(void)
{
    return (msyn_model_def){.muscles = NULL, .n_muscles = 0,
                            .activation = msyn_default_activation_params(),
                            .synergies = NULL, .n_synergies = 0};
}

static int positive(double x) { return isfinite(x) && x > 0.0; }

msyn_mt_params msyn_muscle_def_params(const msyn_muscle_def *d)
{
    return (msyn_mt_params){.f0 = d->f0, .l_opt = d->l_opt, .l_tendon = d->l_tendon,
                            .l_rest = d->l_rest, .moment_arm = d->moment_arm,
                            .moment_arm_slope = d->moment_arm_slope, .q_rest = d->q_rest,
                            .v_max = d->v_max, .curves = d->curves, .tables = NULL};
}

// Rotational axes msyn can drive on a joint; 0 for a type it cannot (or an
// AMotor in user mode, whose angles are whatever the host last set).
static int joint_axes(dJointID j)
{
    switch (dJointGetType(j)) {
    case dJointTypeHinge:
        return 1;
    case dJointTypeUniversal:
        return 2;
    case dJointTypeAMotor:
        return dJointGetAMotorMode(j) == dAMotorEuler ? 3 : 0;
    default:
        return 0;
    }
}

static int check_muscle(const msyn_muscle_def *m, int i, char *err, size_t n)
{
    const char *nm = m->name ? m->name : "?";
    if (!m->name || !m->name[0] || strlen(m->name) >= MSYN_NAME_MAX)
        return msyn_fail(err, n, MSYN_EINVAL, "muscle %d: name must have 1..%d characters", i,
                         MSYN_NAME_MAX - 1);
    if (!m->joint)
        return msyn_fail(err, n, MSYN_EINVAL, "muscle %s: joint is null", nm);
    int type = (int)dJointGetType(m->joint), n_axes = joint_axes(m->joint);
    if (n_axes == 0 && type == dJointTypeAMotor)
        return msyn_fail(err, n, MSYN_EINVAL,
                         "muscle %s: joint is an AMotor in user mode, whose angles ODE does not "
                         "compute; set dJointSetAMotorMode(joint, dAMotorEuler)", nm);
    if (n_axes == 0)
        return msyn_fail(err, n, MSYN_EINVAL,
                         "muscle %s: joint is not a hinge, universal or Euler-mode AMotor "
                         "(ODE joint type %d)", nm, type);
    if (!dJointGetBody(m->joint, 0) && !dJointGetBody(m->joint, 1))
        return msyn_fail(err, n, MSYN_EINVAL, "muscle %s: joint is attached to no body", nm);
    if (m->axis < 0 || m->axis >= n_axes)
        return msyn_fail(err, n, MSYN_EINVAL, "muscle %s: axis %d is outside 0..%d for a %s joint",
                         nm, m->axis, n_axes - 1,
                         type == dJointTypeHinge ? "hinge" : type == dJointTypeUniversal ? "universal"
                                                                                        : "AMotor");
    if (m->axis_sign != 1 && m->axis_sign != -1)
        return msyn_fail(err, n, MSYN_EINVAL, "muscle %s: axis_sign %d is not +1 or -1", nm,
                         m->axis_sign);
    msyn_mt_params p = msyn_muscle_def_params(m);
    return msyn_mt_params_check(&p, nm, err, n);
}

static int check_def(const msyn_model_def *d, char *err, size_t n)
{
    if (!d || d->n_muscles <= 0 || !d->muscles)
        return msyn_fail(err, n, MSYN_EINVAL, "model: needs at least one muscle");
    const msyn_activation_params *a = &d->activation;
    if (!positive(a->tau_ne) || !positive(a->tau_act) || !positive(a->tau_deact))
        return msyn_fail(err, n, MSYN_EINVAL,
                         "activation: tau_ne, tau_act, tau_deact must be finite and > 0 "
                         "(got %g, %g, %g)", a->tau_ne, a->tau_act, a->tau_deact);
    for (int i = 0; i < d->n_muscles; i++) {
        int rc = check_muscle(&d->muscles[i], i, err, n);
        if (rc)
            return rc;
        for (int j = 0; j < i; j++)
            if (strcmp(d->muscles[i].name, d->muscles[j].name) == 0)
                return msyn_fail(err, n, MSYN_EINVAL, "muscle %s: name used twice", d->muscles[i].name);
    }
    if (d->n_synergies < 0 || (d->n_synergies > 0 && !d->synergies))
        return msyn_fail(err, n, MSYN_EINVAL, "synergies: %d columns but no matrix", d->n_synergies);
    for (int i = 0; i < d->n_muscles * d->n_synergies; i++)
        if (!isfinite(d->synergies[i]) || d->synergies[i] < 0.0)
            return msyn_fail(err, n, MSYN_EINVAL, "synergies: W[%d][%d] = %g must be finite and >= 0",
                             i / d->n_synergies, i % d->n_synergies, d->synergies[i]);
    return 0;
}

msyn_model *msyn_model_create(const msyn_model_def *def, char *err, size_t err_len)
{
    if (check_def(def, err, err_len))
        return NULL;
    int n = def->n_muscles, k = def->n_synergies;
    msyn_model *m = calloc(1, sizeof *m);
    if (!m)
        return NULL;
    m->n_muscles = n;
    m->n_synergies = k;
    m->name = calloc((size_t)n, sizeof *m->name);
    m->joint = calloc((size_t)n, sizeof *m->joint);
    m->axis_sign = calloc((size_t)n, sizeof *m->axis_sign);
    m->axis = calloc((size_t)n, sizeof *m->axis);
    m->params = calloc((size_t)n, sizeof *m->params);
    m->W = k ? malloc(sizeof(double) * (size_t)(n * k)) : NULL;
    m->joints = calloc((size_t)n, sizeof *m->joints);
    m->joint_axis = calloc((size_t)n, sizeof *m->joint_axis);
    m->muscle_joint = calloc((size_t)n, sizeof *m->muscle_joint);
    m->ode_joints_ = calloc((size_t)n, sizeof *m->ode_joints_);
    if (!m->name || !m->joint || !m->axis_sign || !m->axis || !m->params || (k && !m->W) ||
        !m->joints || !m->joint_axis || !m->muscle_joint || !m->ode_joints_ ||
        msyn_curve_tables_build(&m->tables)) {
        msyn_model_destroy(m);
        msyn_fail(err, err_len, MSYN_ENOMEM, "model: out of memory");
        return NULL;
    }
    m->activation = def->activation;
    for (int i = 0; i < n; i++) {
        const msyn_muscle_def *d = &def->muscles[i];
        strcpy(m->name[i], d->name);
        m->joint[i] = d->joint;
        m->axis_sign[i] = d->axis_sign;
        m->axis[i] = d->axis;
        m->params[i] = msyn_muscle_def_params(d);
        m->params[i].tables = &m->tables;
        // several muscles per DOF and several DOF per joint: read each joint
        // once per step, add its axes' net torques in one call
        int j = 0;
        while (j < m->n_joints && !(m->joints[j] == d->joint && m->joint_axis[j] == d->axis))
            j++;
        if (j == m->n_joints) {
            m->joints[j] = d->joint;
            m->joint_axis[j] = d->axis;
            m->n_joints++;
            int g = 0;
            while (g < m->n_ode_joints_ && m->ode_joints_[g].joint != d->joint)
                g++;
            struct msyn_ode_joint *o = &m->ode_joints_[g];
            if (g == m->n_ode_joints_) {
                m->n_ode_joints_++;
                *o = (struct msyn_ode_joint){.joint = d->joint, .type = dJointGetType(d->joint),
                                             .n_axes = joint_axes(d->joint), .dof = {-1, -1, -1}};
            }
            o->dof[d->axis] = j;
        }
        m->muscle_joint[i] = j;
    }
    if (k)
        memcpy(m->W, def->synergies, sizeof(double) * (size_t)(n * k));
    return m;
}

void msyn_model_destroy(msyn_model *m)
{
    if (!m)
        return;
    free(m->name);
    free(m->joint);
    free(m->axis_sign);
    free(m->axis);
    free(m->params);
    free(m->W);
    free(m->joints);
    free(m->joint_axis);
    free(m->muscle_joint);
    free(m->ode_joints_);
    msyn_curve_tables_free(&m->tables);
    free(m);
}

int msyn_model_set_params(msyn_model *m, int i, const msyn_mt_params *p, char *err, size_t n)
{
    if (i < 0 || i >= m->n_muscles)
        return msyn_fail(err, n, MSYN_EINVAL, "muscle index %d out of range", i);
    int rc = msyn_mt_params_check(p, m->name[i], err, n);
    if (rc)
        return rc;
    m->params[i] = *p;
    m->params[i].tables = &m->tables;
    return 0;
}

int msyn_model_find_muscle(const msyn_model *m, const char *name)
{
    for (int i = 0; name && i < m->n_muscles; i++)
        if (strcmp(m->name[i], name) == 0)
            return i;
    return -1;
}

msyn_state *msyn_state_create(const msyn_model *model)
{
    msyn_state *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    int n = model->n_muscles;
    s->n_muscles = n;
    s->n_joints = model->n_joints;
    s->buf_ = calloc(state_doubles(s), sizeof(double));
    if (!s->buf_) {
        free(s);
        return NULL;
    }
    double **arr[STATE_ARRAYS] = {&s->input, &s->neural, &s->activation, &s->q, &s->qdot,
                                  &s->fiber_length, &s->fiber_velocity, &s->force, &s->torque};
    for (int i = 0; i < STATE_ARRAYS; i++)
        *arr[i] = s->buf_ + i * n;
    s->joint_angle = s->buf_ + STATE_ARRAYS * n;
    s->joint_rate = s->joint_angle + s->n_joints;
    s->joint_torque = s->joint_rate + s->n_joints;
    return s;
}

void msyn_state_reset(msyn_state *s)
{
    memset(s->buf_, 0, sizeof(double) * state_doubles(s));
    s->time = 0.0;
    s->mode = MSYN_INPUT_ACTIVATION;
    s->factors.dt = 0.0;
}

void msyn_state_copy(msyn_state *dst, const msyn_state *src)
{
    memcpy(dst->buf_, src->buf_, sizeof(double) * state_doubles(src));
    dst->time = src->time;
    dst->mode = src->mode;
    dst->factors = src->factors;
}

void msyn_state_destroy(msyn_state *s)
{
    if (!s)
        return;
    free(s->buf_);
    free(s);
}

static double clip01(double x) { return x > 0.0 ? (x < 1.0 ? x : 1.0) : 0.0; } // NaN -> 0

void msyn_set_activations(msyn_state *s, const double *a)
{
    s->mode = MSYN_INPUT_ACTIVATION;
    for (int i = 0; i < s->n_muscles; i++)
        s->input[i] = s->activation[i] = s->neural[i] = clip01(a[i]);
}

void msyn_set_excitations(msyn_state *s, const double *u)
{
    s->mode = MSYN_INPUT_EXCITATION;
    for (int i = 0; i < s->n_muscles; i++)
        s->input[i] = clip01(u[i]);
}

int msyn_set_synergy_coeffs(const msyn_model *m, msyn_state *s, const double *c,
                            msyn_input_mode mode)
{
    if (!m->W || !c)
        return MSYN_EINVAL;
    msyn_synergy_map(m->W, m->n_muscles, m->n_synergies, c, s->input);
    if (mode == MSYN_INPUT_ACTIVATION)
        msyn_set_activations(s, s->input);
    else
        s->mode = MSYN_INPUT_EXCITATION;
    return 0;
}

// cos of the AMotor's middle Euler angle, from its current axes: ODE reports
// axis 0 as a1 x a2 and axis 2 as a0 x a1 (a_i the Euler axes), so a0 = a1 x
// (a0 x a1) and a0 . (a1 x a2) = |a2 x a0| = cos(angle 1).
static double amotor_cos_middle(dJointID j)
{
    dVector3 d0, a1, d2, a0;
    dJointGetAMotorAxis(j, 0, d0);
    dJointGetAMotorAxis(j, 1, a1);
    dJointGetAMotorAxis(j, 2, d2);
    dCalcVectorCross3(a0, a1, d2);
    return dCalcVectorDot3(d0, a0);
}

// Angle and rate of every driven axis of one ODE joint into the DOF arrays,
// and its net torque back to 0.
static void read_joint(const struct msyn_ode_joint *o, double *angle, double *rate,
                       double *torque)
{
    dJointID j = o->joint;
    const int *dof = o->dof;
    for (int a = 0; a < o->n_axes; a++)
        if (dof[a] >= 0)
            torque[dof[a]] = 0.0;
    switch (o->type) {
    case dJointTypeHinge:
        angle[dof[0]] = dJointGetHingeAngle(j);
        rate[dof[0]] = dJointGetHingeAngleRate(j);
        break;
    case dJointTypeUniversal:
        if (dof[0] >= 0) {
            angle[dof[0]] = dJointGetUniversalAngle1(j);
            rate[dof[0]] = dJointGetUniversalAngle1Rate(j);
        }
        if (dof[1] >= 0) {
            angle[dof[1]] = dJointGetUniversalAngle2(j);
            rate[dof[1]] = dJointGetUniversalAngle2Rate(j);
        }
        break;
    default: { // Euler-mode AMotor
        double c = dof[0] >= 0 || dof[2] >= 0 ? amotor_cos_middle(j) : 1.0;
        for (int a = 0; a < MAX_AXES; a++)
            if (dof[a] >= 0) {
                angle[dof[a]] = dJointGetAMotorAngle(j, a);
                rate[dof[a]] = dJointGetAMotorAngleRate(j, a) / (a == 1 ? 1.0 : c);
            }
    }
    }
}

// The net torques of one ODE joint's axes in its one torque call.
static void add_joint_torques(const struct msyn_ode_joint *o, const double *torque)
{
    double t[MAX_AXES] = {0.0, 0.0, 0.0};
    for (int a = 0; a < o->n_axes; a++)
        if (o->dof[a] >= 0)
            t[a] = torque[o->dof[a]];
    switch (o->type) {
    case dJointTypeHinge:
        dJointAddHingeTorque(o->joint, t[0]);
        break;
    case dJointTypeUniversal:
        dJointAddUniversalTorques(o->joint, t[0], t[1]);
        break;
    default:
        dJointAddAMotorTorques(o->joint, t[0], t[1], t[2]);
    }
}

int msyn_apply(const msyn_model *m, msyn_state *s, double dt)
{
    int n = m->n_muscles, ng = m->n_ode_joints_;
    for (int g = 0; g < ng; g++)
        read_joint(&m->ode_joints_[g], s->joint_angle, s->joint_rate, s->joint_torque);
    // msyn_mt_evaluate for every muscle, in three passes of the same
    // operations: short independent iterations that the CPU overlaps, where one
    // long chain per muscle (angle -> length -> division -> curve look-up ->
    // force -> torque) would keep it waiting. The state's arrays are disjoint
    // slices of one block, so restrict is true.
    const msyn_mt_params *restrict p = m->params;
    const int *restrict dof = m->muscle_joint, *restrict sign = m->axis_sign;
    const double *restrict angle = s->joint_angle, *restrict rate = s->joint_rate,
                           *restrict act = s->activation;
    double *restrict q = s->q, *restrict qd = s->qdot, *restrict l_m = s->fiber_length,
                     *restrict dl_m = s->fiber_velocity, *restrict force = s->force,
                     *restrict torque = s->torque, *restrict net = s->joint_torque;
    for (int i = 0; i < n; i++) { // eqs. 3-7: DOF angle, fibre length and velocity
        double sg = sign[i];
        q[i] = sg * angle[dof[i]];
        qd[i] = sg * rate[dof[i]];
        l_m[i] = msyn_fiber_length(&p[i], q[i]);
        dl_m[i] = msyn_fiber_velocity(&p[i], q[i], qd[i]);
    }
    for (int i = 0; i < n; i++) // eq. 9
        force[i] = msyn_muscle_force(&p[i], act[i], l_m[i], dl_m[i]);
    for (int i = 0; i < n; i++) { // eq. 8
        torque[i] = force[i] * msyn_moment_arm(&p[i], q[i]);
        if (!isfinite(torque[i]))
            return MSYN_EDIVERGED;
        net[dof[i]] += sign[i] * torque[i];
    }
    for (int g = 0; g < ng; g++)
        add_joint_torques(&m->ode_joints_[g], s->joint_torque);
    if (s->mode == MSYN_INPUT_EXCITATION) {
        if (s->factors.dt != dt) // a fixed step costs its exp() calls once
            s->factors = msyn_activation_factors(&m->activation, dt);
        for (int i = 0; i < n; i++)
            msyn_activation_step_with(&m->activation, &s->factors, s->input[i], &s->neural[i],
                                      &s->activation[i]);
    }
    s->time += dt;
    return 0;
}
