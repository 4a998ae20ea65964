#include "snapshot.h"

#include <stdlib.h>
#include <string.h>

typedef struct body_record {
    dReal pos[3], quat[4], lvel[3], avel[3], force[3], torque[3];
    int enabled;
} body_record;

struct msyn_snapshot {
    int n;
    dBodyID *bodies;
    body_record *rec;
    msyn_state *state; // NULL when no model was given
};

msyn_snapshot *msyn_snapshot_create(const dBodyID *bodies, int n, const msyn_model *model)
{
    msyn_snapshot *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    s->n = n;
    s->bodies = malloc(sizeof(dBodyID) * (size_t)(n > 0 ? n : 1));
    s->rec = calloc((size_t)(n > 0 ? n : 1), sizeof *s->rec);
    s->state = model ? msyn_state_create(model) : NULL;
    if (!s->bodies || !s->rec || (model && !s->state)) {
        msyn_snapshot_destroy(s);
        return NULL;
    }
    if (n > 0)
        memcpy(s->bodies, bodies, sizeof(dBodyID) * (size_t)n);
    return s;
}

static void copy3(dReal *d, const dReal *s) { d[0] = s[0], d[1] = s[1], d[2] = s[2]; }

void msyn_snapshot_save(msyn_snapshot *s, const msyn_state *state)
{
    for (int i = 0; i < s->n; i++) {
        dBodyID b = s->bodies[i];
        body_record *r = &s->rec[i];
        copy3(r->pos, dBodyGetPosition(b));
        memcpy(r->quat, dBodyGetQuaternion(b), sizeof r->quat);
        copy3(r->lvel, dBodyGetLinearVel(b));
        copy3(r->avel, dBodyGetAngularVel(b));
        copy3(r->force, dBodyGetForce(b));
        copy3(r->torque, dBodyGetTorque(b));
        r->enabled = dBodyIsEnabled(b);
    }
    if (state && s->state)
        msyn_state_copy(s->state, state);
    // dBodySetQuaternion renormalises, which can move the last bit: put the
    // recorded state back now, so the world goes on from exactly what a later
    // restore reproduces.
    msyn_snapshot_restore(s, NULL);
}

void msyn_snapshot_restore(const msyn_snapshot *s, msyn_state *state)
{
    for (int i = 0; i < s->n; i++) {
        dBodyID b = s->bodies[i];
        const body_record *r = &s->rec[i];
        dBodySetPosition(b, r->pos[0], r->pos[1], r->pos[2]);
        dBodySetQuaternion(b, r->quat);
        dBodySetLinearVel(b, r->lvel[0], r->lvel[1], r->lvel[2]);
        dBodySetAngularVel(b, r->avel[0], r->avel[1], r->avel[2]);
        dBodySetForce(b, r->force[0], r->force[1], r->force[2]);
        dBodySetTorque(b, r->torque[0], r->torque[1], r->torque[2]);
        if (r->enabled)
            dBodyEnable(b);
        else
            dBodyDisable(b);
    }
    if (state && s->state)
        msyn_state_copy(state, s->state);
}

int msyn_snapshot_copy(msyn_snapshot *dst, const msyn_snapshot *src)
{
    if (dst->n != src->n || !dst->state != !src->state ||
        (src->state && dst->state->n_muscles != src->state->n_muscles))
        return MSYN_EINVAL;
    if (src->n > 0)
        memcpy(dst->rec, src->rec, sizeof *dst->rec * (size_t)src->n);
    if (src->state)
        msyn_state_copy(dst->state, src->state);
    return 0;
}

void msyn_snapshot_destroy(msyn_snapshot *s)
{
    if (!s)
        return;
    free(s->bodies);
    free(s->rec);
    msyn_state_destroy(s->state);
    free(s);
}

static int seen(dBodyID *out, int k, dBodyID b)
{
    for (int i = 0; i < k; i++)
        if (out[i] == b)
            return 1;
    return 0;
}

int msyn_collect_bodies(dBodyID seed, dBodyID *out, int max)
{
    if (!seed || max <= 0)
        return 0;
    int k = 0;
    out[k++] = seed;
    // Breadth-first over the joint graph; out doubles as the queue.
    for (int head = 0; head < k; head++) {
        dBodyID b = out[head];
        int nj = dBodyGetNumJoints(b);
        for (int j = 0; j < nj; j++) {
            dJointID jt = dBodyGetJoint(b, j);
            for (int e = 0; e < 2; e++) {
                dBodyID o = dJointGetBody(jt, e);
                if (o && !seen(out, k, o) && k < max)
                    out[k++] = o;
            }
        }
    }
    return k;
}
