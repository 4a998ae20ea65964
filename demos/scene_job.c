#include "scene_job.h"
#include "bench_arm.h"
#include "contact.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define M(i) "m" #i "_activation", "m" #i "_force_N", "m" #i "_length_m"
const char *const msyn_scene_log_names[MSYN_SCENE_LOG_COLS] = {
    "time_s", "shoulder_flexion_deg", "elbow_flexion_deg", "wrist_flexion_deg",
    M(1), M(2), M(3), M(4), M(5), M(6),
    "contacts", "arm_box_contacts", "arm_pendulum_contacts", "energy_J", "muscle_work_J"};
#undef M

msyn_scene_job_def msyn_default_scene_job_def(void)
{
    msyn_scene_job_def d = {.dt = 1e-3, .duration = 6.0, .rate = 100, .period = 1.5, .push = 0.5,
                            .activation = {0.8, 0, 0, 0.4, 0, 0},
                            .rest = {0.02, 0.02, 0.02, 0.02, 0.02, 0.02}, .friction = 0.6};
    d.scene = msyn_default_scene_def();
    return d;
}

void msyn_scene_job_free(msyn_scene_job_result *res)
{
    free(res->log);
    memset(res, 0, sizeof *res);
}

// Classifies each contact: arm against a box, against the bob, box against box.
typedef struct observer {
    const msyn_scene *sc;
    dGeomID arm[MSYN_BENCH_LINKS];
    msyn_scene_job_result *res;
    int arm_touched;
} observer;

static int is_arm(const observer *o, dGeomID g)
{
    return g == o->arm[0] || g == o->arm[1] || g == o->arm[2];
}

static int is_box(const observer *o, dGeomID g)
{
    for (int i = 0; i < o->sc->n_boxes; i++)
        if (g == o->sc->box_geom[i])
            return 1;
    return 0;
}

static void on_contact(void *ctx, dGeomID a, dGeomID b, const dContactGeom *c)
{
    (void)c;
    observer *o = ctx;
    if (is_arm(o, b)) {
        dGeomID t = a;
        a = b;
        b = t;
    }
    if (is_arm(o, a)) {
        o->arm_touched = 1;
        if (is_box(o, b))
            o->res->arm_box_contacts++;
        else if (b == o->sc->bob_geom)
            o->res->arm_pendulum_contacts++;
    } else if (is_box(o, a) && is_box(o, b)) {
        o->res->box_box_contacts++;
    }
}

static const char *const link_names[MSYN_BENCH_LINKS] = {"upper_arm", "forearm", "hand"};
static const char *const record_curves[6] = {"shoulder_deg", "elbow_deg", "wrist_deg",
                                             "activation_shoulder", "activation_elbow",
                                             "activation_wrist"};

// The bodies to record: arm links, boxes, bob; their ODE bodies into body[].
static int record_init(run_bodies *rb, const observer *o, const msyn_bench_arm *arm, dBodyID *body,
                       char *err, size_t n)
{
    const msyn_scene *sc = o->sc;
    msyn_gltf_body b[MSYN_BENCH_LINKS + MSYN_SCENE_MAX_BOXES + 1];
    int nb = 0, rc = 0;
    for (int i = 0; i < MSYN_BENCH_LINKS && !rc; i++, nb++) {
        rc = msyn_gltf_body_from_geom(o->arm[i], link_names[i], b + nb, err, n);
        b[nb].activation_curve = 3 + i;
        body[nb] = arm->body[i];
        snprintf(b[nb].name, sizeof b[nb].name, "r_%s", link_names[i]);
        run_bodies_paint(b + nb);
    }
    for (int i = 0; i < sc->n_boxes && !rc; i++, nb++) {
        char name[32];
        snprintf(name, sizeof name, "box_%d", i + 1);
        rc = msyn_gltf_body_from_geom(sc->box_geom[i], name, b + nb, err, n);
        b[nb].group = MSYN_GLTF_PROP;
        run_bodies_paint(b + nb);
        b[nb].color[2] = i % 2 ? 0.3 : 0.55; // alternate shades: the stack's boxes apart
        body[nb] = sc->box[i];
    }
    if (!rc) {
        rc = msyn_gltf_body_from_geom(sc->bob_geom, "pendulum_bob", b + nb, err, n);
        b[nb].group = MSYN_GLTF_PROP;
        run_bodies_paint(b + nb);
        b[nb].color[0] = 0.6, b[nb].color[1] = 0.6, b[nb].color[2] = 0.65;
        body[nb++] = sc->bob;
    }
    if (!rc && run_bodies_init(rb, b, nb, record_curves, 6, 3))
        rc = msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    return rc;
}

static int record_row(run_bodies *rb, const dBodyID *body, const double *log_row)
{
    double pos[3 * (MSYN_BENCH_LINKS + MSYN_SCENE_MAX_BOXES + 1)];
    double quat[4 * (MSYN_BENCH_LINKS + MSYN_SCENE_MAX_BOXES + 1)], cv[6] = {0};
    msyn_gltf_sample_bodies(body, rb->n_bodies, pos, quat);
    for (int j = 0; j < 3; j++)
        cv[j] = log_row[1 + j];
    for (int m = 0; m < MSYN_ARM_MUSCLES; m++) {
        int d = msyn_arm_muscle_dof[m];
        cv[3 + d] = fmax(cv[3 + d], log_row[4 + 3 * m]);
    }
    return run_bodies_add(rb, log_row[0], pos, quat, cv);
}

int msyn_scene_job_run(const msyn_scene_job_def *def, msyn_scene_job_result *res, char *err,
                       size_t n)
{
    memset(res, 0, sizeof *res);
    if (!(def->dt > 0 && def->dt <= 0.01) || !(def->duration >= 0) || !isfinite(def->duration) ||
        !(def->rate > 0 && def->rate <= 1 / def->dt) || !(def->period > 0) || !(def->push >= 0))
        return msyn_fail(err, n, MSYN_EINVAL,
                         "scene: dt in (0, 0.01] s, duration >= 0, rate in (0, 1/dt], period > 0");
    for (int i = 0; i < MSYN_ARM_MUSCLES; i++)
        if (!(def->activation[i] >= 0 && def->activation[i] <= 1 && def->rest[i] >= 0 &&
              def->rest[i] <= 1))
            return msyn_fail(err, n, MSYN_EINVAL, "scene: activations of m%d must be in [0, 1]", i + 1);
    int rows = (int)floor(def->duration * def->rate + 1e-9) + 1;
    res->log = calloc((size_t)rows * MSYN_SCENE_LOG_COLS, sizeof(double));
    if (!res->log)
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");

    msyn_bench_arm arm;
    if (msyn_bench_arm_create(&arm)) {
        msyn_scene_job_free(res);
        return msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
    }
    // a little global softness: no singular LCP when hinge stops and contacts act together
    dWorldSetCFM(arm.world, 1e-7);
    dSpaceID space = dHashSpaceCreate(0);
    msyn_scene sc;
    observer ob = {.sc = &sc, .res = res};
    for (int i = 0; i < MSYN_BENCH_LINKS; i++)
        ob.arm[i] = msyn_scene_add_capsule(space, arm.body[i], msyn_bench_radius[i],
                                           msyn_bench_length[i]);
    msyn_model *model = msyn_arm_model_create(arm.joint, err, n);
    msyn_state *st = model ? msyn_state_create(model) : NULL;
    msyn_contacts ct;
    memset(&ct, 0, sizeof ct);
    int rc = model ? (st ? 0 : msyn_fail(err, n, MSYN_ENOMEM, "out of memory")) : MSYN_EINVAL;
    int have_scene = 0;
    if (!rc)
        rc = msyn_scene_create(&sc, arm.world, space, &def->scene, err, n);
    have_scene = !rc;
    if (!rc) {
        msyn_contact_def cd = msyn_default_contact_def();
        cd.friction = def->friction;
        cd.soft_cfm = 1e-4; // a little give keeps the box stack's LCP well posed
        cd.max_contacts = 4;
        rc = msyn_contacts_init(&ct, arm.world, space, &cd, err, n);
        ct.on_contact = on_contact;
        ct.ctx = &ob;
    }
    dBodyID rec_body[MSYN_BENCH_LINKS + MSYN_SCENE_MAX_BOXES + 1];
    if (!rc && def->record)
        rc = record_init(def->record, &ob, &arm, rec_body, err, n);
    res->all_finite = 1;
    res->min_activation = INFINITY;
    res->max_activation = -INFINITY;
    double work = 0, t = 0;
    res->energy0 = msyn_bench_arm_energy(&arm) + (have_scene ? msyn_scene_energy(&sc) : 0);
    long total_steps = lround(def->duration / def->dt);
    int every = (int)lround(1.0 / (def->rate * def->dt));
    if (every < 1)
        every = 1;
    for (long s = 0; !rc && s <= total_steps; s++) {
        t = s * def->dt;
        double ph = fmod(t, def->period);
        msyn_set_activations(st, ph < def->push ? def->activation : def->rest);
        ob.arm_touched = 0;
        int contacts = msyn_contacts_collide(&ct);
        if (msyn_apply(model, st, def->dt)) {
            rc = msyn_fail(err, n, MSYN_EDIVERGED, "scene: t = %.3f s: the muscle state diverged", t);
            break;
        }
        double e = msyn_bench_arm_energy(&arm) + msyn_scene_energy(&sc);
        res->steps_with_arm_contact += ob.arm_touched;
        for (int i = 0; i < MSYN_ARM_MUSCLES; i++) {
            double a = st->activation[i], f = st->force[i];
            if (!isfinite(a) || !isfinite(f) || !isfinite(st->fiber_length[i]))
                res->all_finite = 0;
            res->min_activation = fmin(res->min_activation, a);
            res->max_activation = fmax(res->max_activation, a);
            res->max_force_N = fmax(res->max_force_N, fabs(f));
        }
        if (!isfinite(e))
            res->all_finite = 0;
        double excess = e - res->energy0 - work;
        if (excess > res->max_excess_J)
            res->max_excess_J = excess;
        if (s % every == 0 && res->n_rows < rows) {
            double *r = res->log + (size_t)res->n_rows++ * MSYN_SCENE_LOG_COLS;
            int c = 0;
            r[c++] = t;
            for (int j = 0; j < MSYN_BENCH_LINKS; j++)
                r[c++] = dJointGetHingeAngle(arm.joint[j]) * 180 / M_PI;
            for (int i = 0; i < MSYN_ARM_MUSCLES; i++) {
                r[c++] = st->activation[i];
                r[c++] = st->force[i];
                r[c++] = st->fiber_length[i];
            }
            r[c++] = contacts;
            r[c++] = (double)res->arm_box_contacts;
            r[c++] = (double)res->arm_pendulum_contacts;
            r[c++] = e;
            r[c++] = work;
            if (def->record && record_row(def->record, rec_body, r))
                rc = msyn_fail(err, n, MSYN_ENOMEM, "out of memory");
        }
        // the muscles' work over this step: net torque on each hinge times its rate
        for (int j = 0; j < st->n_joints; j++)
            work += st->joint_torque[j] * st->joint_rate[j] * def->dt;
        dWorldStep(arm.world, def->dt);
        msyn_contacts_clear(&ct);
        if (!res->all_finite)
            rc = msyn_fail(err, n, MSYN_EDIVERGED, "scene: t = %.3f s: a non-finite value", t);
    }
    msyn_contacts_free(&ct);
    if (have_scene)
        msyn_scene_destroy(&sc);
    dSpaceDestroy(space);
    msyn_state_destroy(st);
    msyn_model_destroy(model);
    msyn_bench_arm_destroy(&arm);
    if (rc)
        msyn_scene_job_free(res);
    return rc;
}
