#include "ball.h"
#include "json_file.h"
#include "rotation.h"

#include <json.h>
#include <math.h>
#include <string.h>

enum { CAT_BALL = 1u << 0, CAT_ENV = 1u << 1 };

msyn_ball_def msyn_default_ball_def(void)
{
    msyn_ball_def d = {.mass = 0.43, .radius = 0.11, .restitution = 0.5, .friction = 0.6,
                       .grip_offset = {0, 0, -0.12}, .origin = {0, 0}, .direction = {1, 0},
                       .target_distance = 0, .target_radius = 0.5, .target_height = 0.02,
                       .release_time = -1, .min_release_speed = 1.0,
                       .frame_rotation = {1, 0, 0, 0, 1, 0, 0, 0, 1}};
    return d;
}

// A world vector (is_point: point) in the thrower's frame, and back.
static void to_frame(const msyn_ball *ball, const dReal *w, int is_point, double out[3])
{
    const double *o = ball->def.frame_origin;
    double v[3];
    for (int k = 0; k < 3; k++)
        v[k] = w[k] - (is_point ? o[k] : 0.0);
    msyn_rot_tapply(ball->def.frame_rotation, v, out);
}

static void from_frame(const msyn_ball *ball, const double f[3], double out[3])
{
    msyn_rot_apply(ball->def.frame_rotation, f, out);
    for (int k = 0; k < 3; k++)
        out[k] += ball->def.frame_origin[k];
}

// The ball's position and velocity in the thrower's frame.
static void ball_state(const msyn_ball *ball, double p[3], double v[3])
{
    const dReal *pw = dBodyGetPosition(ball->body), *vw = dBodyGetLinearVel(ball->body);
    if (!ball->has_frame) {
        for (int k = 0; k < 3; k++)
            p[k] = pw[k], v[k] = vw[k];
        return;
    }
    to_frame(ball, pw, 1, p);
    to_frame(ball, vw, 0, v);
}

// Gravity along the frame's z (m/s^2, > 0 downwards).
static double frame_gravity(const msyn_ball *ball)
{
    dVector3 gv;
    dWorldGetGravity(ball->world, gv);
    double g[3];
    to_frame(ball, gv, 0, g);
    return -g[2];
}

// Every contact of the ball with ground or target marks a touch; in a host's
// space, with anything, and the lowest contact point is kept.
static void on_contact(void *ctx, dGeomID a, dGeomID b, const dContactGeom *c)
{
    msyn_ball *ball = ctx;
    if (a != ball->geom && b != ball->geom)
        return;
    dGeomID other = a == ball->geom ? b : a;
    if (ball->host) {
        double pf[3];
        to_frame(ball, c->pos, 1, pf);
        // the contact point lies depth inside the surface; the surface is up by
        // the depth's vertical share
        double n[3];
        to_frame(ball, c->normal, 0, n);
        double h = pf[2] + c->depth * fabs(n[2]);
        if (!ball->touched || h < ball->touch_height)
            ball->touch_height = h;
        ball->touched |= 1;
        ball->report.ground_contacts++;
    } else if (other == ball->ground || other == ball->target) {
        ball->touched |= other == ball->target ? 2 : 1;
        ball->report.ground_contacts++;
    }
}

int msyn_ball_create(msyn_ball *ball, dWorldID world, dBodyID hand, const msyn_ball_def *def,
                     char *err, size_t n)
{
    memset(ball, 0, sizeof *ball);
    if (!world || !hand)
        return msyn_fail(err, n, MSYN_EINVAL, "ball: a world and a hand body are needed");
    if (!(def->mass > 0.0) || !isfinite(def->mass) || !(def->radius > 0.0) || !isfinite(def->radius))
        return msyn_fail(err, n, MSYN_EINVAL, "ball: mass %g kg and radius %g m must be > 0",
                         def->mass, def->radius);
    double dl = hypot(def->direction[0], def->direction[1]);
    if (!(dl > 0.0) || !isfinite(dl))
        return msyn_fail(err, n, MSYN_EINVAL, "ball: the throw direction must be non-zero");
    if (!(def->target_distance >= 0.0) || !isfinite(def->target_distance))
        return msyn_fail(err, n, MSYN_EINVAL, "ball: target distance %g m must be >= 0",
                         def->target_distance);
    if (def->target_distance > 0 && (!(def->target_radius > 0) || !(def->target_height > 0)))
        return msyn_fail(err, n, MSYN_EINVAL, "ball: target radius %g m and height %g m must be > 0",
                         def->target_radius, def->target_height);
    if (!isfinite(def->release_time) || !(def->min_release_speed >= 0.0))
        return msyn_fail(err, n, MSYN_EINVAL, "ball: bad release time %g s / minimum speed %g m/s",
                         def->release_time, def->min_release_speed);
    double R[9];
    int moved;
    if (msyn_rot_frame(def->frame_rotation, def->frame_origin, R, &moved))
        return msyn_fail(err, n, MSYN_EINVAL,
                         "ball: frame_rotation is not a rotation or frame_origin not finite");
    if (moved && !def->space) // its own ground plane is the world's z = 0
        return msyn_fail(err, n, MSYN_EINVAL,
                         "ball: a frame other than the world's needs the host's space");
    if (def->body && !def->space)
        return msyn_fail(err, n, MSYN_EINVAL, "ball: a host's ball body needs the host's space");
    for (int i = 0; def->body && i < dBodyGetNumJoints(def->body); i++)
        if (dJointGetType(dBodyGetJoint(def->body, i)) == dJointTypeFixed)
            return msyn_fail(err, n, MSYN_EINVAL,
                             "ball: body is already held by a grip (a second thrower of one ball?)");
    if (def->space && def->target_distance > 0)
        return msyn_fail(err, n, MSYN_EINVAL,
                         "ball: target_distance must be 0 in a host's space (the host places targets)");
    msyn_contact_def cd = msyn_default_contact_def();
    cd.friction = def->friction;
    cd.restitution = def->restitution;
    cd.soft_erp = 0.8; // stiff ground: a ball sinks less than a millimetre
    cd.max_contacts = 4;
    ball->def = *def;
    ball->def.direction[0] /= dl;
    ball->def.direction[1] /= dl;
    memcpy(ball->def.frame_rotation, R, sizeof R);
    ball->has_frame = moved;
    ball->world = world;
    ball->hand = hand;
    ball->host = def->space != 0;
    ball->space = ball->host ? def->space : dSimpleSpaceCreate(0);
    if (!ball->space)
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    int rc = msyn_contacts_init(&ball->contacts, world, ball->space, &cd, err, n);
    if (rc) {
        msyn_ball_destroy(ball);
        return rc;
    }
    ball->contacts.on_contact = on_contact;
    ball->contacts.ctx = ball;

    ball->own_body = !def->body;
    ball->body = def->body ? def->body : dBodyCreate(world);
    if (ball->own_body) {
        dMass m;
        dMassSetSphereTotal(&m, def->mass, def->radius);
        dBodySetMass(ball->body, &m);
    }
    dVector3 p, v;
    dBodyGetRelPointPos(hand, def->grip_offset[0], def->grip_offset[1], def->grip_offset[2], p);
    dBodyGetRelPointVel(hand, def->grip_offset[0], def->grip_offset[1], def->grip_offset[2], v);
    dBodySetPosition(ball->body, p[0], p[1], p[2]);
    dBodySetLinearVel(ball->body, v[0], v[1], v[2]);
    const dReal *w = dBodyGetAngularVel(hand);
    dBodySetAngularVel(ball->body, w[0], w[1], w[2]);
    ball->geom = dCreateSphere(ball->space, def->radius);
    dGeomSetBody(ball->geom, ball->body);
    if (ball->host) { // collides with anything of the host's
        dGeomSetCategoryBits(ball->geom, MSYN_CATEGORY_BALL);
        dGeomSetCollideBits(ball->geom, ~0ul);
        dGeomSetData(ball->geom, ball);
        ball->report.landing_error_m = NAN;
        ball->prev_along = -INFINITY;
        double pf[3], vf[3];
        ball_state(ball, pf, vf);
        ball->report.min_clearance_m = pf[2] - def->radius;
        for (int k = 0; k < 3; k++)
            ball->prev_pos[k] = ball->cur_pos[k] = pf[k], ball->prev_vel[k] = ball->cur_vel[k] = vf[k];
        ball->grip = dJointCreateFixed(world, 0);
        dJointAttach(ball->grip, ball->body, hand);
        dJointSetFixed(ball->grip);
        return 0;
    }
    dGeomSetCategoryBits(ball->geom, CAT_BALL);
    dGeomSetCollideBits(ball->geom, CAT_ENV);
    ball->ground = dCreatePlane(ball->space, 0, 0, 1, 0);
    dGeomSetCategoryBits(ball->ground, CAT_ENV);
    dGeomSetCollideBits(ball->ground, CAT_BALL);
    if (def->target_distance > 0) {
        // a flat cylinder (axis z, the default), collided with the sphere through libccd
        ball->target = dCreateCylinder(ball->space, def->target_radius, def->target_height);
        dGeomSetPosition(ball->target, def->origin[0] + def->target_distance * ball->def.direction[0],
                         def->origin[1] + def->target_distance * ball->def.direction[1],
                         0.5 * def->target_height);
        dGeomSetCategoryBits(ball->target, CAT_ENV);
        dGeomSetCollideBits(ball->target, CAT_BALL);
    }
    ball->grip = dJointCreateFixed(world, 0);
    dJointAttach(ball->grip, ball->body, hand);
    dJointSetFixed(ball->grip);
    ball->report.landing_error_m = NAN;
    ball->report.min_clearance_m = p[2] - def->radius;
    ball->prev_along = -INFINITY;
    return 0;
}

void msyn_ball_destroy(msyn_ball *ball)
{
    msyn_contacts_free(&ball->contacts);
    if (ball->grip)
        dJointDestroy(ball->grip);
    if (ball->host) { // the host's space stays
        if (ball->geom)
            dGeomDestroy(ball->geom);
    } else if (ball->space) {
        dSpaceDestroy(ball->space); // destroys the geoms (cleanup mode on)
    }
    if (ball->body && ball->own_body)
        dBodyDestroy(ball->body);
    memset(ball, 0, sizeof *ball);
}

double msyn_ball_fall_time(double z0, double vz, double g)
{
    return z0 > 0.0 && g > 0.0 ? (vz + sqrt(vz * vz + 2.0 * g * z0)) / g : 0.0;
}

int msyn_ball_release(msyn_ball *ball, double t)
{
    if (!ball->grip || ball->report.release_count)
        return MSYN_EINVAL;
    dJointDestroy(ball->grip);
    ball->grip = 0;
    msyn_ball_report *r = &ball->report;
    r->release_count = 1;
    r->release_time_s = t;
    double p[3], v[3];
    ball_state(ball, p, v);
    for (int i = 0; i < 3; i++) {
        r->release_pos[i] = p[i];
        r->release_vel[i] = v[i];
    }
    r->release_speed_mps = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    r->release_angle_deg = atan2(v[2], hypot(v[0], v[1])) * 180.0 / M_PI;
    return 0;
}

void msyn_ball_before_step(msyn_ball *ball, double t)
{
    const msyn_ball_def *d = &ball->def;
    ball->time = t;
    if (ball->grip) {
        if (d->release_time >= 0.0) {
            if (t >= d->release_time - 1e-12)
                msyn_ball_release(ball, t);
        } else {
            // peak of the ball's (the hand point's) speed along the throw direction:
            // the first step at which it falls, above the minimum speed
            double p[3], v[3];
            ball_state(ball, p, v);
            double along = v[0] * d->direction[0] + v[1] * d->direction[1];
            if (along < ball->prev_along && ball->prev_along >= d->min_release_speed)
                msyn_ball_release(ball, t);
            ball->prev_along = along;
        }
    }
    ball->touched = 0;
    if (ball->host) { // the host collides; after_step looks at what it found
        ball_state(ball, ball->cur_pos, ball->cur_vel);
        ball->cur_time = t;
        return;
    }
    msyn_contacts_collide(&ball->contacts);
    msyn_ball_report *r = &ball->report;
    if (ball->touched && r->release_count && !r->landed) {
        // first touch: where the free-flight parabola from the last step's state
        // crosses the surface
        const double *p = ball->prev_pos, *v = ball->prev_vel;
        double zs = (ball->touched & 2 ? d->target_height : 0.0) + d->radius;
        dVector3 gv;
        dWorldGetGravity(ball->world, gv);
        double tau = msyn_ball_fall_time(p[2] - zs, v[2], -gv[2]);
        r->landed = 1;
        r->landed_on_target = (ball->touched & 2) != 0;
        r->landing_time_s = ball->prev_time + tau;
        r->landing_point[0] = p[0] + v[0] * tau;
        r->landing_point[1] = p[1] + v[1] * tau;
        r->landing_point[2] = zs - d->radius;
        from_frame(ball, r->landing_point, r->landing_point_world);
        double dx = r->landing_point[0] - d->origin[0], dy = r->landing_point[1] - d->origin[1];
        r->landing_distance_m = dx * d->direction[0] + dy * d->direction[1];
        if (ball->target) {
            const dReal *c = dGeomGetPosition(ball->target);
            r->landing_error_m = hypot(r->landing_point[0] - c[0], r->landing_point[1] - c[1]);
        }
        r->flight_time_s = r->landing_time_s - r->release_time_s;
    }
    const dReal *p = dBodyGetPosition(ball->body), *v = dBodyGetLinearVel(ball->body);
    for (int i = 0; i < 3; i++) {
        ball->prev_pos[i] = p[i];
        ball->prev_vel[i] = v[i];
    }
    ball->prev_time = t;
}

// Host space, after the step: a contact made this step (by msyn_ball_near, or
// a contact joint on the ball that the host made) is the landing, reached from
// the previous step's state.
static void host_landing(msyn_ball *ball)
{
    msyn_ball_report *r = &ball->report;
    if (!ball->touched && r->release_count && !r->landed)
        for (int i = 0; i < dBodyGetNumJoints(ball->body); i++)
            if (dJointGetType(dBodyGetJoint(ball->body, i)) == dJointTypeContact) {
                ball->touched = 1; // the host's own contact: the surface below the centre
                ball->touch_height = ball->cur_pos[2] - ball->def.radius;
                r->ground_contacts++;
                break;
            }
    if (ball->touched && r->release_count && !r->landed) {
        const msyn_ball_def *d = &ball->def;
        const double *p = ball->prev_pos, *v = ball->prev_vel;
        double tau = msyn_ball_fall_time(p[2] - (ball->touch_height + d->radius), v[2],
                                         frame_gravity(ball));
        r->landed = 1;
        r->landing_time_s = ball->prev_time + tau;
        r->landing_point[0] = p[0] + v[0] * tau;
        r->landing_point[1] = p[1] + v[1] * tau;
        r->landing_point[2] = ball->touch_height;
        from_frame(ball, r->landing_point, r->landing_point_world);
        double dx = r->landing_point[0] - d->origin[0], dy = r->landing_point[1] - d->origin[1];
        r->landing_distance_m = dx * d->direction[0] + dy * d->direction[1];
        r->flight_time_s = r->landing_time_s - r->release_time_s;
    }
    memcpy(ball->prev_pos, ball->cur_pos, sizeof ball->prev_pos);
    memcpy(ball->prev_vel, ball->cur_vel, sizeof ball->prev_vel);
    ball->prev_time = ball->cur_time;
}

void msyn_ball_after_step(msyn_ball *ball)
{
    if (ball->host) {
        host_landing(ball);
        msyn_contacts_clear(&ball->contacts);
        double p[3], v[3];
        ball_state(ball, p, v);
        if (p[2] - ball->def.radius < ball->report.min_clearance_m)
            ball->report.min_clearance_m = p[2] - ball->def.radius;
        return;
    }
    msyn_contacts_clear(&ball->contacts);
    const dReal *p = dBodyGetPosition(ball->body);
    double clear = p[2] - ball->def.radius;
    if (clear < ball->report.min_clearance_m)
        ball->report.min_clearance_m = clear;
}

// One ball's side of a pair: nothing while held or with its thrower (0).
static int ball_pair(msyn_ball *ball, dGeomID mine, dGeomID other)
{
    if (ball->grip || (ball->def.owner && dGeomGetData(other) == ball->def.owner))
        return 0;
    msyn_contacts_pair(&ball->contacts, mine, other);
    return 1;
}

int msyn_ball_near(dGeomID a, dGeomID b)
{
    // a ball's geom carries exactly this category (a host's geoms keep ODE's
    // default, all bits) and points at its ball
    int ball_a = !dGeomIsSpace(a) && dGeomGetCategoryBits(a) == MSYN_CATEGORY_BALL &&
                 dGeomGetClass(a) == dSphereClass;
    int ball_b = !dGeomIsSpace(b) && dGeomGetCategoryBits(b) == MSYN_CATEGORY_BALL &&
                 dGeomGetClass(b) == dSphereClass;
    if (!ball_a && !ball_b)
        return 0;
    if (!(ball_a && ball_pair(dGeomGetData(a), a, b)) && ball_b) // two balls: either makes it
        ball_pair(dGeomGetData(b), b, a);
    return 1;
}

void msyn_ball_near_callback(void *data, dGeomID a, dGeomID b)
{
    if (dGeomIsSpace(a) || dGeomIsSpace(b)) {
        dSpaceCollide2(a, b, data, msyn_ball_near_callback);
        return;
    }
    msyn_ball_near(a, b);
}

void msyn_ball_step(msyn_ball *ball, double t, double dt)
{
    msyn_ball_before_step(ball, t);
    dWorldStep(ball->world, dt);
    msyn_ball_after_step(ball);
}

static void put(json_object *o, const char *key, double v)
{
    json_object_object_add(o, key, isfinite(v) ? json_object_new_double(v) : NULL);
}

int msyn_ball_write_report(const char *path, const msyn_ball_report *r, char *err, size_t n)
{
    json_object *o = json_object_new_object();
    json_object_object_add(o, "released", json_object_new_int(r->release_count));
    put(o, "release_time_s", r->release_time_s);
    put(o, "release_speed_mps", r->release_speed_mps);
    put(o, "release_angle_deg", r->release_angle_deg);
    json_object *rp = json_object_new_array(), *rv = json_object_new_array(),
                *lp = json_object_new_array();
    for (int i = 0; i < 3; i++) {
        json_object_array_add(rp, json_object_new_double(r->release_pos[i]));
        json_object_array_add(rv, json_object_new_double(r->release_vel[i]));
        json_object_array_add(lp, json_object_new_double(r->landing_point[i]));
    }
    json_object_object_add(o, "release_position_m", rp);
    json_object_object_add(o, "release_velocity_mps", rv);
    json_object_object_add(o, "landed", json_object_new_boolean(r->landed));
    json_object_object_add(o, "landed_on_target", json_object_new_boolean(r->landed_on_target));
    json_object_object_add(o, "landing_point_m", lp);
    put(o, "landing_distance_m", r->landed ? r->landing_distance_m : NAN);
    put(o, "landing_error_m", r->landed ? r->landing_error_m : NAN);
    put(o, "flight_time_s", r->landed ? r->flight_time_s : NAN);
    put(o, "min_clearance_m", r->min_clearance_m);
    int rc = msyn_json_write_file(path, o, err, n);
    json_object_put(o);
    return rc;
}
