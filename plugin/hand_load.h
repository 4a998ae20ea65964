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
// msyn_hand_load_set_mass, then msyn_hand_load_reset before the rollout.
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

/// 1 while the load is held, else 0.
int msyn_hand_load_held(const msyn_hand_load *load);

/// A new mass (kg, > 0, finite); 0 or MSYN_EINVAL with a message in err.
int msyn_hand_load_set_mass(msyn_hand_load *load, double mass, char *err, size_t err_len);

/// Out of the hand again, as before the first update (for the next rollout).
void msyn_hand_load_reset(msyn_hand_load *load);

/// The load's body (for drawing and export); owned by the load.
dBodyID msyn_hand_load_body(const msyn_hand_load *load);

/// Destroy body and weld; NULL is a no-op.
void msyn_hand_load_destroy(msyn_hand_load *load);

MSYN_END_DECLS

#endif
