// The bodies of a skeleton throw (segments, ball, target mat) recorded at every
// sample of msyn_skel_throw (its on_sample hook), for bodies.json/.csv.
#ifndef MSYN_THROW_BODIES_H
#define MSYN_THROW_BODIES_H

#include "run_bodies.h"
#include "skel_throw.h"

typedef struct throw_bodies {
    run_bodies rb;
    int flex[3], started, failed;
} throw_bodies;

/// on_sample hook (ctx: a zeroed throw_bodies): the first call sets up the bodies.
void throw_bodies_capture(void *ctx, const msyn_skel_throw *s, double t);

/// Run the throw (C change or NULL for the recorded one, its release, target D)
/// once more with the capture on; write DIR/bodies.json + .csv and glb if not
/// NULL. 0 or a negative code with a message.
int throw_bodies_write(msyn_skel_throw *s, const msyn_skel_throw_change *change, double release,
                       double distance, const char *dir, const char *glb, char *err, size_t n);

#endif
