#include "contact.h"
#include "ode_world.h"

#include <math.h>
#include <string.h>

msyn_contact_def msyn_default_contact_def(void)
{
    msyn_contact_def d = {.friction = 0.8, .restitution = 0.0, .bounce_velocity = 0.1,
                          .soft_erp = 0.2, .soft_cfm = 1e-5, .max_contacts = 8};
    return d;
}

int msyn_contacts_init(msyn_contacts *c, dWorldID world, dSpaceID space,
                       const msyn_contact_def *def, char *err, size_t n)
{
    memset(c, 0, sizeof *c);
    if (!world || !space)
        return msyn_fail(err, n, MSYN_EINVAL, "contacts need a world and a space");
    if (!(def->friction >= 0.0))
        return msyn_fail(err, n, MSYN_EINVAL, "friction %g must be >= 0", def->friction);
    if (!(def->restitution >= 0.0 && def->restitution <= 1.0))
        return msyn_fail(err, n, MSYN_EINVAL, "restitution %g is outside [0, 1]", def->restitution);
    if (!(def->bounce_velocity >= 0.0) || !isfinite(def->bounce_velocity))
        return msyn_fail(err, n, MSYN_EINVAL, "bounce velocity %g must be >= 0", def->bounce_velocity);
    if (!(def->soft_erp > 0.0 && def->soft_erp <= 1.0) || !(def->soft_cfm >= 0.0))
        return msyn_fail(err, n, MSYN_EINVAL, "contact ERP %g must be in (0, 1], CFM %g >= 0",
                         def->soft_erp, def->soft_cfm);
    if (def->max_contacts < 1 || def->max_contacts > 32)
        return msyn_fail(err, n, MSYN_EINVAL, "max contacts %d is outside 1..32", def->max_contacts);
    if (msyn_ode_thread_init()) // collision caches, in ODE builds that keep them per thread
        return msyn_fail(err, n, MSYN_ENOMEM, "contacts: out of memory for ODE's thread data");
    c->world = world;
    c->space = space;
    c->def = *def;
    c->group = dJointGroupCreate(0);
    if (!c->group)
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    return 0;
}

void msyn_contacts_free(msyn_contacts *c)
{
    if (c->group)
        dJointGroupDestroy(c->group);
    c->group = 0;
}

static void near(void *data, dGeomID a, dGeomID b)
{
    if (dGeomIsSpace(a) || dGeomIsSpace(b)) { // a sub-space: its geoms against the other side
        dSpaceCollide2(a, b, data, near);
        return;
    }
    msyn_contacts_pair(data, a, b);
}

int msyn_contacts_pair(msyn_contacts *c, dGeomID a, dGeomID b)
{
    if (!(dGeomGetCategoryBits(a) & dGeomGetCollideBits(b)) &&
        !(dGeomGetCategoryBits(b) & dGeomGetCollideBits(a)))
        return 0;
    dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    if (!ba && !bb)
        return 0; // two static geoms
    // bodies already jointed (neighbouring links, a gripped ball) do not collide
    if (ba && bb && dAreConnectedExcluding(ba, bb, dJointTypeContact))
        return 0;
    dContact ct[32];
    int k = dCollide(a, b, c->def.max_contacts, &ct[0].geom, sizeof ct[0]);
    for (int i = 0; i < k; i++) {
        dSurfaceParameters *s = &ct[i].surface;
        memset(s, 0, sizeof *s);
        s->mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
        s->mu = c->def.friction;
        if (c->def.restitution > 0.0) {
            s->mode |= dContactBounce;
            s->bounce = c->def.restitution;
            s->bounce_vel = c->def.bounce_velocity;
        }
        s->soft_erp = c->def.soft_erp;
        s->soft_cfm = c->def.soft_cfm;
        dJointID j = dJointCreateContact(c->world, c->group, &ct[i]);
        dJointAttach(j, ba, bb);
        if (c->on_contact)
            c->on_contact(c->ctx, a, b, &ct[i].geom);
        c->n_last++;
        c->n_total++;
    }
    return k;
}

int msyn_contacts_collide(msyn_contacts *c)
{
    c->n_last = 0;
    dSpaceCollide(c->space, c, near);
    return c->n_last;
}

void msyn_contacts_clear(msyn_contacts *c)
{
    dJointGroupEmpty(c->group);
}
