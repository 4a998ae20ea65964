// Contacts through ODE's collision system for msyn scenes: a space's geoms are
// tested each step (dSpaceCollide with a near callback whose data comes through
// the void* argument, no globals), touching pairs get contact joints in a joint
// group for that one step, then the group is emptied. Category/collide bits
// filter pairs (dGeomSetCategoryBits), pairs already joined by a non-contact
// joint (a hinge, a grip) are skipped, and every contact can be observed.
#ifndef MSYN_CONTACT_H
#define MSYN_CONTACT_H

#include <ode/ode.h>
#include <stddef.h>

#include "export.h"
#include "errors.h"

MSYN_BEGIN_DECLS

/// Surface of every contact made (ODE dSurfaceParameters, simplified).
typedef struct msyn_contact_def {
    double friction;        ///< Coulomb mu, >= 0 (dInfinity allowed)
    double restitution;     ///< bounce in [0, 1]
    double bounce_velocity; ///< minimum approach speed for a bounce (m/s), >= 0
    double soft_erp, soft_cfm; ///< contact ERP in (0, 1], CFM >= 0
    int max_contacts;       ///< per geom pair, 1..32
} msyn_contact_def;

/// Called for every contact point created; a and b are the pair's geoms.
typedef void (*msyn_contact_fn)(void *ctx, dGeomID a, dGeomID b, const dContactGeom *c);

/// The contact machinery of one world and one space (both borrowed).
typedef struct msyn_contacts {
    dWorldID world;
    dSpaceID space;
    dJointGroupID group;   ///< owned
    msyn_contact_def def;
    msyn_contact_fn on_contact; ///< optional observer
    void *ctx;
    int n_last;            ///< contact joints made by the last collide
    long n_total;          ///< since init
} msyn_contacts;

/// mu 0.8, no bounce (bounce velocity 0.1 m/s), ERP 0.2, CFM 1e-5, 8 contacts a pair.
msyn_contact_def msyn_default_contact_def(void);
/// Validate def and make the joint group, and ODE's per-thread collision data
/// for the calling thread (msyn_ode_thread_init: collide on the thread that
/// calls this, or call that there); 0 or MSYN_EINVAL/MSYN_ENOMEM with a message.
int msyn_contacts_init(msyn_contacts *c, dWorldID world, dSpaceID space,
                       const msyn_contact_def *def, char *err, size_t err_len);
/// Destroy the joint group (the world and space are untouched).
void msyn_contacts_free(msyn_contacts *c);
/// Test the space and create this step's contact joints; call before dWorldStep.
int msyn_contacts_collide(msyn_contacts *c);
/// Contacts of one pair (a near callback's work, as msyn_contacts_collide does
/// it for each pair of its space); returns how many were made.
int msyn_contacts_pair(msyn_contacts *c, dGeomID a, dGeomID b);
/// Remove this step's contact joints; call after dWorldStep.
void msyn_contacts_clear(msyn_contacts *c);

MSYN_END_DECLS

#endif
