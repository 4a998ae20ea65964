// A muscle-driven character in the host's own ODE world: the 21-body skeleton
// (models/skeleton_table.h) placed at a spawn point and heading in a world
// whose up axis is +z, -z, +y or -y, its three right-arm flexions driven by
// muscles from synergies (A = W C(t)), every other DOF following recorded
// kinematics, optionally a ball in the right hand. The library never steps the
// host's world; each frame the host calls, for every character,
//
//     msyn_character_before_step(c, dt)   kinematic drive, muscles, ball release
//     (its own collision pass, handing pairs to msyn_character_near)
//     dWorldStep or dWorldQuickStep(world, dt)   once, for everything in it
//     msyn_character_after_step(c)        ball landing, divergence check
//
// The character's frame is the skeleton table's (x forward, y left, z up,
// ground at z = 0); it sits in the world with its z along the world's up, its
// x at heading (rad, about up) from the world's +x (+x itself for heading 0),
// and the motion's first root position over the spawn point. Segment geoms
// (in the host's space) are hit only by balls: they carry
// MSYN_CATEGORY_CHARACTER and msyn_character_near drops their other pairs.
// Several characters share one world and space; each is its own island.
#ifndef MSYN_CHARACTER_H
#define MSYN_CHARACTER_H

#include <ode/ode.h>
#include <stddef.h>

#include "export.h"
#include "ball.h"
#include "param_file.h"
#include "simulation.h"
#include "throw_atlas.h"
#include "throw_sim.h"
#include "twin.h"

MSYN_BEGIN_DECLS

/// The category bits of every segment geom of a character, exactly (as
/// MSYN_CATEGORY_BALL: a host's geoms must not carry exactly this value).
#define MSYN_CATEGORY_CHARACTER (1ul << 29)

enum { MSYN_CHARACTER_MAX_SYNERGIES = 16 };

/// What a character is made of. Pointers are borrowed for the call (arrays are
/// copied) except kinematics, which must outlive the character.
typedef struct msyn_character_def {
    dWorldID world;           ///< the host's world; its gravity must point along -up
    dSpaceID space;           ///< the host's space for the geoms and the ball, or 0 (no geoms)
    double up[3];             ///< the world's up axis: (0,0,1) (default), (0,0,-1), (0,1,0), (0,-1,0)
    double position[3];       ///< spawn point on the host's ground (world coordinates)
    double heading;           ///< rad about up from the world's +x to the character's forward
    double stature, mass;     ///< m, kg (1.86, 72)
    const msyn_param_set *params; ///< muscles on the DOF named shoulder/elbow/wrist_flexion
    const double *W;          ///< n_muscles x n_synergies, row-major
    int n_synergies;          ///< 1..MSYN_CHARACTER_MAX_SYNERGIES
    const double *C;          ///< n_target x n_synergies excitations, row k held over interval k
    const double *target_time;///< n_target uniform times (s) from 0: the control intervals
    const double *target;     ///< n_target x 3 recorded flexion angles (rad): start pose and rates
    int n_target;             ///< >= 2
    const msyn_signal *kinematics, *kinematics_rate; ///< every DOF (rates may be NULL)
    double dt;                ///< the host's step (s); must divide the control period
    int predictive_stops;     ///< 1 (default): joints stopped at their stops, never past
                              ///< (msyn_skeleton_def.predictive_stops); 0: ODE's stops alone
    msyn_stepper stepper;     ///< the stepper the host uses: MSYN_STEPPER_STEP (default) or
                              ///< MSYN_STEPPER_QUICKSTEP (sets the skeleton's link masses for it)
    int hold_ball;            ///< 1: a ball in the right hand
    msyn_ball_def ball;       ///< its definition, in the character's frame (space, frame and
                              ///< owner are set by the character)
} msyn_character_def;

/// A character. Fields are read-only for users.
typedef struct msyn_character {
    msyn_skeleton *skeleton;
    msyn_param_set params;    ///< bound to the skeleton's hinges
    msyn_model *model;
    msyn_state *state;
    msyn_throw_sim sim;
    double *C, *target_time, *target;
    int n_target, n_synergies, hand;
    double *W;
    int has_ball;
    msyn_ball ball;
    int settling;             ///< 1 once the motion has ended (see before_step)
    double settle_from[3], settle_time; ///< flexion angles (rad) and time when it ended
    int step_in_interval;     ///< steps done in the current control interval
    long steps;               ///< steps done in all
    double time;              ///< s since the motion's start
} msyn_character;

/// A motion a character plays: the recorded twin's throw (P*, W* of the six
/// model muscles, C*, the clean recorded flexions, the kinematics). Owns its
/// arrays; borrows the twin, which must outlive it.
typedef struct msyn_character_motion {
    const msyn_twin *twin;
    double *time, *C;
    double W[6 * MSYN_TWIN_SYNERGIES];
    msyn_signal kinematics;
} msyn_character_motion;

/// The twin's throw as a motion; 0 or MSYN_ENOMEM.
int msyn_character_motion_twin(msyn_character_motion *m, const msyn_twin *tw, char *err,
                               size_t err_len);
void msyn_character_motion_free(msyn_character_motion *m);
/// Point d's motion fields (params, W, C, targets, kinematics) at m.
void msyn_character_def_set_motion(msyn_character_def *d, const msyn_character_motion *m);

/// Point d's motion fields at prepared throw s's own copies (muscle
/// parameters, W, recorded C(t), targets, kinematics) and its ball; s must
/// outlive the character.
void msyn_character_def_set_throw(msyn_character_def *d, const msyn_skel_throw *s);
/// Where a definition's character stands, for msyn_throw_plan: position and up.
msyn_thrower_place msyn_character_place(const msyn_character_def *d);
/// Make d throw a planned throw (plugin/throw_atlas.h): its heading faces the
/// target (the whole recorded motion turned about up), its C(t) is the plan's
/// (written into C, n_target x n_synergies of the atlas, which d->C then points
/// at) and the ball leaves at the plan's release time. MSYN_EINVAL if the
/// atlas's n_target or synergies are not d's motion's.
int msyn_character_def_set_plan(msyn_character_def *d, const msyn_throw_atlas *a,
                                const msyn_planned_throw *p, double *C, char *err, size_t err_len);
/// Throw a planned throw with a character made from def (its motion and ball;
/// world, space, heading, C and release set here) in a world of its own
/// stepped with dWorldStep, with a ground plane through the spawn point; the
/// target is a point in the air (a platform there would be hit first by a
/// ball coming at it low). Steps until the ball lands (at most 10 s). landing
/// (world) is where the released ball's underside came down through the
/// target's height, from its state after each step (as the plan predicts
/// it). 0, or a code with a message (MSYN_EDIVERGED: it never came down
/// there; *report then says where the ball went).
int msyn_character_throw_plan(const msyn_character_def *def, const msyn_throw_atlas *a,
                              const msyn_planned_throw *p, const double target[3],
                              double landing[3], msyn_ball_report *report, char *err,
                              size_t err_len);

/// Up +z at the origin, heading 0, 1.86 m, 72 kg, dt 2 ms, dWorldStep, predictive
/// stops, no motion, no ball
/// (ball: msyn_default_ball_def).
msyn_character_def msyn_default_character_def(void);
/// Build the character in its start pose (the motion's first sample); NULL
/// with a message naming the field (MSYN_EINVAL cases: no world, an up axis
/// other than +-z/+-y, gravity not along -up, a dt that does not divide the
/// control period, bad motion arrays).
msyn_character *msyn_character_create(const msyn_character_def *def, char *err, size_t err_len);
/// Remove its bodies, joints and geoms from the host's world and free it.
void msyn_character_destroy(msyn_character *c);
/// Before the host's world step of dt (the def's): targets, kinematic drive,
/// muscle forces, ball release. 0, MSYN_EINVAL (another dt) or MSYN_EDIVERGED.
/// When the motion has ended, the character settles: its flexions turn
/// kinematic where they are and glide to the recorded last pose over 0.5 s
/// (an arm left to its last excitations would keep swinging against its stops).
int msyn_character_before_step(msyn_character *c, double dt, char *err, size_t err_len);
/// After the host's world step: ball landing, time. 0 or MSYN_EDIVERGED (a
/// flexion angle or rate no longer finite or beyond 100 rad/s).
int msyn_character_after_step(msyn_character *c, char *err, size_t err_len);
/// For the host's near callback, before its own handling: 1 if the pair was
/// the library's (a ball's contacts made, or a character segment's pair
/// dropped), 0 if it is the host's.
int msyn_character_near(dGeomID a, dGeomID b);
/// A dSpaceCollide callback doing only msyn_character_near (data unused).
void msyn_character_near_callback(void *data, dGeomID a, dGeomID b);
/// How far (rad) the skeleton's hinges are past their stops now, the worst one
/// (msyn_skeleton_stop_violation).
double msyn_character_stop_violation(const msyn_character *c);

MSYN_END_DECLS

#endif
