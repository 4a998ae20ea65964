// A rigid-body scene for muscle actuators to act on: a ground plane, a stack of
// boxes and a pendulum (a sphere bob on a ball joint hanging from a fixed
// pivot), all in a borrowed world and space, colliding through plugin/contact.h.
// Geoms carry MSYN_SCENE_CAT_ENV; a character's geoms that should touch the
// scene take MSYN_SCENE_CAT_ACTOR (see msyn_scene_add_capsule).
#ifndef MSYN_SCENE_H
#define MSYN_SCENE_H

#include <ode/ode.h>
#include <stddef.h>

#include "export.h"
#include "errors.h"

MSYN_BEGIN_DECLS

enum { MSYN_SCENE_CAT_ENV = 1u << 2, MSYN_SCENE_CAT_ACTOR = 1u << 3, MSYN_SCENE_MAX_BOXES = 16 };

/// Where things stand (world z up, metres, kilograms).
typedef struct msyn_scene_def {
    int n_boxes;               ///< stacked boxes, 0..16
    double box_size, box_mass; ///< cube side, mass of each
    double stack_xy[2];        ///< stack centre on the ground
    double pivot[3];           ///< pendulum pivot (fixed in the world)
    double rod_length;         ///< pivot to bob centre
    double bob_radius, bob_mass;
} msyn_scene_def;

/// What a scene made. Fields are read-only for users.
typedef struct msyn_scene {
    msyn_scene_def def;
    dWorldID world;
    dSpaceID space;
    dGeomID ground;
    int n_boxes;
    dBodyID box[MSYN_SCENE_MAX_BOXES];
    dGeomID box_geom[MSYN_SCENE_MAX_BOXES];
    dBodyID bob;
    dGeomID bob_geom;
    dJointID rod;              ///< ball joint from the world to the bob
} msyn_scene;

/// Six 0.22 m boxes of 1 kg at (0.66, 0); a 0.8 m pendulum of 1.5 kg (r 0.07 m) from (0.3, 0, 2.0).
msyn_scene_def msyn_default_scene_def(void);
/// Build it at rest; 0 or MSYN_EINVAL with a message.
int msyn_scene_create(msyn_scene *sc, dWorldID world, dSpaceID space, const msyn_scene_def *def,
                      char *err, size_t err_len);
/// Destroy its bodies, joints and geoms (world and space stay).
void msyn_scene_destroy(msyn_scene *sc);
/// Kinetic plus gravitational potential energy of its bodies (J), potential zero at z = 0.
double msyn_scene_energy(const msyn_scene *sc);
/// Kinetic plus potential energy of one body under gravity g (m/s^2, -z).
double msyn_body_energy(dBodyID b, double g);
/// A capsule geom on a character body that touches the scene (axis along the body's z).
dGeomID msyn_scene_add_capsule(dSpaceID space, dBodyID body, double radius, double length);

MSYN_END_DECLS

#endif
