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
//
// In a host's space (def.space set) the ball makes no space, ground or target
// of its own: its geom sits in the host's space, the host collides it with its
// own geometry, and whatever it touches first after release is its landing.
// The host's near callback hands the ball's pairs to msyn_ball_near (or uses
// msyn_ball_near_callback as it is); if the host makes the ball's contacts
// itself, the landing is still seen (from the contact joints on the ball's
// body). All positions and velocities in the def and the report are in the
// thrower's frame (def.frame_*: x forward, y left, z up; ground at z = 0), not
// necessarily the world's; report.landing_point_world is the world's.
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
    dSpaceID space;          ///< host's space (borrowed), or 0: the ball's own, with a ground plane
    const void *owner;       ///< with a host space: the thrower; geoms whose data is owner are not hit
    dBodyID body;            ///< with a host space: the host's own ball body (its mass as set), or 0:
                             ///< the ball makes one; it must not be held by another grip
    double frame_rotation[9], frame_origin[3]; ///< thrower frame in the world (world = R p + o);
                             ///< an all-zero rotation is the identity
} msyn_ball_def;

/// The category bits of every ball geom in a host's space (dGeomSetCategoryBits),
/// exactly: how msyn_ball_near tells a ball's pairs from the host's. A host's
/// geoms must not carry exactly this value (ODE's default is all bits).
#define MSYN_CATEGORY_BALL (1ul << 30)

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
    long ground_contacts;      ///< contact points with ground or target (host space: anything)
    double landing_point_world[3]; ///< landing_point in the world's coordinates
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
    int host;                ///< 1: in a host's space
    int own_body;            ///< 1: the ball made its body (and destroys it)
    int has_frame;           ///< 0: the thrower's frame is the world's
    double touch_height;     ///< host space: lowest contact height (frame z) this step
    double cur_pos[3], cur_vel[3], cur_time; ///< host space: state at this step's start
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
/// For a host's near callback: if a or b is a ball's geom (MSYN_CATEGORY_BALL),
/// make that pair's contacts (the ball's surface; none with its thrower, none
/// while held) and return 1; else 0, the pair is the host's.
int msyn_ball_near(dGeomID a, dGeomID b);
/// A dSpaceCollide callback that does only msyn_ball_near (data unused).
void msyn_ball_near_callback(void *data, dGeomID a, dGeomID b);
/// Time (s) a ball z0 above a surface, rising at vz, takes to fall to it in free
/// flight under gravity g > 0 (the later root of the parabola); 0 if not above it.
double msyn_ball_fall_time(double z0, double vz, double g);
/// Release now (time t); MSYN_EINVAL if already released.
int msyn_ball_release(msyn_ball *ball, double t);
/// Before dWorldStep at time t: the release rule, then collisions (own space only).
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
