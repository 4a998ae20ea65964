// A load held in the hand over a time window (a box lifted, a tool carried):
// a body of its own, welded to the holding body by an ODE fixed joint while
// it is held, so ODE carries its weight and its inertia exactly (no force
// model, nothing explicit in time). Outside the window the load is out of the
// simulation (body and weld disabled; it has no geometry and collides with
// nothing). Its inertia is a solid sphere's of the given radius about its
// centre, at the given offset in the holding body's frame.
//
// Each step, before dWorldStep:  msyn_hand_load_update(load, t);
// with t the time at the start of the step: the load is taken in hand at the
// first update with t >= t_on (placed at the offset, moving as that point of
// the hand moves) and put down at the first with t >= t_off.
//
// The mass can change between rollouts (a calibrated parameter):
// msyn_hand_load_set_mass, then msyn_hand_load_reset before the rollout. A
// snapshot (plugin/snapshot.h) that lists msyn_hand_load_body restores the
// load's motion; msyn_hand_load_set_phase then whether it is held. The weld
// holds the load exactly at the offset, level with the holder's frame, however
// late it is taken: two copies of a world (threads) weld alike.
#ifndef MSYN_HAND_LOAD_H
#define MSYN_HAND_LOAD_H

#include <ode/ode.h>
#include <stddef.h>

#include "export.h"

MSYN_BEGIN_DECLS

/// What is held, where and when.
typedef struct msyn_hand_load_def {
    dBodyID holder;     ///< the body holding the load (a hand), borrowed
    double mass;        ///< kg, > 0
    double radius;      ///< m, > 0: the load's inertia is a solid sphere's, 2/5 m r^2
    double offset[3];   ///< the load's centre in the holder's body frame (m)
    double t_on, t_off; ///< held while t_on <= t < t_off (s); t_off > t_on
} msyn_hand_load_def;

typedef struct msyn_hand_load msyn_hand_load;

/// The load as a disabled body in world (the holder's world); NULL and a
/// message naming the field in err when the def is invalid or out of memory.
msyn_hand_load *msyn_hand_load_create(dWorldID world, const msyn_hand_load_def *def,
                                      char *err, size_t err_len);

/// Take the load in hand or put it down as t (the step's start time) says.
void msyn_hand_load_update(msyn_hand_load *load, double t);

/// Where the load is in its window.
typedef enum msyn_hand_load_phase {
    MSYN_LOAD_BEFORE = 0, ///< not taken yet (out of the simulation)
    MSYN_LOAD_HELD = 1,   ///< welded to the holder
    MSYN_LOAD_DOWN = 2    ///< put down (out of the simulation)
} msyn_hand_load_phase;

msyn_hand_load_phase msyn_hand_load_get_phase(const msyn_hand_load *load);

/// Put the load back in a phase it had in this rollout, after its body was
/// restored from a snapshot taken then (the body is not moved).
void msyn_hand_load_set_phase(msyn_hand_load *load, msyn_hand_load_phase phase);

/// A new mass (kg, > 0, finite); 0 or MSYN_EINVAL with a message in err.
int msyn_hand_load_set_mass(msyn_hand_load *load, double mass, char *err, size_t err_len);

/// Out of the hand again, as before the first update (for the next rollout).
void msyn_hand_load_reset(msyn_hand_load *load);

/// The definition (the mass as last set).
const msyn_hand_load_def *msyn_hand_load_get_def(const msyn_hand_load *load);

/// The load's body (for drawing and export); owned by the load.
dBodyID msyn_hand_load_body(const msyn_hand_load *load);

/// Destroy body and weld; NULL is a no-op.
void msyn_hand_load_destroy(msyn_hand_load *load);

MSYN_END_DECLS

#endif
