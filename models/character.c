#include "character.h"
#include "arm_muscles.h"
#include "kinematic_drive.h"
#include "ode_world.h"
#include "rotation.h"
#include "skeleton_table.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

msyn_character_def msyn_default_character_def(void)
{
    msyn_character_def d;
    memset(&d, 0, sizeof d);
    d.up[2] = 1.0;
    d.stature = 1.86;
    d.mass = 72.0;
    d.dt = 0.002;
    d.predictive_stops = 1;
    d.ball = msyn_default_ball_def();
    return d;
}

// The character's frame in the world: columns forward, left, up.
static int frame_of(const msyn_character_def *d, double R[9], char *err, size_t n)
{
    const double *u = d->up;
    int axis = -1;
    for (int k = 1; k < 3; k++)
        if (fabs(fabs(u[k]) - 1.0) < 1e-12 && u[0] == 0.0 && u[3 - k] == 0.0)
            axis = k;
    if (axis < 0)
        return msyn_fail(err, n, MSYN_EINVAL,
                         "character: up (%g, %g, %g) must be +z, -z, +y or -y", u[0], u[1], u[2]);
    if (!isfinite(d->heading))
        return msyn_fail(err, n, MSYN_EINVAL, "character: heading is not finite");
    double rh[9], base[9], x[3] = {1, 0, 0}, left[3] = {u[1] * x[2] - u[2] * x[1],
                                                       u[2] * x[0] - u[0] * x[2],
                                                       u[0] * x[1] - u[1] * x[0]};
    msyn_rot_from_columns(x, left, u, base);
    msyn_rot_axis_angle(u, d->heading, rh);
    msyn_rot_mul(rh, base, R);
    return 0;
}

static int check_world(const msyn_character_def *d, char *err, size_t n)
{
    if (!d->world)
        return msyn_fail(err, n, MSYN_EINVAL, "character: world is null");
    dVector3 g;
    dWorldGetGravity(d->world, g);
    double gn = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    double down = -(g[0] * d->up[0] + g[1] * d->up[1] + g[2] * d->up[2]);
    if (!(gn > 0.0) || !(fabs(down - gn) <= 1e-9 * gn))
        return msyn_fail(err, n, MSYN_EINVAL,
                         "character: the world's gravity (%g, %g, %g) does not point along -up "
                         "(%g, %g, %g)", g[0], g[1], g[2], -d->up[0], -d->up[1], -d->up[2]);
    for (int k = 0; k < 3; k++)
        if (!isfinite(d->position[k]))
            return msyn_fail(err, n, MSYN_EINVAL, "character: position is not finite");
    return 0;
}

static int check_motion(const msyn_character_def *d, char *err, size_t n)
{
    if (!d->params || !d->W || !d->C || !d->target_time || !d->target)
        return msyn_fail(err, n, MSYN_EINVAL,
                         "character: params, W, C, target_time and target are needed");
    if (d->n_synergies < 1 || d->n_synergies > MSYN_CHARACTER_MAX_SYNERGIES)
        return msyn_fail(err, n, MSYN_EINVAL, "character: n_synergies %d not in 1..%d",
                         d->n_synergies, MSYN_CHARACTER_MAX_SYNERGIES);
    if (d->hold_ball && !d->space)
        return msyn_fail(err, n, MSYN_EINVAL, "character: hold_ball needs the host's space");
    if (d->n_target < 2)
        return msyn_fail(err, n, MSYN_EINVAL, "character: n_target %d, at least 2", d->n_target);
    double period = d->target_time[1] - d->target_time[0];
    long steps = d->dt > 0 && period > 0 ? lround(period / d->dt) : 0;
    if (steps < 1 || fabs(steps * d->dt - period) > 1e-9 * period)
        return msyn_fail(err, n, MSYN_EINVAL,
                         "character: dt %g s does not divide the control period %g s", d->dt,
                         period);
    if (d->kinematics && d->kinematics->n_channels != MSYN_SKEL_DOF)
        return msyn_fail(err, n, MSYN_EINVAL,
                         "character: kinematics has %d channels, the skeleton %d DOF",
                         d->kinematics->n_channels, MSYN_SKEL_DOF);
    for (long i = 0; i < (long)d->n_target * d->n_synergies; i++)
        if (!(d->C[i] >= 0.0 && d->C[i] <= 1.0))
            return msyn_fail(err, n, MSYN_EINVAL, "character: C row %ld column %ld = %g not in [0, 1]",
                             i / d->n_synergies, i % d->n_synergies, d->C[i]);
    return 0;
}

void msyn_character_destroy(msyn_character *c)
{
    if (!c)
        return;
    if (c->has_ball)
        msyn_ball_destroy(&c->ball);
    msyn_throw_sim_free(&c->sim);
    msyn_state_destroy(c->state);
    msyn_model_destroy(c->model);
    msyn_skeleton_destroy(c->skeleton); // bodies, joints, geoms; the host's world stays
    free(c->C), free(c->target_time), free(c->target), free(c->W);
    free(c);
}

// Skeleton in the host's world at the spawn transform, geoms hit only by balls.
static int make_skeleton(msyn_character *c, const msyn_character_def *d, char *err, size_t n)
{
    msyn_body_spec rows[MSYN_SKEL_BODIES];
    msyn_skeleton_dims dims = msyn_skeleton_dims_dumas(d->stature);
    int rc = msyn_skeleton_table(&dims, d->mass, rows, err, n);
    if (rc)
        return rc;
    msyn_skeleton_def sd = msyn_default_skeleton_def();
    sd.bodies = rows;
    sd.n_bodies = MSYN_SKEL_BODIES;
    sd.world = d->world;
    sd.space = d->space;
    sd.stepper = d->stepper;
    sd.predictive_stops = d->predictive_stops;
    if ((rc = frame_of(d, sd.frame_rotation, err, n)))
        return rc;
    // the motion's first root position (frame x, y) stands over the spawn point
    double x0[3] = {0, 0, 0};
    if (d->kinematics && d->kinematics->n_samples > 0) {
        double *q = malloc(sizeof(double) * (size_t)d->kinematics->n_channels);
        if (!q)
            return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
        int cursor = 0;
        msyn_signal_at(d->kinematics, d->target_time[0], q, &cursor);
        x0[0] = q[0], x0[1] = q[1];
        free(q);
    }
    double rx[3];
    msyn_rot_apply(sd.frame_rotation, x0, rx);
    for (int k = 0; k < 3; k++)
        sd.frame_origin[k] = d->position[k] - rx[k];
    c->skeleton = msyn_skeleton_create(&sd, err, n);
    if (!c->skeleton)
        return MSYN_EINVAL;
    for (int b = 0; c->skeleton->geom && b < c->skeleton->n_bodies; b++) {
        dGeomSetCategoryBits(c->skeleton->geom[b], MSYN_CATEGORY_CHARACTER);
        dGeomSetCollideBits(c->skeleton->geom[b], MSYN_CATEGORY_BALL);
        dGeomSetData(c->skeleton->geom[b], c);
    }
    return 0;
}

// Model of the muscles on the three flexion hinges, and the throw simulation.
static int make_motion(msyn_character *c, const msyn_character_def *d, char *err, size_t n)
{
    int nt = d->n_target, N = d->n_synergies, nm = d->params->n_muscles;
    c->n_target = nt, c->n_synergies = N;
    c->C = malloc(sizeof(double) * (size_t)nt * N);
    c->target_time = malloc(sizeof(double) * (size_t)nt);
    c->target = malloc(sizeof(double) * 3 * (size_t)nt);
    c->W = malloc(sizeof(double) * (size_t)nm * N);
    if (!c->C || !c->target_time || !c->target || !c->W)
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    memcpy(c->C, d->C, sizeof(double) * (size_t)nt * N);
    memcpy(c->target_time, d->target_time, sizeof(double) * (size_t)nt);
    memcpy(c->target, d->target, sizeof(double) * 3 * (size_t)nt);
    memcpy(c->W, d->W, sizeof(double) * (size_t)nm * N);
    dJointID flex[3];
    msyn_throw_def td = {.skeleton = c->skeleton, .kinematics = d->kinematics,
                         .kinematics_rate = d->kinematics_rate, .target_time = c->target_time,
                         .target = c->target, .n_target = nt, .dt = d->dt};
    for (int j = 0; j < 3; j++) {
        flex[j] = msyn_skeleton_hinge(c->skeleton, msyn_skeleton_flexion_dofs[j]);
        td.flexion_dof[j] = msyn_skeleton_find_dof(c->skeleton, msyn_skeleton_flexion_dofs[j]);
    }
    msyn_param_set_copy(&c->params, d->params);
    int rc = msyn_param_set_bind(&c->params, msyn_arm_dof_names, flex, 3, err, n);
    if (rc)
        return rc;
    msyn_model_def md = msyn_param_set_model_def(&c->params);
    md.synergies = c->W;
    md.n_synergies = N;
    if (!(c->model = msyn_model_create(&md, err, n)))
        return MSYN_EINVAL;
    if (!(c->state = msyn_state_create(c->model)))
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    if ((rc = msyn_throw_sim_init(&c->sim, &td, c->model, err, n)))
        return rc;
    msyn_throw_sim_reset(&c->sim, c->model, c->state, c->C, MSYN_INPUT_EXCITATION);
    return 0;
}

static int make_ball(msyn_character *c, const msyn_character_def *d, char *err, size_t n)
{
    c->hand = msyn_skeleton_find_body(c->skeleton, "r_hand");
    msyn_ball_def bd = d->ball;
    bd.space = d->space;
    bd.owner = c;
    memcpy(bd.frame_rotation, c->skeleton->frame_rotation, sizeof bd.frame_rotation);
    memcpy(bd.frame_origin, c->skeleton->frame_origin, sizeof bd.frame_origin);
    int rc = msyn_ball_create(&c->ball, d->world, c->skeleton->body[c->hand], &bd, err, n);
    if (!rc)
        c->has_ball = 1;
    return rc;
}

msyn_character *msyn_character_create(const msyn_character_def *d, char *err, size_t n)
{
    if (!d)
        return msyn_fail(err, n, MSYN_EINVAL, "character: no definition"), NULL;
    double R[9];
    if (frame_of(d, R, err, n) || check_world(d, err, n) || check_motion(d, err, n))
        return NULL;
    msyn_character *c = calloc(1, sizeof *c);
    if (!c)
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory"), NULL;
    if (make_skeleton(c, d, err, n) || make_motion(c, d, err, n) ||
        (d->hold_ball && make_ball(c, d, err, n))) {
        msyn_character_destroy(c);
        return NULL;
    }
    return c;
}

int msyn_character_before_step(msyn_character *c, double dt, char *err, size_t n)
{
    double want = c->sim.def.dt;
    if (!(fabs(dt - want) <= 1e-12 * want))
        return msyn_fail(err, n, MSYN_EINVAL, "character: dt %g s, but it was made for %g s", dt,
                         want);
    int rc;
    if (!c->settling) {
        int k = c->sim.sample < c->n_target ? c->sim.sample : c->n_target - 1;
        if (c->step_in_interval == 0)
            msyn_set_synergy_coeffs(c->model, c->state, c->C + (size_t)k * c->n_synergies,
                                    MSYN_INPUT_EXCITATION);
        rc = msyn_throw_sim_before_step(&c->sim, c->model, c->state, c->step_in_interval);
    } else { // from where the motion left the arm to its recorded end pose; the
             // other DOF keep the motion's last targets
        const double glide = 0.5;
        double w = (c->time - c->settle_time) / glide;
        w = w < 1.0 ? w : 1.0;
        for (int j = 0; j < 3; j++) {
            double end = c->target[3 * (c->n_target - 1) + j], from = c->settle_from[j];
            msyn_skeleton_set_target(c->skeleton, c->sim.def.flexion_dof[j],
                                     from + w * (end - from), w < 1.0 ? (end - from) / glide : 0.0);
        }
        msyn_skeleton_drive(c->skeleton, dt);
        rc = msyn_apply(c->model, c->state, dt);
    }
    if (rc)
        return msyn_fail(err, n, MSYN_EDIVERGED, "character: muscle state diverged at %.3f s",
                         c->time);
    if (c->has_ball)
        msyn_ball_before_step(&c->ball, c->time);
    return 0;
}

int msyn_character_after_step(msyn_character *c, char *err, size_t n)
{
    if (c->has_ball)
        msyn_ball_after_step(&c->ball);
    c->steps++;
    c->time = c->steps * c->sim.def.dt;
    if (++c->step_in_interval == c->sim.steps_per_sample) {
        c->step_in_interval = 0;
        if (c->sim.sample < c->n_target - 1)
            c->sim.sample++;
        else if (!c->settling) {
            c->settling = 1;
            c->settle_time = c->time;
            for (int j = 0; j < 3; j++) {
                int d = c->sim.def.flexion_dof[j];
                c->settle_from[j] = dJointGetHingeAngle(c->skeleton->dof_joint[d]);
                msyn_skeleton_set_kinematic(c->skeleton, d, 1);
            }
        }
    }
    for (int j = 0; j < 3; j++) {
        dJointID h = c->skeleton->dof_joint[c->sim.def.flexion_dof[j]];
        double q = dJointGetHingeAngle(h), w = dJointGetHingeAngleRate(h);
        if (!isfinite(q) || !(fabs(w) < 100.0))
            return msyn_fail(err, n, MSYN_EDIVERGED, "character: %s diverged at %.3f s",
                             msyn_skeleton_flexion_dofs[j], c->time);
    }
    return 0;
}

int msyn_character_near(dGeomID a, dGeomID b)
{
    if (msyn_ball_near(a, b))
        return 1;
    int ours = (!dGeomIsSpace(a) && dGeomGetCategoryBits(a) == MSYN_CATEGORY_CHARACTER) ||
               (!dGeomIsSpace(b) && dGeomGetCategoryBits(b) == MSYN_CATEGORY_CHARACTER);
    return ours; // a segment's pair with anything but a ball: no contact
}

void msyn_character_near_callback(void *data, dGeomID a, dGeomID b)
{
    if (dGeomIsSpace(a) || dGeomIsSpace(b)) {
        dSpaceCollide2(a, b, data, msyn_character_near_callback);
        return;
    }
    msyn_character_near(a, b);
}

double msyn_character_stop_violation(const msyn_character *c)
{
    return msyn_skeleton_stop_violation(c->skeleton);
}

int msyn_character_motion_twin(msyn_character_motion *m, const msyn_twin *tw, char *err, size_t n)
{
    memset(m, 0, sizeof *m);
    int nt = tw->n_target;
    m->twin = tw;
    m->time = malloc(sizeof(double) * (size_t)nt);
    m->C = malloc(sizeof(double) * (size_t)nt * MSYN_TWIN_SYNERGIES);
    if (!m->time || !m->C) {
        msyn_character_motion_free(m);
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    }
    msyn_twin_throw_parts(tw, m->time, m->C, m->W);
    m->kinematics = (msyn_signal){.n_samples = nt, .n_channels = tw->n_dof, .time = m->time,
                                  .value = tw->kinematics};
    return 0;
}

void msyn_character_motion_free(msyn_character_motion *m)
{
    free(m->time), free(m->C);
    memset(m, 0, sizeof *m);
}

void msyn_character_def_set_motion(msyn_character_def *d, const msyn_character_motion *m)
{
    d->params = &m->twin->truth;
    d->W = m->W, d->n_synergies = MSYN_TWIN_SYNERGIES, d->C = m->C;
    d->target_time = m->time, d->target = m->twin->target_clean, d->n_target = m->twin->n_target;
    d->kinematics = &m->kinematics, d->kinematics_rate = NULL;
}

void msyn_character_def_set_throw(msyn_character_def *d, const msyn_skel_throw *s)
{
    d->params = &s->ps;
    d->W = s->W, d->n_synergies = s->n_syn, d->C = s->C0;
    d->target_time = s->target_time, d->target = s->target, d->n_target = s->n_target;
    d->kinematics = s->kin.n_samples ? &s->kin : NULL;
    d->kinematics_rate = s->kin_rate.n_samples ? &s->kin_rate : NULL;
    d->ball = s->ball_def;
    d->dt = s->sim.def.dt;
}

msyn_thrower_place msyn_character_place(const msyn_character_def *d)
{
    msyn_thrower_place p;
    memcpy(p.position, d->position, sizeof p.position);
    memcpy(p.up, d->up, sizeof p.up);
    return p;
}

int msyn_character_def_set_plan(msyn_character_def *d, const msyn_throw_atlas *a,
                                const msyn_planned_throw *p, double *C, char *err, size_t n)
{
    if (d->n_target != a->n_target || d->n_synergies != a->n_syn)
        return msyn_fail(err, n, MSYN_EINVAL, "character: the motion has %d samples x %d "
                         "synergies, the atlas %d x %d", d->n_target, d->n_synergies,
                         a->n_target, a->n_syn);
    msyn_throw_plan_coeffs(a, p, C);
    d->C = C;
    d->heading = p->heading;
    d->ball.release_time = p->shape.release;
    return 0;
}

// The execution's world: a ground plane through the spawn point.
typedef struct exec_world {
    dWorldID world;
    dThreadingImplementationID threading;
    dSpaceID space;
} exec_world;

static void exec_free(exec_world *w)
{
    if (w->space)
        dSpaceDestroy(w->space); // its geoms too (a character's own are gone with it)
    msyn_world_destroy(w->world, w->threading);
}

static int exec_world_make(exec_world *w, const msyn_character_def *def, char *err, size_t n)
{
    memset(w, 0, sizeof *w);
    const double *u = def->up;
    w->world = msyn_world_create(&w->threading);
    if (!w->world)
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    dWorldSetGravity(w->world, -9.81 * u[0], -9.81 * u[1], -9.81 * u[2]);
    w->space = dHashSpaceCreate(0);
    double up_p = u[0] * def->position[0] + u[1] * def->position[1] + u[2] * def->position[2];
    dCreatePlane(w->space, u[0], u[1], u[2], up_p);
    return 0;
}

// Whether the ball, at p with velocity v after a step, crosses height h above
// the ground (along up u; the ground at u.x = ground) with its underside on its
// way down within the coming step (ODE's step: the parabola of a ball rising at
// v.u - g dt / 2): 1 with the crossing point L, else 0.
static int crossing(const double *u, double ground, double h, double radius, double g, double dt,
                    const dReal *p, const dReal *v, double L[3])
{
    double z = p[0] * u[0] + p[1] * u[1] + p[2] * u[2] - ground - radius - h;
    double vz = v[0] * u[0] + v[1] * u[1] + v[2] * u[2] - 0.5 * g * dt;
    double disc = vz * vz + 2 * g * z;
    if (z < 0 || disc < 0)
        return 0;
    double tau = (vz + sqrt(disc)) / g; // the later root of z + vz t - g t^2 / 2
    if (!(tau <= dt))
        return 0;
    for (int k = 0; k < 3; k++) {
        double vh = v[k] - (v[0] * u[0] + v[1] * u[1] + v[2] * u[2]) * u[k];
        double ph = p[k] - (p[0] * u[0] + p[1] * u[1] + p[2] * u[2]) * u[k];
        L[k] = ph + vh * tau + (ground + h) * u[k];
    }
    return 1;
}

int msyn_character_throw_plan(const msyn_character_def *def, const msyn_throw_atlas *a,
                              const msyn_planned_throw *p, const double target[3],
                              double landing[3], msyn_ball_report *report, char *err, size_t n)
{
    const double *u = def->up;
    double ground = u[0] * def->position[0] + u[1] * def->position[1] + u[2] * def->position[2];
    double h = u[0] * target[0] + u[1] * target[1] + u[2] * target[2] - ground;
    int crossed = 0;
    double *C = malloc(sizeof(double) * (size_t)a->n_target * (size_t)a->n_syn);
    if (!C)
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    exec_world w;
    msyn_character_def d = *def;
    int rc = exec_world_make(&w, def, err, n);
    if (!rc)
        rc = msyn_character_def_set_plan(&d, a, p, C, err, n);
    msyn_character *c = NULL;
    if (!rc) {
        d.world = w.world, d.space = w.space, d.hold_ball = 1;
        d.stepper = MSYN_STEPPER_STEP;
        d.predictive_stops = a->predictive_stops;
        if (!(c = msyn_character_create(&d, err, n)))
            rc = MSYN_EINVAL;
    }
    for (long i = 0; !rc && i < lround(10.0 / d.dt) && !c->ball.report.landed; i++) {
        if (!crossed && c->ball.report.release_count)
            crossed = crossing(u, ground, h, c->ball.def.radius, 9.81, d.dt,
                               dBodyGetPosition(c->ball.body), dBodyGetLinearVel(c->ball.body),
                               landing);
        rc = msyn_character_before_step(c, d.dt, err, n);
        if (!rc) {
            dSpaceCollide(w.space, NULL, msyn_character_near_callback);
            dWorldStep(w.world, d.dt);
            rc = msyn_character_after_step(c, err, n);
        }
    }
    if (c && report) // also when it never came down there: where the ball went
        *report = c->ball.report;
    if (!rc && !crossed)
        rc = msyn_fail(err, n, MSYN_EDIVERGED, "character: the planned throw's ball never came "
                       "down to the target's height");
    msyn_character_destroy(c);
    exec_free(&w);
    free(C);
    return rc;
}
