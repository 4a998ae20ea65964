// `msyn throw --atlas`: throws to target points planned from a throw atlas
// (plugin/throw_atlas.h), each executed by a character in a world of its own
// (models/character.h), with a report per target. The targets run in
// parallel on a thread pool (plugin/pool.h), each job's result in a slot of
// its own, printed and reported in target order: the same for any thread count.
#ifndef MSYN_THROW_ATLAS_RUN_H
#define MSYN_THROW_ATLAS_RUN_H

#include "skel_throw.h"
#include "throw_atlas.h"

enum { MSYN_ATLAS_RUN_MAX_TARGETS = 64 };

typedef struct msyn_atlas_run {
    const char *atlas;          ///< path
    double target[MSYN_ATLAS_RUN_MAX_TARGETS][3];
    int n_targets;
    /// --release goals (speed m/s, angle deg), thrown after the targets: each
    /// the reachable cell nearest it (msyn_throw_atlas_release_goal), planned
    /// at that cell's (d, 0, h)
    double goal[MSYN_ATLAS_RUN_MAX_TARGETS][2];
    int n_goals;
    int frames;                 ///< 1: pictures of every throw (msyn throw --frames)
    double refine_ms;           ///< 0: no refinement
    int threads;                ///< pool threads (<= 0: one per processor)
    msyn_throw_factory make;    ///< a refining worker's own throw, as the one given (NULL: 1 thread)
    void *make_ctx;
    const char *out, *report;   ///< DIR, and the report (default DIR/report.json)
} msyn_atlas_run;

/// Parse "x,y,z" into r's next target; 0 or MSYN_EXIT_BAD_INPUT with a message.
int msyn_atlas_run_add_target(msyn_atlas_run *r, const char *text);
/// Parse "SPEED,ANGLE_DEG" into r's next release goal; 0 or MSYN_EXIT_BAD_INPUT.
int msyn_atlas_run_add_goal(msyn_atlas_run *r, const char *text);
/// Read and check the atlas against throw s, plan and execute every target
/// (on r->threads; worker 0 refines with s, the others with throws of their
/// own from r->make), print a line each, write the report; an exit status.
int msyn_atlas_run_targets(const msyn_atlas_run *r, msyn_skel_throw *s);

#endif
