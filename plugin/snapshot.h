// World snapshot/restore: every listed body's position, quaternion, linear and
// angular velocity, force/torque accumulators and enabled flag, and a muscle
// state. Restoring and re-stepping with dWorldStep reproduces a trajectory bit
// for bit (dWorldStep keeps no other state between steps; keep auto-disable
// off, whose counters ODE does not expose).
//
// ODE's random seed is deliberately not part of a snapshot. In ODE 0.16 the
// only stepping code that draws from ODE's random generator is dWorldQuickStep
// (it shuffles the constraint rows every 8th SOR iteration, quickstep.cpp);
// dWorldStep, the LCP solver and collision do not (lcp.cpp and ode.cpp draw
// only in their self-tests). That generator is one process-wide seed shared by
// every world and thread, so setting it from a snapshot would change what
// other worlds' QuickSteps draw, and still not make this world's QuickStep
// reproducible while another thread draws from it. Rollouts meant to be
// reproduced step with dWorldStep, as the whole library does.
#ifndef MSYN_SNAPSHOT_H
#define MSYN_SNAPSHOT_H

#include <ode/ode.h>

#include "export.h"
#include "muscle_layer.h"

MSYN_BEGIN_DECLS

typedef struct msyn_snapshot msyn_snapshot;

/// A snapshot of n bodies and (if model is non-null) one muscle state; NULL if out of memory.
msyn_snapshot *msyn_snapshot_create(const dBodyID *bodies, int n, const msyn_model *model);
/// Record the bodies now, and state if non-null (re-applies them: see snapshot.c).
void msyn_snapshot_save(msyn_snapshot *snap, const msyn_state *state);
/// Put the bodies back as recorded, and state if non-null.
void msyn_snapshot_restore(const msyn_snapshot *snap, msyn_state *state);
/// Copy what src recorded into dst (the same body count and muscle count), so that
/// restoring dst puts dst's bodies (e.g. a replica's) where src's were. MSYN_EINVAL
/// if the counts differ.
int msyn_snapshot_copy(msyn_snapshot *dst, const msyn_snapshot *src);
/// Free a snapshot.
void msyn_snapshot_destroy(msyn_snapshot *snap);

/// Every body reachable from seed through joints (seed first), up to max; returns the count.
int msyn_collect_bodies(dBodyID seed, dBodyID *out, int max);

MSYN_END_DECLS

#endif
