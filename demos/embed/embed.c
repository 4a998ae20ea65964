// msyn in a host's own ODE world: two muscles on the host's hinge, driven by
// two synergy coefficients. Build: cc -std=c11 embed.c $(pkg-config --cflags --libs msyn)
// (make test builds it so against a staged install and runs it).
#include <math.h>
#include <msyn/msyn.h>
#include <ode/ode.h>
#include <stdio.h>

int main(void)
{
    dInitODE2(0);
    dWorldID world = dWorldCreate();
    dWorldSetGravity(world, 0, 0, -9.81);
    dBodyID forearm = dBodyCreate(world); // hangs from a fixed elbow at z = 1
    dMass mass;
    dMassSetCapsuleTotal(&mass, 1.5, 3, 0.035, 0.3);
    dBodySetMass(forearm, &mass);
    dBodySetPosition(forearm, 0, 0, 0.85);
    dJointID elbow = dJointCreateHinge(world, 0);
    dJointAttach(elbow, forearm, 0);
    dJointSetHingeAnchor(elbow, 0, 0, 1.0);
    dJointSetHingeAxis(elbow, 0, -1, 0); // positive angle: forearm swings to +x
    dJointSetHingeParam(elbow, dParamLoStop, 0.0); // anatomical range 0..150 deg
    dJointSetHingeParam(elbow, dParamHiStop, 150 * M_PI / 180);

    msyn_muscle_def m[2] = {msyn_default_muscle_def(), msyn_default_muscle_def()};
    m[0].name = "flexor", m[0].joint = elbow;                    // a biceps
    m[1].name = "extensor", m[1].joint = elbow, m[1].moment_arm = -0.022; // a triceps
    const double W[2 * 2] = {1.0, 0.2,  // flexor: mostly synergy 1
                             0.1, 0.9}; // extensor: mostly synergy 2
    msyn_model_def def = msyn_default_model_def();
    def.muscles = m, def.n_muscles = 2, def.synergies = W, def.n_synergies = 2;
    char err[256];
    msyn_model *model = msyn_model_create(&def, err, sizeof err);
    if (!model)
        return fprintf(stderr, "embed: %s\n", err), 1;
    msyn_state *state = msyn_state_create(model);

    for (int step = 0; step <= 2000; step++) { // 2 s at 1 ms
        double t = step * 0.001, c[2] = {t < 1.0 ? 0.3 : 0.0, t < 1.0 ? 0.0 : 0.3};
        msyn_set_synergy_coeffs(model, state, c, MSYN_INPUT_EXCITATION);
        if (msyn_apply(model, state, 0.001)) // before every dWorldStep
            return fprintf(stderr, "embed: diverged at t = %.3f s\n", t), 1;
        dWorldStep(world, 0.001);
        if (step % 500 == 0)
            printf("t %.1f s  elbow %6.1f deg  flexor %6.1f N  extensor %6.1f N\n", t,
                   dJointGetHingeAngle(elbow) * 180 / M_PI, state->force[0], state->force[1]);
    }
    msyn_state_destroy(state);
    msyn_model_destroy(model);
    dWorldDestroy(world);
    dCloseODE();
    return 0;
}
