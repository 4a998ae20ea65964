// ODE's process-wide initialisation and the worlds the library makes itself,
// safe to use from any thread.
//
// dInitODE2/dCloseODE are reference counted inside ODE 0.16 but with a plain
// counter and no lock, so two threads initialising at once race; the library
// serialises its own calls under one mutex. A host that calls dInitODE2 or
// dCloseODE itself while library calls run on other threads must do so before
// starting them / after joining them (simplest: dInitODE2(0) once in main
// before any thread, dCloseODE() once at the end).
//
// Every world ODE creates steps through one process-wide default threading
// implementation, which is not thread-safe: two threads stepping two worlds at
// once abort inside ODE ("ODE INTERNAL ERROR 1 ... threading_fake_sync.h").
// A world made here gets its own self-threaded implementation, so worlds made
// here can be stepped concurrently, one thread per world at a time.
#ifndef MSYN_ODE_WORLD_H
#define MSYN_ODE_WORLD_H

#include <ode/ode.h>

#include "export.h"

MSYN_BEGIN_DECLS

/// dInitODE2(0) under the library's lock (one reference), then ODE's per-thread
/// data (dAllocateODEDataForThread(dAllocateMaskAll)) for the calling thread.
/// 0, or MSYN_ENOMEM (no reference is then held).
int msyn_ode_init(void);
/// Drop one reference taken by msyn_ode_init (dCloseODE under the lock).
void msyn_ode_close(void);
/// ODE's per-thread data for the calling thread (collision caches in ODE builds
/// with ODE_EXT_mt_collisions, nothing otherwise): call it on a thread that
/// collides or steps a world made on another thread. ODE must be initialised.
/// 0, or MSYN_ENOMEM.
int msyn_ode_thread_init(void);

/// A new world with its own step threading implementation (*threading, free
/// it with msyn_world_destroy), holding one msyn_ode_init reference; 0 if out
/// of memory (nothing then held).
dWorldID msyn_world_create(dThreadingImplementationID *threading);
/// Destroy a world made by msyn_world_create (its bodies and joints too), then
/// its threading implementation, then drop the ODE reference. Null world: no-op.
void msyn_world_destroy(dWorldID world, dThreadingImplementationID threading);

MSYN_END_DECLS

#endif
