// Snapshot, step, restore, step again: the two trajectories agree bit for bit.
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "arm_muscles.h"
#include "bench_arm.h"
#include "muscle_layer.h"
#include "snapshot.h"

enum { STEPS = 1000, PER_STEP = 3 * 13 + 6 * 3 };

static void run(msyn_bench_arm *arm, const msyn_model *m, msyn_state *st, int s0, double *out)
{
    for (int s = 0; s < STEPS; s++) {
        double u[6];
        for (int i = 0; i < 6; i++)
            u[i] = 0.5 + 0.5 * sin(0.01 * (s0 + s) + i);
        msyn_set_excitations(st, u);
        assert_int_equal(msyn_apply(m, st, 0.001), 0);
        dWorldStep(arm->world, 0.001);
        double *o = out + (size_t)s * PER_STEP;
        for (int b = 0; b < 3; b++) {
            memcpy(o, dBodyGetPosition(arm->body[b]), 3 * sizeof(double));
            memcpy(o + 3, dBodyGetQuaternion(arm->body[b]), 4 * sizeof(double));
            memcpy(o + 7, dBodyGetLinearVel(arm->body[b]), 3 * sizeof(double));
            memcpy(o + 10, dBodyGetAngularVel(arm->body[b]), 3 * sizeof(double));
            o += 13;
        }
        for (int i = 0; i < 6; i++) {
            o[0] = st->force[i], o[1] = st->activation[i], o[2] = st->fiber_length[i];
            o += 3;
        }
    }
}

static void restore_reruns_bitwise(void **s)
{
    (void)s;
    msyn_bench_arm arm;
    assert_int_equal(msyn_bench_arm_create(&arm), 0);
    char err[200];
    msyn_model *m = msyn_arm_model_create(arm.joint, err, sizeof err);
    assert_non_null(m);
    msyn_state *st = msyn_state_create(m);
    double *a = malloc(sizeof(double) * STEPS * PER_STEP), *b = malloc(sizeof(double) * STEPS * PER_STEP);

    run(&arm, m, st, 0, a); // get the arm moving first
    dBodyID bodies[8];
    int n = msyn_collect_bodies(arm.body[1], bodies, 8);
    assert_int_equal(n, 3);
    msyn_snapshot *snap = msyn_snapshot_create(bodies, n, m);
    assert_non_null(snap);
    msyn_snapshot_save(snap, st);
    run(&arm, m, st, STEPS, a);
    msyn_snapshot_restore(snap, st);
    run(&arm, m, st, STEPS, b);
    assert_memory_equal(a, b, sizeof(double) * STEPS * PER_STEP);
    // and the motion was not trivial
    assert_true(fabs(a[0] - a[(size_t)(STEPS - 1) * PER_STEP]) > 1e-3);

    msyn_snapshot_destroy(snap);
    free(a);
    free(b);
    msyn_state_destroy(st);
    msyn_model_destroy(m);
    msyn_bench_arm_destroy(&arm);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(restore_reruns_bitwise)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
