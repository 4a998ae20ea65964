#include "scene.h"

#include <math.h>
#include <string.h>

msyn_scene_def msyn_default_scene_def(void)
{
    msyn_scene_def d = {.n_boxes = 6, .box_size = 0.22, .box_mass = 1.0, .stack_xy = {0.66, 0},
                        .pivot = {0.3, 0, 2.0}, .rod_length = 0.8, .bob_radius = 0.07,
                        .bob_mass = 1.5};
    return d;
}

static dGeomID env_geom(dGeomID g)
{
    dGeomSetCategoryBits(g, MSYN_SCENE_CAT_ENV);
    dGeomSetCollideBits(g, MSYN_SCENE_CAT_ENV | MSYN_SCENE_CAT_ACTOR);
    return g;
}

int msyn_scene_create(msyn_scene *sc, dWorldID world, dSpaceID space, const msyn_scene_def *d,
                      char *err, size_t n)
{
    memset(sc, 0, sizeof *sc);
    if (!world || !space)
        return msyn_fail(err, n, MSYN_EINVAL, "scene: a world and a space are needed");
    if (d->n_boxes < 0 || d->n_boxes > MSYN_SCENE_MAX_BOXES)
        return msyn_fail(err, n, MSYN_EINVAL, "scene: %d boxes, 0..%d allowed", d->n_boxes,
                         MSYN_SCENE_MAX_BOXES);
    if (!(d->box_size > 0) || !(d->box_mass > 0) || !(d->rod_length > 0) || !(d->bob_radius > 0) ||
        !(d->bob_mass > 0) || !isfinite(d->box_size + d->box_mass + d->rod_length + d->bob_radius +
                                        d->bob_mass))
        return msyn_fail(err, n, MSYN_EINVAL, "scene: sizes and masses must be > 0");
    if (d->pivot[2] - d->rod_length - d->bob_radius <= 0)
        return msyn_fail(err, n, MSYN_EINVAL, "scene: the pendulum reaches the ground");
    sc->def = *d;
    sc->world = world;
    sc->space = space;
    sc->ground = env_geom(dCreatePlane(space, 0, 0, 1, 0));
    for (int i = 0; i < d->n_boxes; i++) {
        dBodyID b = dBodyCreate(world);
        dMass m;
        dMassSetBoxTotal(&m, d->box_mass, d->box_size, d->box_size, d->box_size);
        dBodySetMass(b, &m);
        dBodySetPosition(b, d->stack_xy[0], d->stack_xy[1], (i + 0.5) * d->box_size);
        dGeomID g = env_geom(dCreateBox(space, d->box_size, d->box_size, d->box_size));
        dGeomSetBody(g, b);
        sc->box[i] = b;
        sc->box_geom[i] = g;
    }
    sc->n_boxes = d->n_boxes;
    sc->bob = dBodyCreate(world);
    dMass m;
    dMassSetSphereTotal(&m, d->bob_mass, d->bob_radius);
    dBodySetMass(sc->bob, &m);
    dBodySetPosition(sc->bob, d->pivot[0], d->pivot[1], d->pivot[2] - d->rod_length);
    sc->bob_geom = env_geom(dCreateSphere(space, d->bob_radius));
    dGeomSetBody(sc->bob_geom, sc->bob);
    sc->rod = dJointCreateBall(world, 0);
    dJointAttach(sc->rod, sc->bob, 0);
    dJointSetBallAnchor(sc->rod, d->pivot[0], d->pivot[1], d->pivot[2]);
    return 0;
}

void msyn_scene_destroy(msyn_scene *sc)
{
    if (sc->rod)
        dJointDestroy(sc->rod);
    if (sc->bob_geom)
        dGeomDestroy(sc->bob_geom);
    if (sc->bob)
        dBodyDestroy(sc->bob);
    for (int i = 0; i < sc->n_boxes; i++) {
        dGeomDestroy(sc->box_geom[i]);
        dBodyDestroy(sc->box[i]);
    }
    if (sc->ground)
        dGeomDestroy(sc->ground);
    memset(sc, 0, sizeof *sc);
}

double msyn_body_energy(dBodyID b, double g)
{
    dMass m;
    dBodyGetMass(b, &m);
    const dReal *v = dBodyGetLinearVel(b), *w = dBodyGetAngularVel(b), *R = dBodyGetRotation(b),
                *p = dBodyGetPosition(b);
    // rotational: w^T (R I R^T) w = |I^(1/2)...|; with wb = R^T w, wb^T I wb
    double wb[3];
    for (int i = 0; i < 3; i++)
        wb[i] = R[0 * 4 + i] * w[0] + R[1 * 4 + i] * w[1] + R[2 * 4 + i] * w[2];
    double rot = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            rot += wb[i] * m.I[i * 4 + j] * wb[j];
    return 0.5 * m.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + 0.5 * rot +
           m.mass * g * p[2];
}

double msyn_scene_energy(const msyn_scene *sc)
{
    dVector3 g;
    dWorldGetGravity(sc->world, g);
    double e = msyn_body_energy(sc->bob, -g[2]);
    for (int i = 0; i < sc->n_boxes; i++)
        e += msyn_body_energy(sc->box[i], -g[2]);
    return e;
}

dGeomID msyn_scene_add_capsule(dSpaceID space, dBodyID body, double radius, double length)
{
    dGeomID g = dCreateCapsule(space, radius, length);
    dGeomSetBody(g, body);
    dGeomSetCategoryBits(g, MSYN_SCENE_CAT_ACTOR);
    dGeomSetCollideBits(g, MSYN_SCENE_CAT_ENV);
    return g;
}
