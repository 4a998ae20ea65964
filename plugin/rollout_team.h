// Replicas of one whole-throw simulation, one per worker of a pool, so that
// independent rollouts of it (the columns of a finite-difference Jacobian)
// run at once. Worker 0 is the original (sim, model, state); worker w > 0 has
// its own skeleton in its own ODE world, built from the original's table and
// settings, with a muscle model bound to its hinges and a state of its own.
// msyn_rollout_team_sync copies what the original has come to since (muscle
// parameters, which DOF are muscle-driven, the saved interval snapshot), so a
// rollout from the saved snapshot gives the same bytes on any worker.
#ifndef MSYN_ROLLOUT_TEAM_H
#define MSYN_ROLLOUT_TEAM_H

#include <stddef.h>

#include "export.h"
#include "pool.h"
#include "throw_sim.h"

MSYN_BEGIN_DECLS

/// One worker's rig.
typedef struct msyn_rollout_worker {
    msyn_throw_sim *sim;
    msyn_model *model;
    msyn_state *state;
} msyn_rollout_worker;

/// A pool and one rig per thread of it (owned but for worker 0's).
typedef struct msyn_rollout_team {
    msyn_pool *pool;           ///< borrowed
    int n;                     ///< msyn_pool_threads(pool)
    msyn_rollout_worker *worker;
    msyn_skeleton **skeleton_;  ///< private: the replicas' skeletons (index 0 unused)
    msyn_throw_sim *sim_;       ///< private: the replicas' sims (index 0 unused)
    msyn_hand_load **load_;     ///< private: the replicas' hand loads, if the sim has one
} msyn_rollout_team;

/// Replicas of (sim, model, state) for every thread of pool (the original's
/// skeleton must own its world and step with dWorldStep; its hooks must be
/// unset). NULL with a message on failure.
msyn_rollout_team *msyn_rollout_team_create(msyn_pool *pool, msyn_throw_sim *sim,
                                            msyn_model *model, msyn_state *state, char *err,
                                            size_t err_len);
/// Bring every replica to the original's muscle parameters, driven DOF,
/// target and saved snapshot (call after msyn_throw_sim_save on the original).
void msyn_rollout_team_sync(msyn_rollout_team *team);
/// Free the replicas. Null: no-op.
void msyn_rollout_team_destroy(msyn_rollout_team *team);

MSYN_END_DECLS

#endif
