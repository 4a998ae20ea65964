#include "skeleton.h"
#include "ode_world.h"
#include "rotation.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

msyn_skeleton_def msyn_default_skeleton_def(void)
{
    msyn_skeleton_def d;
    memset(&d, 0, sizeof d);
    d.link_fraction = 0.01;
    d.quickstep_link_fraction = 0.03;
    d.quickstep_link_inertia_fraction = 0.25;
    d.servo_fmax = dInfinity;
    d.gravity = 9.81;
    d.frame_rotation[0] = d.frame_rotation[4] = d.frame_rotation[8] = 1.0;
    d.stepper = MSYN_STEPPER_STEP;
    d.quickstep_iterations = 20;
    return d;
}

static int validate(const msyn_skeleton_def *def, char *err, size_t n)
{
    if (!def || !def->bodies || def->n_bodies < 1)
        return msyn_fail(err, n, MSYN_EINVAL, "skeleton: no bodies");
    if (!(def->link_fraction > 0 && def->link_fraction < 0.5))
        return msyn_fail(err, n, MSYN_EINVAL, "skeleton: link_fraction %g not in (0, 0.5)",
                         def->link_fraction);
    if (!(def->quickstep_link_fraction > 0 && def->quickstep_link_fraction < 0.5))
        return msyn_fail(err, n, MSYN_EINVAL, "skeleton: quickstep_link_fraction %g not in (0, 0.5)",
                         def->quickstep_link_fraction);
    if (!(def->quickstep_link_inertia_fraction > 0 && def->quickstep_link_inertia_fraction < 0.5))
        return msyn_fail(err, n, MSYN_EINVAL,
                         "skeleton: quickstep_link_inertia_fraction %g not in (0, 0.5)",
                         def->quickstep_link_inertia_fraction);
    if (!(def->servo_fmax > 0))
        return msyn_fail(err, n, MSYN_EINVAL, "skeleton: servo_fmax must be > 0");
    double R[9];
    if (msyn_rot_frame(def->frame_rotation, def->frame_origin, R, NULL))
        return msyn_fail(err, n, MSYN_EINVAL,
                         "skeleton: frame_rotation is not a rotation or frame_origin not finite");
    if (def->stepper != MSYN_STEPPER_STEP && def->stepper != MSYN_STEPPER_QUICKSTEP)
        return msyn_fail(err, n, MSYN_EINVAL, "skeleton: stepper %d unknown", (int)def->stepper);
    if (def->stepper == MSYN_STEPPER_QUICKSTEP && def->quickstep_iterations < 1)
        return msyn_fail(err, n, MSYN_EINVAL, "skeleton: quickstep_iterations %d must be >= 1",
                         def->quickstep_iterations);
    for (int b = 0; b < def->n_bodies; b++) {
        const msyn_body_spec *s = &def->bodies[b];
        if (b == 0 && (s->parent != -1 || s->joint != MSYN_JOINT_FREE))
            return msyn_fail(err, n, MSYN_EINVAL, "skeleton: row 0 (%s) must be the free root",
                             s->name);
        if (b > 0 && (s->parent < 0 || s->parent >= b))
            return msyn_fail(err, n, MSYN_EINVAL,
                             "skeleton: %s: parent %d must be an earlier row", s->name, s->parent);
        if (b > 0 && s->joint == MSYN_JOINT_FREE)
            return msyn_fail(err, n, MSYN_EINVAL, "skeleton: %s: only the root is free", s->name);
        if (s->joint == MSYN_JOINT_HINGES && (s->n_hinges < 1 || s->n_hinges > 3))
            return msyn_fail(err, n, MSYN_EINVAL, "skeleton: %s: 1..3 hinges", s->name);
        if (!(s->mass > 0) || !(s->inertia[0] > 0 && s->inertia[1] > 0 && s->inertia[2] > 0))
            return msyn_fail(err, n, MSYN_EINVAL, "skeleton: %s: mass and inertia must be > 0",
                             s->name);
        if (s->inertia[0] + s->inertia[1] < s->inertia[2] ||
            s->inertia[1] + s->inertia[2] < s->inertia[0] ||
            s->inertia[0] + s->inertia[2] < s->inertia[1])
            return msyn_fail(err, n, MSYN_EINVAL,
                             "skeleton: %s: inertia violates the triangle inequality", s->name);
        for (int k = 0; s->joint == MSYN_JOINT_HINGES && k < s->n_hinges; k++) {
            double l = sqrt(s->axis[k][0] * s->axis[k][0] + s->axis[k][1] * s->axis[k][1] +
                            s->axis[k][2] * s->axis[k][2]);
            if (fabs(l - 1) > 1e-9)
                return msyn_fail(err, n, MSYN_EINVAL, "skeleton: %s: hinge %d axis not unit",
                                 s->name, k);
            if (!(s->lo[k] < 0 && s->hi[k] > 0))
                return msyn_fail(err, n, MSYN_EINVAL, "skeleton: %s: %s: need lo < 0 < hi",
                                 s->name, s->dof_name[k]);
        }
    }
    return 0;
}

void msyn_skeleton_destroy(msyn_skeleton *sk)
{
    if (!sk)
        return;
    if (sk->geom)
        for (int b = 0; b < sk->n_bodies; b++)
            if (sk->geom[b])
                dGeomDestroy(sk->geom[b]);
    if (sk->own_world) {
        msyn_world_destroy(sk->world, sk->threading);
    } else if (sk->node_body) {
        for (int i = 0; i < sk->n_nodes; i++)
            if (sk->node_body[i])
                dBodyDestroy(sk->node_body[i]); // also detaches joints
        for (int d = 0; d < sk->n_dof; d++)
            if (sk->dof_joint && sk->dof_joint[d])
                dJointDestroy(sk->dof_joint[d]);
        for (int b = 0; b < sk->n_bodies; b++)
            if (sk->weld && sk->weld[b])
                dJointDestroy(sk->weld[b]);
    }
    free(sk->spec), free(sk->body), free(sk->node_body), free(sk->dof_joint), free(sk->weld);
    free(sk->geom), free(sk->dof_name), free(sk->dof_body), free(sk->kinematic);
    free(sk->q_target), free(sk->qd_target), free(sk->node_parent), free(sk->node_dof);
    free(sk->node_segment), free(sk->node_kin), free(sk->node_ref), free(sk->node_anchor);
    free(sk->node_order), free(sk->node_axis), free(sk->node_boundary);
    free(sk);
}

msyn_skeleton *msyn_skeleton_create(const msyn_skeleton_def *def, char *err, size_t n)
{
    if (validate(def, err, n))
        return NULL;
    msyn_skeleton *sk = calloc(1, sizeof *sk);
    if (!sk)
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory"), NULL;
    int nb = def->n_bodies, nd = MSYN_SK_ROOT_DOF, nj = 1, nl = 0;
    for (int b = 1; b < nb; b++)
        if (def->bodies[b].joint == MSYN_JOINT_HINGES)
            nd += def->bodies[b].n_hinges, nl += def->bodies[b].n_hinges - 1, nj++;
    sk->n_bodies = nb, sk->n_dof = nd, sk->n_joints = nj, sk->n_nodes = nb + nl;
    int nn = sk->n_nodes;
    sk->spec = malloc(sizeof *sk->spec * (size_t)nb);
    sk->body = calloc((size_t)nb, sizeof *sk->body);
    sk->node_body = calloc((size_t)nn, sizeof *sk->node_body);
    sk->dof_joint = calloc((size_t)nd, sizeof *sk->dof_joint);
    sk->weld = calloc((size_t)nb, sizeof *sk->weld);
    sk->dof_name = calloc((size_t)nd, sizeof *sk->dof_name);
    sk->dof_body = calloc((size_t)nd, sizeof *sk->dof_body);
    sk->kinematic = calloc((size_t)nd, sizeof *sk->kinematic);
    sk->q_target = calloc((size_t)nd, sizeof(double));
    sk->qd_target = calloc((size_t)nd, sizeof(double));
    sk->node_parent = calloc((size_t)nn, sizeof(int));
    sk->node_dof = calloc((size_t)nn, sizeof(int));
    sk->node_segment = calloc((size_t)nn, sizeof(int));
    sk->node_kin = calloc((size_t)nn, sizeof(int));
    sk->node_ref = calloc((size_t)nn * 3, sizeof(double));
    sk->node_anchor = calloc((size_t)nn * 3, sizeof(double));
    sk->node_axis = calloc((size_t)nn * 3, sizeof(double));
    sk->node_order = calloc((size_t)nn, sizeof(int));
    sk->node_boundary = calloc((size_t)nn, sizeof(int));
    if (def->space)
        sk->geom = calloc((size_t)nb, sizeof *sk->geom);
    if (!sk->spec || !sk->body || !sk->node_body || !sk->dof_joint || !sk->weld ||
        !sk->dof_name || !sk->dof_body || !sk->kinematic || !sk->q_target || !sk->qd_target ||
        !sk->node_parent || !sk->node_dof || !sk->node_segment || !sk->node_kin ||
        !sk->node_ref || !sk->node_anchor || !sk->node_axis || !sk->node_order || !sk->node_boundary || (def->space && !sk->geom)) {
        msyn_skeleton_destroy(sk);
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory"), NULL;
    }
    memcpy(sk->spec, def->bodies, sizeof *sk->spec * (size_t)nb);
    msyn_rot_frame(def->frame_rotation, def->frame_origin, sk->frame_rotation, &sk->has_frame);
    memcpy(sk->frame_origin, def->frame_origin, sizeof sk->frame_origin);
    sk->servo_fmax = def->servo_fmax;
    sk->lazy_kinematic = def->lazy_kinematic && !def->space; // geoms need every pose
    sk->predictive_stops = def->predictive_stops;
    sk->link_fraction = def->link_fraction;
    sk->quickstep_link_fraction = def->quickstep_link_fraction;
    sk->quickstep_link_inertia_fraction = def->quickstep_link_inertia_fraction;
    sk->quickstep_iterations = def->quickstep_iterations > 0 ? def->quickstep_iterations : 20;
    if (def->world) {
        sk->world = def->world;
    } else {
        sk->world = msyn_world_create(&sk->threading);
        if (!sk->world) {
            msyn_skeleton_destroy(sk);
            return msyn_fail(err, n, MSYN_ENOMEM, "skeleton: out of memory for its ODE world"), NULL;
        }
        sk->own_world = 1;
        dWorldSetGravity(sk->world, 0, 0, -def->gravity);
    }
    static const char *const root_dof[6] = {"root_tx", "root_ty", "root_tz",
                                            "root_yaw", "root_pitch", "root_roll"};
    for (int k = 0; k < 6; k++)
        snprintf(sk->dof_name[k], MSYN_SK_NAME, "%s", root_dof[k]);

    // Segment bodies at their centres of mass, identity orientation (reference pose).
    for (int b = 0; b < nb; b++) {
        const msyn_body_spec *s = &sk->spec[b];
        double m = s->mass;
        if (s->joint == MSYN_JOINT_HINGES)
            m *= 1 - def->link_fraction * (s->n_hinges - 1); // the links carry the rest
        double scale = m / s->mass;
        dMass dm;
        dMassSetZero(&dm);
        dMassSetParameters(&dm, m, 0, 0, 0, s->inertia[0] * scale, s->inertia[1] * scale,
                           s->inertia[2] * scale, 0, 0, 0);
        dBodyID body = dBodyCreate(sk->world);
        dBodySetMass(body, &dm);
        dBodySetPosition(body, s->com[0], s->com[1], s->com[2]);
        sk->body[b] = sk->node_body[b] = body;
        sk->node_segment[b] = b;
        sk->node_dof[b] = -1;
        memcpy(sk->node_ref + 3 * b, s->com, sizeof s->com);
        memcpy(sk->node_anchor + 3 * b, s->joint_pos, sizeof s->joint_pos);
        sk->node_parent[b] = s->parent;
        if (sk->geom) {
            double len = sqrt(s->seg[0] * s->seg[0] + s->seg[1] * s->seg[1] + s->seg[2] * s->seg[2]);
            dGeomID g;
            if (s->geom == MSYN_GEOM_BOX) {
                g = dCreateBox(def->space, s->box[0], s->box[1], s->box[2]);
            } else {
                double cl = len - 2 * s->radius;
                g = dCreateCapsule(def->space, s->radius, cl > 1e-3 ? cl : 1e-3);
            }
            dGeomSetBody(g, body);
            // Centre the shape on the segment (joint centre + seg/2), capsule along seg.
            double mid[3], off[3];
            for (int k = 0; k < 3; k++)
                mid[k] = s->joint_pos[k] + 0.5 * s->seg[k], off[k] = mid[k] - s->com[k];
            dGeomSetOffsetPosition(g, off[0], off[1], off[2]);
            if (s->geom == MSYN_GEOM_CAPSULE && len > 0) {
                // Rotate local z onto seg.
                double z[3] = {s->seg[0] / len, s->seg[1] / len, s->seg[2] / len}, r[9];
                msyn_rot_z_onto(z, r);
                dMatrix3 R = {r[0], r[1], r[2], 0, r[3], r[4], r[5], 0, r[6], r[7], r[8], 0};
                dGeomSetOffsetRotation(g, R);
            }
            sk->geom[b] = g;
        }
    }
    // Joints: hinge chains with link bodies at the joint centre, welds, DOF names.
    int d = MSYN_SK_ROOT_DOF, node = nb;
    for (int k = 0; k < 6; k++)
        sk->dof_body[k] = 0;
    for (int b = 1; b < nb; b++) {
        const msyn_body_spec *s = &sk->spec[b];
        dBodyID prev = sk->body[s->parent];
        int prev_node = s->parent;
        if (s->joint == MSYN_JOINT_FIXED) {
            dJointID j = dJointCreateFixed(sk->world, 0);
            dJointAttach(j, sk->body[b], prev);
            dJointSetFixed(j);
            sk->weld[b] = j;
            continue;
        }
        for (int h = 0; h < s->n_hinges; h++, d++) {
            dBodyID next;
            int next_node;
            if (h == s->n_hinges - 1) {
                next = sk->body[b], next_node = b;
            } else {
                // A link: small sphere-like mass at the joint centre.
                double m = def->link_fraction * s->mass, r = 0.02;
                dMass dm;
                dMassSetSphereTotal(&dm, m, r);
                next = dBodyCreate(sk->world);
                dBodySetMass(next, &dm);
                dBodySetPosition(next, s->joint_pos[0], s->joint_pos[1], s->joint_pos[2]);
                next_node = node++;
                sk->node_body[next_node] = next;
                sk->node_segment[next_node] = b;
                memcpy(sk->node_ref + 3 * next_node, s->joint_pos, sizeof s->joint_pos);
                memcpy(sk->node_anchor + 3 * next_node, s->joint_pos, sizeof s->joint_pos);
            }
            sk->node_parent[next_node] = prev_node;
            sk->node_dof[next_node] = d;
            memcpy(sk->node_axis + 3 * next_node, s->axis[h], sizeof s->axis[h]);
            dJointID j = dJointCreateHinge(sk->world, 0);
            dJointAttach(j, next, prev); // body1 = distal: + angle = + rotation of distal about axis
            dJointSetHingeAnchor(j, s->joint_pos[0], s->joint_pos[1], s->joint_pos[2]);
            dJointSetHingeAxis(j, s->axis[h][0], s->axis[h][1], s->axis[h][2]);
            dJointSetHingeParam(j, dParamLoStop, s->lo[h]);
            dJointSetHingeParam(j, dParamHiStop, s->hi[h]);
            sk->dof_joint[d] = j;
            sk->dof_body[d] = b;
            snprintf(sk->dof_name[d], MSYN_SK_NAME, "%.23s_%.23s", s->joint_name, s->dof_name[h]);
            prev = next, prev_node = next_node;
        }
    }
    // A parents-first order of the nodes for forward kinematics.
    char *done = calloc((size_t)nn, 1);
    if (!done) {
        msyn_skeleton_destroy(sk);
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory"), NULL;
    }
    for (int k = 0; k < nn;)
        for (int i = 0; i < nn; i++)
            if (!done[i] && (sk->node_parent[i] < 0 || done[sk->node_parent[i]]))
                done[i] = 1, sk->node_order[k++] = i;
    free(done);
    // Bodies and joints were made in the table's frame; carried rigidly into
    // the world's, the joints keep their zero angles (ODE stores them relative).
    if (sk->has_frame)
        msyn_skeleton_set_pose(sk, sk->q_target, NULL);
    msyn_skeleton_set_stepper(sk, def->stepper, sk->quickstep_iterations); // validated
    return sk;
}

int msyn_skeleton_find_body(const msyn_skeleton *sk, const char *name)
{
    for (int b = 0; b < sk->n_bodies; b++)
        if (!strcmp(sk->spec[b].name, name))
            return b;
    return -1;
}

int msyn_skeleton_find_dof(const msyn_skeleton *sk, const char *name)
{
    for (int d = 0; d < sk->n_dof; d++)
        if (!strcmp(sk->dof_name[d], name))
            return d;
    return -1;
}

dJointID msyn_skeleton_hinge(const msyn_skeleton *sk, const char *name)
{
    int d = msyn_skeleton_find_dof(sk, name);
    return d < 0 ? 0 : sk->dof_joint[d];
}

static void body_rot(dBodyID b, double r[9])
{
    const dReal *R = dBodyGetRotation(b);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r[3 * i + j] = R[4 * i + j];
}

// World position of a point given in reference-pose coordinates, rigidly attached to body b.
static void ref_point(const msyn_skeleton *sk, int b, const double p[3], double out[3])
{
    double r[9], v[3], w[3];
    body_rot(sk->body[b], r);
    const dReal *c = dBodyGetPosition(sk->body[b]);
    for (int k = 0; k < 3; k++)
        v[k] = p[k] - sk->spec[b].com[k];
    msyn_rot_apply(r, v, w);
    for (int k = 0; k < 3; k++)
        out[k] = c[k] + w[k];
}

double msyn_skeleton_dof(const msyn_skeleton *sk, int d)
{
    if (d >= MSYN_SK_ROOT_DOF)
        return dJointGetHingeAngle(sk->dof_joint[d]);
    if (d < 3) {
        double p[3], pf[3];
        ref_point(sk, 0, sk->spec[0].joint_pos, p);
        if (!sk->has_frame)
            return p[d];
        msyn_skeleton_to_frame(sk, p, 0, pf);
        return pf[d];
    }
    double rw[9], r[9], q[3];
    body_rot(sk->body[0], rw);
    if (sk->has_frame)
        msyn_rot_tmul(sk->frame_rotation, rw, r);
    else
        memcpy(r, rw, sizeof r);
    static const int zyx[3] = {2, 1, 0};
    msyn_rot_tait_bryan(r, zyx, q);
    return msyn_unwrap_near(q[d - 3], sk->q_target[d]);
}

void msyn_skeleton_joint_centre(const msyn_skeleton *sk, int b, double out[3])
{
    ref_point(sk, b, sk->spec[b].joint_pos, out);
}

void msyn_skeleton_distal_end(const msyn_skeleton *sk, int b, double out[3])
{
    double p[3];
    for (int k = 0; k < 3; k++)
        p[k] = sk->spec[b].joint_pos[k] + sk->spec[b].seg[k];
    ref_point(sk, b, p, out);
}

void msyn_skeleton_to_frame(const msyn_skeleton *sk, const double w[3], int is_vector,
                            double out[3])
{
    double v[3];
    for (int k = 0; k < 3; k++)
        v[k] = w[k] - (is_vector ? 0.0 : sk->frame_origin[k]);
    msyn_rot_tapply(sk->frame_rotation, v, out);
}

void msyn_skeleton_from_frame(const msyn_skeleton *sk, const double f[3], int is_vector,
                              double out[3])
{
    msyn_rot_apply(sk->frame_rotation, f, out);
    for (int k = 0; k < 3 && !is_vector; k++)
        out[k] += sk->frame_origin[k];
}

double msyn_skeleton_stop_violation(const msyn_skeleton *sk)
{
    double worst = 0.0;
    for (int d = MSYN_SK_ROOT_DOF; d < sk->n_dof; d++) {
        dJointID j = sk->dof_joint[d];
        if (!dJointIsEnabled(j))
            continue;
        int b = sk->dof_body[d], first = d;
        while (first > MSYN_SK_ROOT_DOF && sk->dof_body[first - 1] == b)
            first--;
        double lo = sk->spec[b].lo[d - first], hi = sk->spec[b].hi[d - first];
        if (sk->kinematic[d])
            lo = fmin(lo, sk->q_target[d]), hi = fmax(hi, sk->q_target[d]);
        double q = dJointGetHingeAngle(j), v = q < lo ? lo - q : q > hi ? q - hi : 0.0;
        worst = fmax(worst, v);
    }
    return worst;
}

double msyn_skeleton_total_mass(const msyn_skeleton *sk)
{
    double m = 0;
    for (int i = 0; i < sk->n_nodes; i++) {
        dMass dm;
        dBodyGetMass(sk->node_body[i], &dm);
        m += dm.mass;
    }
    return m;
}

// Masses for the stepper. dWorldStep solves the LCP exactly and takes links of
// nearly no mass and inertia (link_fraction, a 2 cm sphere's inertia: the
// segments are nearly the table's). QuickStep's Gauss-Seidel sweeps cannot
// carry impulses across a body thousands of times lighter than its neighbours,
// so under QuickStep each link takes quickstep_link_fraction of its segment's
// mass and quickstep_link_inertia_fraction of its principal inertia, the
// segment the rest.
static void set_masses(msyn_skeleton *sk)
{
    int quick = sk->stepper == MSYN_STEPPER_QUICKSTEP;
    double lf = quick ? sk->quickstep_link_fraction : sk->link_fraction;
    for (int i = 0; i < sk->n_nodes; i++) {
        const msyn_body_spec *s = &sk->spec[sk->node_segment[i]];
        if (s->joint != MSYN_JOINT_HINGES || s->n_hinges < 2)
            continue; // no links: the mass set at creation stands
        int links = s->n_hinges - 1;
        dMass dm;
        dMassSetZero(&dm);
        if (i < sk->n_bodies) { // the segment: the same computation as at creation for dWorldStep
            double m = s->mass * (1 - lf * links);
            double scale = quick ? 1 - sk->quickstep_link_inertia_fraction * links : m / s->mass;
            dMassSetParameters(&dm, m, 0, 0, 0, s->inertia[0] * scale, s->inertia[1] * scale,
                               s->inertia[2] * scale, 0, 0, 0);
        } else if (quick) {
            double fi = sk->quickstep_link_inertia_fraction;
            dMassSetParameters(&dm, lf * s->mass, 0, 0, 0, fi * s->inertia[0],
                               fi * s->inertia[1], fi * s->inertia[2], 0, 0, 0);
        } else {
            dMassSetSphereTotal(&dm, lf * s->mass, 0.02);
        }
        dBodyID b = sk->node_body[i];
        int kinematic = dBodyIsKinematic(b);
        dBodySetMass(b, &dm);
        if (kinematic) // dBodySetMass gives a kinematic body its inverse mass back
            dBodySetKinematic(b);
    }
}

int msyn_skeleton_set_stepper(msyn_skeleton *sk, msyn_stepper stepper, int quickstep_iterations)
{
    if ((stepper != MSYN_STEPPER_STEP && stepper != MSYN_STEPPER_QUICKSTEP) ||
        (stepper == MSYN_STEPPER_QUICKSTEP && quickstep_iterations < 1))
        return MSYN_EINVAL;
    if (quickstep_iterations > 0)
        sk->quickstep_iterations = quickstep_iterations;
    if (stepper != sk->stepper || stepper == MSYN_STEPPER_QUICKSTEP) {
        sk->stepper = stepper;
        set_masses(sk);
    }
    return 0;
}

void msyn_skeleton_world_step(msyn_skeleton *sk, double dt)
{
    if (sk->stepper == MSYN_STEPPER_QUICKSTEP) {
        // set each step: a borrowed world may be stepped by its host with another count
        dWorldSetQuickStepNumIterations(sk->world, sk->quickstep_iterations);
        dWorldQuickStep(sk->world, dt);
    } else {
        dWorldStep(sk->world, dt);
    }
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

// Forward kinematics over the node tree in parents-first order; only_kin
// restricts it to kinematic nodes (whose parents are kinematic too).
static void place(msyn_skeleton *sk, const double *q, const double *qd, int only_kin,
                  int boundary_only)
{
    int nn = sk->n_nodes;
    double stack[64 * 18], *buf = stack;
    if (nn > 64 && !(buf = malloc(sizeof(double) * (size_t)nn * 18)))
        return;
    double *rot = buf, *pos = buf + 9 * nn, *om = buf + 12 * nn, *vel = buf + 15 * nn;
    for (int oi = 0; oi < nn; oi++) {
        int i = sk->node_order[oi], p = sk->node_parent[i];
        if ((only_kin && !sk->node_kin[i]) || (boundary_only && sk->node_boundary[i] == 0))
            continue;
        const double *ref = sk->node_ref + 3 * i, *anc = sk->node_anchor + 3 * i;
        double *R = rot + 9 * i, *P = pos + 3 * i, *W = om + 3 * i, *V = vel + 3 * i;
        if (p < 0) {
            // Root: R = Rz Ry Rx about its joint centre, which sits at q[0..2].
            double a[9], b[9], c[9], ab[9];
            msyn_rot_coord(2, q[3], a), msyn_rot_coord(1, q[4], b), msyn_rot_coord(0, q[5], c);
            msyn_rot_mul(a, b, ab), msyn_rot_mul(ab, c, R);
            double v[3] = {ref[0] - anc[0], ref[1] - anc[1], ref[2] - anc[2]}, w[3], wxr[3];
            msyn_rot_apply(R, v, w);
            // omega = yaw' z + pitch' (Rz y) + roll' (Rz Ry x)
            double r0 = qd ? qd[3] : 0, r1 = qd ? qd[4] : 0, r2 = qd ? qd[5] : 0;
            double ey[3] = {-sin(q[3]), cos(q[3]), 0}, ex[3] = {ab[0], ab[3], ab[6]};
            for (int k = 0; k < 3; k++) {
                P[k] = q[k] + w[k];
                W[k] = r0 * (k == 2) + r1 * ey[k] + r2 * ex[k];
            }
            cross(W, w, wxr);
            for (int k = 0; k < 3; k++)
                V[k] = (qd ? qd[k] : 0) + wxr[k];
            if (sk->has_frame) { // ... in the skeleton's frame; into the world's
                double Rf[9], Pw[3], Ww[3], Vw[3];
                memcpy(Rf, R, sizeof Rf);
                msyn_rot_mul(sk->frame_rotation, Rf, R);
                msyn_skeleton_from_frame(sk, P, 0, Pw);
                msyn_skeleton_from_frame(sk, W, 1, Ww);
                msyn_skeleton_from_frame(sk, V, 1, Vw);
                memcpy(P, Pw, sizeof Pw), memcpy(W, Ww, sizeof Ww), memcpy(V, Vw, sizeof Vw);
            }
        } else {
            const double *Rp = rot + 9 * p;
            int d = sk->node_dof[i];
            double axw[3] = {0, 0, 0}, rate = 0;
            if (d >= 0) {
                double Rl[9];
                const double *ax = sk->node_axis + 3 * i;
                msyn_rot_axis_angle(ax, q[d], Rl);
                msyn_rot_mul(Rp, Rl, R);
                msyn_rot_apply(Rp, ax, axw);
                rate = qd ? qd[d] : 0;
            } else {
                memcpy(R, Rp, sizeof(double) * 9);
            }
            const double *pref = sk->node_ref + 3 * p;
            double pr[3] = {anc[0] - pref[0], anc[1] - pref[1], anc[2] - pref[2]};
            double rr[3] = {ref[0] - anc[0], ref[1] - anc[1], ref[2] - anc[2]};
            double aw[3], cr[3], bw[3], c2[3];
            msyn_rot_apply(Rp, pr, aw);
            cross(om + 3 * p, aw, cr);
            for (int k = 0; k < 3; k++)
                W[k] = om[3 * p + k] + rate * axw[k];
            msyn_rot_apply(R, rr, bw);
            cross(W, bw, c2);
            for (int k = 0; k < 3; k++) {
                P[k] = pos[3 * p + k] + aw[k] + bw[k];
                V[k] = vel[3 * p + k] + cr[k] + c2[k];
            }
        }
        if (boundary_only && sk->node_boundary[i] != 1)
            continue; // an ancestor of a boundary body: needed for the FK only
        dBodyID body = sk->node_body[i];
        double qu[4];
        msyn_rot_to_quat(R, qu);
        dQuaternion dq = {qu[0], qu[1], qu[2], qu[3]};
        dBodySetQuaternion(body, dq);
        dBodySetPosition(body, P[0], P[1], P[2]);
        dBodySetLinearVel(body, V[0], V[1], V[2]);
        dBodySetAngularVel(body, W[0], W[1], W[2]);
    }
    if (buf != stack)
        free(buf);
}

void msyn_skeleton_set_pose(msyn_skeleton *sk, const double *q, const double *qd)
{
    place(sk, q, qd, 0, 0);
}

void msyn_skeleton_place_kinematic(msyn_skeleton *sk, const double *q, const double *qd,
                                   int boundary_only)
{
    place(sk, q, qd, 1, boundary_only);
}
