// msyn export: a run folder's bodies (bodies.json + bodies.csv) as glTF 2.0 binary.
#include "cli.h"
#include "errors.h"
#include "run_bodies.h"

#include <getopt.h>
#include <stdio.h>

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: msyn export RUN_DIR --glb OUT.glb\n\n"
            "The bodies of a run (RUN_DIR/bodies.json + bodies.csv, written by demo, pipeline,\n"
            "simulate, throw, scene and the game example) as one glTF 2.0 binary file: every body\n"
            "a node with its shape's mesh (capsule, box, sphere, cylinder), animated by translation\n"
            "and rotation keyframes at the run's sample rate; a replay's recorded motion as a\n"
            "translucent second skeleton; flexion angles and muscle activations as curves in\n"
            "extras (README, \"See it in 3-D\"). Exit 2 if the folder's files are missing or\n"
            "do not agree (the message names the file).\n"
            "  --glb OUT.glb   the file to write\n");
}

int msyn_cmd_export(int argc, char **argv)
{
    const char *glb = NULL;
    static const struct option opts[] = {{"glb", required_argument, 0, 'g'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    optind = 1;
    for (int c; (c = getopt_long(argc, argv, "h", opts, NULL)) != -1;) {
        if (c == 'g')
            glb = optarg;
        else if (c == 'h')
            return help(stdout), MSYN_EXIT_OK;
        else
            return help(stderr), MSYN_EXIT_BAD_INPUT;
    }
    if (optind + 1 != argc || !glb) {
        fprintf(stderr, "msyn export: %s\n", !glb ? "--glb OUT.glb is required" : "give one RUN_DIR");
        return MSYN_EXIT_BAD_INPUT;
    }
    char err[1024];
    run_bodies rb;
    int rc = run_bodies_read(&rb, argv[optind], err, sizeof err);
    if (rc) {
        fprintf(stderr, "msyn export: %s\n", err);
        return rc == MSYN_ENOMEM ? MSYN_EXIT_INTERNAL : MSYN_EXIT_BAD_INPUT;
    }
    msyn_gltf_motion m = run_bodies_motion(&rb);
    rc = msyn_gltf_write(&m, glb, err, sizeof err);
    if (rc)
        fprintf(stderr, "msyn export: %s\n", err);
    else
        printf("wrote %s (%d bodies, %d samples)\n", glb, rb.n_bodies, rb.n_samples);
    run_bodies_free(&rb);
    return rc == MSYN_EINVAL ? MSYN_EXIT_BAD_INPUT : rc ? MSYN_EXIT_INTERNAL : MSYN_EXIT_OK;
}
