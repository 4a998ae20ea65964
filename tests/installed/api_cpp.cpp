// The installed API from C++17: only <msyn/msyn.h> and <ode/ode.h>, linked to
// libmsyn.so through pkg-config (make test builds it against a staged install).
// The 21-body skeleton in the program's own world, every DOF kinematic but the
// three right-arm flexions, the six default muscles on them: a biceps-only
// excitation must flex the elbow, a triceps-only one must extend it, and a
// bad definition must come back as MSYN_EINVAL with a message, not an abort.
#include <msyn/msyn.h>
#include <ode/ode.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace {

struct world_deleter {
    void operator()(dxWorld *w) const { dWorldDestroy(w); }
};
struct skeleton_deleter {
    void operator()(msyn_skeleton *s) const { msyn_skeleton_destroy(s); }
};
struct model_deleter {
    void operator()(msyn_model *m) const { msyn_model_destroy(m); }
};
struct state_deleter {
    void operator()(msyn_state *s) const { msyn_state_destroy(s); }
};

// Elbow flexion (deg) after 0.3 s of excitation u on muscle m (0-based), from rest.
double elbow_after(msyn_skeleton *sk, const msyn_model *model, msyn_state *st,
                   msyn_snapshot *start, int m)
{
    msyn_snapshot_restore(start, st);
    std::vector<double> u(MSYN_ARM_MUSCLES, 0.0);
    u[m] = 0.6;
    const double dt = 0.002;
    char err[256];
    for (int k = 0; k < 150; k++) {
        msyn_set_excitations(st, u.data());
        msyn_skeleton_drive(sk, dt);
        if (msyn_apply(model, st, dt) || msyn_skeleton_step(sk, dt, err, sizeof err))
            return NAN;
    }
    int d = msyn_skeleton_find_dof(sk, "r_elbow_flexion");
    return msyn_skeleton_dof(sk, d) * 180.0 / M_PI;
}

} // namespace

int main()
{
    if (std::string(msyn_version()) != std::to_string(MSYN_VERSION_MAJOR) + "." +
                                            std::to_string(MSYN_VERSION_MINOR) + "." +
                                            std::to_string(MSYN_VERSION_PATCH)) {
        std::fprintf(stderr, "api_cpp: library %s, headers %d.%d.%d\n", msyn_version(),
                     MSYN_VERSION_MAJOR, MSYN_VERSION_MINOR, MSYN_VERSION_PATCH);
        return 1;
    }
    dInitODE2(0);
    char err[256];
    int failed = 0;
    {
        std::unique_ptr<dxWorld, world_deleter> world(dWorldCreate());
        dWorldSetGravity(world.get(), 0, 0, -9.81);
        std::unique_ptr<msyn_skeleton, skeleton_deleter> sk(
            msyn_skeleton_create_default(1.86, 72.0, world.get(), err, sizeof err));
        if (!sk)
            return std::fprintf(stderr, "api_cpp: %s\n", err), 1;
        if (msyn_skeleton_set_all_kinematic_except(sk.get(), msyn_skeleton_flexion_dofs))
            return std::fprintf(stderr, "api_cpp: flexion DOF not found\n"), 1;
        // Elbow at 60 degrees, the rest in the reference pose.
        std::vector<double> q(sk->n_dof, 0.0);
        q[msyn_skeleton_find_dof(sk.get(), "r_elbow_flexion")] = 60.0 * M_PI / 180.0;
        msyn_skeleton_set_targets(sk.get(), q.data(), nullptr);
        msyn_skeleton_set_pose(sk.get(), q.data(), nullptr);

        dJointID joints[MSYN_ARM_DOFS];
        for (int j = 0; j < MSYN_ARM_DOFS; j++)
            joints[j] = msyn_skeleton_hinge(sk.get(), msyn_skeleton_flexion_dofs[j]);
        std::unique_ptr<msyn_model, model_deleter> model(
            msyn_arm_model_create(joints, err, sizeof err));
        if (!model)
            return std::fprintf(stderr, "api_cpp: %s\n", err), 1;
        std::unique_ptr<msyn_state, state_deleter> st(msyn_state_create(model.get()));
        msyn_snapshot *start = msyn_snapshot_create(sk->node_body, sk->n_nodes, model.get());
        msyn_snapshot_save(start, st.get());
        int biceps = msyn_model_find_muscle(model.get(), "m3");
        int triceps = msyn_model_find_muscle(model.get(), "m4");
        double flexed = elbow_after(sk.get(), model.get(), st.get(), start, biceps);
        double extended = elbow_after(sk.get(), model.get(), st.get(), start, triceps);
        std::printf("api_cpp: msyn %s; elbow from 60.0 deg: biceps -> %.1f deg, triceps -> %.1f deg\n",
                    msyn_version(), flexed, extended);
        if (!(flexed > 70.0) || !(extended < 50.0))
            failed = 1;
        msyn_snapshot_destroy(start);

        // A muscle on no joint: refused with a message naming it.
        msyn_muscle_def bad = msyn_default_muscle_def();
        bad.name = "loose";
        msyn_model_def def = msyn_default_model_def();
        def.muscles = &bad;
        def.n_muscles = 1;
        err[0] = '\0';
        if (msyn_model_create(&def, err, sizeof err) || !std::strstr(err, "loose"))
            failed = 1;
        std::printf("api_cpp: bad definition -> \"%s\"\n", err);
    }
    dCloseODE();
    return failed;
}
