// A ball thrown by a character: held in a hand body by an ODE fixed joint,
// released once (at a given time, or at the instant of peak hand speed along
// the throw direction), then in free flight with ground and target collisions
// through ODE's collision system (plugin/contact.h). The ball makes its own
// space with a ground plane and, optionally, a target: a flat cylinder (a mat
// on the ground, collided through libccd) centred target_distance ahead.
// Landing is the first touch of ground or target after release; its point is
// the exact crossing of the free-flight parabola from the last step before the
// touch, so it does not depend on the step's penetration.
//
// Each step:  msyn_ball_before_step(ball, t); ...; dWorldStep(world, dt);
//             msyn_ball_after_step(ball);      (or msyn_ball_step for both)
#ifndef MSYN_BALL_H
#define MSYN_BALL_H

#include <ode/ode.h>
#include <stddef.h>

#include "export.h"
#include "contact.h"

MSYN_BEGIN_DECLS

/// What to throw and where.
typedef struct msyn_ball_def {
    double mass, radius;     ///< kg, m (a size-5 football: 0.43, 0.11)
    double restitution;      ///< bounce on ground and target, [0, 1]
    double friction;         ///< Coulomb mu on ground and target, >= 0
    double grip_offset[3];   ///< ball centre in the hand body's frame (m)
    double origin[2];        ///< thrower's point on the ground (x, y), distances from here
    double direction[2];     ///< horizontal throw direction (normalized on create)
    double target_distance;  ///< target centre this far along direction (m); 0: none
    double target_radius, target_height; ///< the mat (m)
    double release_time;     ///< release at this time (s); < 0: at peak hand speed along direction
    double min_release_speed;///< peak detection ignores speeds below this (m/s)
} msyn_ball_def;

/// What happened to the ball.
typedef struct msyn_ball_report {
    int release_count;       ///< 0 before release, then 1 (never more)
    double release_time_s, release_speed_mps, release_angle_deg; ///< angle above horizontal
    double release_pos[3], release_vel[3];
    int landed;              ///< 1 after the first touch of ground or target
    int landed_on_target;
    double landing_time_s, landing_point[3];
    double landing_distance_m; ///< landing point from origin along direction
    double landing_error_m;    ///< horizontal distance from the target centre (NaN without a target)
    double flight_time_s;
    double min_clearance_m;    ///< lowest (centre height - radius) seen after each step
    long ground_contacts;      ///< contact points with ground or target
} msyn_ball_report;

/// A ball in a borrowed world. Fields are read-only for users.
typedef struct msyn_ball {
    msyn_ball_def def;
    dWorldID world;
    dSpaceID space;          ///< owned: ball, ground, target
    dBodyID body, hand;
    dGeomID geom, ground, target;
    dJointID grip;           ///< 0 once released
    msyn_contacts contacts;
    msyn_ball_report report;
    double time;             ///< of the last before_step
    double prev_pos[3], prev_vel[3], prev_time; ///< state at the last before_step
    double prev_along;       ///< hand-point speed along direction at the last step
    int touched;             ///< set by the contact callback this step
} msyn_ball;

/// 0.43 kg, 0.11 m, restitution 0.5, friction 0.6, 0.12 m beyond the hand
/// body's centre (-z in its frame), +x, no target (mat radius 0.5 m, height 0.02 m
/// when a distance is set), release at peak speed above 1 m/s.
msyn_ball_def msyn_default_ball_def(void);
/// Create the ball at the hand (its velocity too) and grip it; 0 or
/// MSYN_EINVAL/MSYN_ENOMEM with a message. The hand's geoms do not touch it.
int msyn_ball_create(msyn_ball *ball, dWorldID world, dBodyID hand, const msyn_ball_def *def,
                     char *err, size_t err_len);
/// Destroy what create made (the world and hand stay).
void msyn_ball_destroy(msyn_ball *ball);
/// Time (s) a ball z0 above a surface, rising at vz, takes to fall to it in free
/// flight under gravity g > 0 (the later root of the parabola); 0 if not above it.
double msyn_ball_fall_time(double z0, double vz, double g);
/// Release now (time t); MSYN_EINVAL if already released.
int msyn_ball_release(msyn_ball *ball, double t);
/// Before dWorldStep at time t: the release rule, then collisions.
void msyn_ball_before_step(msyn_ball *ball, double t);
/// After dWorldStep: contacts removed, landing and clearance checked.
void msyn_ball_after_step(msyn_ball *ball);
/// before_step, dWorldStep(world, dt), after_step.
void msyn_ball_step(msyn_ball *ball, double t, double dt);
/// The report as JSON (release_time_s, release_speed_mps, release_angle_deg,
/// landing_distance_m, landing_error_m, flight_time_s, ...), written atomically.
int msyn_ball_write_report(const char *path, const msyn_ball_report *r, char *err, size_t err_len);

MSYN_END_DECLS

#endif
