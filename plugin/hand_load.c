#include "hand_load.h"
#include "errors.h"

#include <math.h>
#include <stdlib.h>

struct msyn_hand_load {
    msyn_hand_load_def def;
    dBodyID body;
    dJointID weld; // always attached; enabled while held
    msyn_hand_load_phase phase;
};

static int check(const msyn_hand_load_def *d, char *err, size_t n)
{
    if (!d->holder)
        return msyn_fail(err, n, MSYN_EINVAL, "hand load: holder is not a body");
    if (!(isfinite(d->mass) && d->mass > 0))
        return msyn_fail(err, n, MSYN_EINVAL, "hand load: mass = %g kg must be finite and > 0",
                         d->mass);
    if (!(isfinite(d->radius) && d->radius > 0))
        return msyn_fail(err, n, MSYN_EINVAL, "hand load: radius = %g m must be finite and > 0",
                         d->radius);
    for (int k = 0; k < 3; k++)
        if (!isfinite(d->offset[k]))
            return msyn_fail(err, n, MSYN_EINVAL, "hand load: offset[%d] is not finite", k);
    if (!(isfinite(d->t_on) && isfinite(d->t_off) && d->t_off > d->t_on))
        return msyn_fail(err, n, MSYN_EINVAL,
                         "hand load: the window t_on = %g .. t_off = %g s must be finite with "
                         "t_off > t_on", d->t_on, d->t_off);
    return 0;
}

static void set_mass(msyn_hand_load *l)
{
    dMass m;
    dMassSetSphereTotal(&m, l->def.mass, l->def.radius);
    dBodySetMass(l->body, &m);
}

// The weld's relative pose made in a canonical place, holder at the origin
// unrotated and the load at the offset, so it is exactly the offset and no
// rotation whatever the holder's pose; the holder is put back as it was.
static void weld(msyn_hand_load *l)
{
    dBodyID h = l->def.holder;
    const double *o = l->def.offset;
    const dReal *hp = dBodyGetPosition(h), *hq = dBodyGetQuaternion(h);
    double p[3] = {hp[0], hp[1], hp[2]};
    dQuaternion q = {hq[0], hq[1], hq[2], hq[3]}, one = {1, 0, 0, 0};
    dBodySetPosition(h, 0, 0, 0);
    dBodySetQuaternion(h, one);
    dBodySetPosition(l->body, o[0], o[1], o[2]);
    dBodySetQuaternion(l->body, one);
    dJointAttach(l->weld, l->body, h);
    dJointSetFixed(l->weld);
    dBodySetPosition(h, p[0], p[1], p[2]);
    dBodySetQuaternion(h, q);
}

msyn_hand_load *msyn_hand_load_create(dWorldID world, const msyn_hand_load_def *def, char *err,
                                      size_t n)
{
    if (!world) {
        msyn_fail(err, n, MSYN_EINVAL, "hand load: no world");
        return NULL;
    }
    if (check(def, err, n))
        return NULL;
    msyn_hand_load *l = calloc(1, sizeof *l);
    if (!l) {
        msyn_fail(err, n, MSYN_ENOMEM, "hand load: out of memory");
        return NULL;
    }
    l->def = *def;
    l->body = dBodyCreate(world);
    l->weld = dJointCreateFixed(world, 0);
    set_mass(l);
    weld(l);
    msyn_hand_load_set_phase(l, MSYN_LOAD_BEFORE);
    return l;
}

// In hand: at the offset, turned as the holder, moving as that point of it.
static void take(msyn_hand_load *l)
{
    dBodyID h = l->def.holder;
    const double *o = l->def.offset;
    dVector3 p, v;
    dBodyGetRelPointPos(h, o[0], o[1], o[2], p);
    dBodyGetRelPointVel(h, o[0], o[1], o[2], v);
    const dReal *w = dBodyGetAngularVel(h);
    dBodySetPosition(l->body, p[0], p[1], p[2]);
    dBodySetQuaternion(l->body, dBodyGetQuaternion(h));
    dBodySetLinearVel(l->body, v[0], v[1], v[2]);
    dBodySetAngularVel(l->body, w[0], w[1], w[2]);
    msyn_hand_load_set_phase(l, MSYN_LOAD_HELD);
}

void msyn_hand_load_update(msyn_hand_load *l, double t)
{
    if (l->phase == MSYN_LOAD_BEFORE && t >= l->def.t_on && t < l->def.t_off)
        take(l);
    else if (l->phase != MSYN_LOAD_DOWN && t >= l->def.t_off)
        msyn_hand_load_set_phase(l, MSYN_LOAD_DOWN);
}

msyn_hand_load_phase msyn_hand_load_get_phase(const msyn_hand_load *l) { return l->phase; }

void msyn_hand_load_set_phase(msyn_hand_load *l, msyn_hand_load_phase phase)
{
    if (phase == MSYN_LOAD_HELD) {
        dBodyEnable(l->body);
        dJointEnable(l->weld);
    } else {
        dJointDisable(l->weld);
        dBodyDisable(l->body);
    }
    l->phase = phase;
}

int msyn_hand_load_set_mass(msyn_hand_load *l, double mass, char *err, size_t n)
{
    msyn_hand_load_def d = l->def;
    d.mass = mass;
    if (check(&d, err, n))
        return MSYN_EINVAL;
    l->def.mass = mass;
    set_mass(l);
    return 0;
}

void msyn_hand_load_reset(msyn_hand_load *l)
{
    dBodySetLinearVel(l->body, 0, 0, 0);
    dBodySetAngularVel(l->body, 0, 0, 0);
    msyn_hand_load_set_phase(l, MSYN_LOAD_BEFORE);
}

const msyn_hand_load_def *msyn_hand_load_get_def(const msyn_hand_load *l) { return &l->def; }

dBodyID msyn_hand_load_body(const msyn_hand_load *l) { return l->body; }

void msyn_hand_load_destroy(msyn_hand_load *l)
{
    if (!l)
        return;
    dJointDestroy(l->weld);
    dBodyDestroy(l->body);
    free(l);
}
