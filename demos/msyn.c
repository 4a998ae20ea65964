// msyn: the command-line tool. One program, one subcommand per job.
#include "cli.h"

#include <stdio.h>
#include <string.h>

static const struct {
    const char *name;
    msyn_command_fn fn;
    const char *summary;
} commands[] = {
    {"demo", msyn_cmd_demo, "the main job on the bundled data: table + figures"},
    {"bvh", msyn_cmd_bvh, "BVH mocap -> right-arm flexion trajectory CSV (and all 32 DOF)"},
    {"c3d", msyn_cmd_c3d, "C3D motion capture: list labels, markers and analog channels to CSV"},
    {"angles", msyn_cmd_angles, "C3D markers -> right-arm joint angles (ISB frames) as target/kinematics CSV"},
    {"replay", msyn_cmd_replay, "kinematic replay of a BVH on the skeleton, contact sheet PNG"},
    {"extract", msyn_cmd_extract, "EMG chain + NMF -> W, C, VAF, figures"},
    {"simulate", msyn_cmd_simulate, "forward simulation from activations, excitations or synergies"},
    {"pipeline", msyn_cmd_pipeline, "extract -> replay -> calibrate -> adapt on your target and EMG/synergies"},
    {"scene", msyn_cmd_scene, "muscle-driven arm striking a box stack and a pendulum, stability log"},
    {"throw", msyn_cmd_throw, "ball throw to a target distance by adapting C(t) and the release time"},
    {"atlas", msyn_cmd_atlas, "throw atlas: throws fitted over a grid of target distances and heights"},
    {"batch", msyn_cmd_batch, "many pipeline runs from a manifest, in parallel, with a summary"},
    {"twin", msyn_cmd_twin, "generate a recorded-twin data set with known truth"},
    {"export", msyn_cmd_export, "a run folder's bodies as glTF 2.0 (.glb), animated"},
    {"view", msyn_cmd_view, "a run folder in one self-contained 3-D HTML viewer page"},
};

static void usage(FILE *fp)
{
    fprintf(fp, "usage: msyn COMMAND [OPTIONS]   (msyn COMMAND --help for its options)\n\n"
                "Muscle-synergy control of rigid-body characters in ODE.\n\ncommands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(fp, "  %-10s %s\n", commands[i].name, commands[i].summary);
    fprintf(fp, "\nexit status: 0 success, 1 internal failure, 2 bad input\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return MSYN_EXIT_BAD_INPUT;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return MSYN_EXIT_OK;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(argv[1], commands[i].name))
            return commands[i].fn(argc - 1, argv + 1);
    fprintf(stderr, "msyn: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return MSYN_EXIT_BAD_INPUT;
}
