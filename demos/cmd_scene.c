// msyn scene: the muscle-driven bench arm strikes a stack of boxes and a
// hanging pendulum; the muscles' activations, forces and lengths, the contacts
// and the energy account are logged through every impact.
#include "cli.h"
#include "csv_table.h"
#include "json_file.h"
#include "scene_job.h"

#include <getopt.h>
#include <json.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: msyn scene [--duration S] [--friction MU] [--boxes N] [--period S]\n"
            "                  [--push S] [--glb FILE.glb] --out DIR\n\n"
            "The bench arm's six muscles swing it (m1 0.8, m4 0.4 for --push s every --period s)\n"
            "into a stack of boxes and a hanging pendulum; writes DIR/scene.csv (angles, per\n"
            "muscle activation/force/length, contacts, energy, muscle work at 100 Hz) and\n"
            "DIR/scene.json (contact counts, energy bound, activation and force ranges), and\n"
            "DIR/bodies.json + bodies.csv (every body's pose at 100 Hz: `msyn export`, `msyn view`).\n"
            "  --duration S   simulated time (default 6)\n"
            "  --friction MU  Coulomb friction of every contact (default 0.6)\n"
            "  --boxes N      boxes in the stack, 0..16 (default 6)\n"
            "  --glb FILE.glb also the run as glTF 2.0 (as `msyn export DIR --glb`)\n");
}

// The options into d and *out; -1 to go on, else the exit status.
static int parse_args(msyn_scene_job_def *d, const char **out, const char **glb, int argc,
                      char **argv)
{
    static const struct option opts[] = {
        {"duration", required_argument, 0, 'd'}, {"friction", required_argument, 0, 'f'},
        {"boxes", required_argument, 0, 'b'},    {"period", required_argument, 0, 'p'},
        {"push", required_argument, 0, 'u'},     {"out", required_argument, 0, 'o'},
        {"help", no_argument, 0, 'h'},           {"glb", required_argument, 0, 'g'},
        {0, 0, 0, 0}};
    optind = 1;
    long nb;
    for (int c; (c = getopt_long(argc, argv, "h", opts, NULL)) != -1;) {
        int bad = 0;
        switch (c) {
        case 'd': bad = msyn_cli_double("scene", "duration", optarg, &d->duration); break;
        case 'f': bad = msyn_cli_double("scene", "friction", optarg, &d->friction); break;
        case 'p': bad = msyn_cli_double("scene", "period", optarg, &d->period); break;
        case 'u': bad = msyn_cli_double("scene", "push", optarg, &d->push); break;
        case 'b':
            if (!(bad = msyn_cli_int("scene", "boxes", optarg, 0, MSYN_SCENE_MAX_BOXES, &nb)))
                d->scene.n_boxes = (int)nb;
            break;
        case 'o': *out = optarg; break;
        case 'g': *glb = optarg; break;
        case 'h': help(stdout); return MSYN_EXIT_OK;
        default: help(stderr); return MSYN_EXIT_BAD_INPUT;
        }
        if (bad)
            return MSYN_EXIT_BAD_INPUT;
    }
    if (!*out || optind < argc) {
        fprintf(stderr, "msyn scene: %s\n", *out ? "unexpected argument" : "--out DIR is required");
        return MSYN_EXIT_BAD_INPUT;
    }
    if (!(d->duration >= 0 && d->duration <= 600)) {
        fprintf(stderr, "msyn scene: --duration must be in [0, 600] s\n");
        return MSYN_EXIT_BAD_INPUT;
    }
    if (!(d->friction >= 0) || !(d->period > 0) || !(d->push >= 0)) {
        fprintf(stderr, "msyn scene: --friction and --push must be >= 0, --period > 0\n");
        return MSYN_EXIT_BAD_INPUT;
    }
    return -1;
}

// DIR/scene.csv and DIR/scene.json; 0 or a negative code with a message.
static int write_outputs(const msyn_scene_job_def *d, const msyn_scene_job_result *r,
                         const char *out, char *err, size_t n)
{
    char path[4096];
    msyn_table t;
    int rc = msyn_table_init(&t, r->n_rows, MSYN_SCENE_LOG_COLS, msyn_scene_log_names, NULL, NULL);
    if (!rc) {
        for (size_t i = 0; i < (size_t)r->n_rows * MSYN_SCENE_LOG_COLS; i++)
            t.data[i] = r->log[i];
        rc = msyn_table_write(msyn_cli_path(path, sizeof path, out, "scene.csv"), &t, 8, err, n);
        msyn_table_free(&t);
    }
    if (rc)
        return rc;
    json_object *o = json_object_new_object();
    json_object_object_add(o, "duration_s", json_object_new_double(d->duration));
    json_object_object_add(o, "arm_box_contacts", json_object_new_int64(r->arm_box_contacts));
    json_object_object_add(o, "arm_pendulum_contacts", json_object_new_int64(r->arm_pendulum_contacts));
    json_object_object_add(o, "steps_with_arm_contact", json_object_new_int(r->steps_with_arm_contact));
    json_object_object_add(o, "energy0_J", json_object_new_double(r->energy0));
    json_object_object_add(o, "max_energy_excess_J", json_object_new_double(r->max_excess_J));
    json_object_object_add(o, "min_activation", json_object_new_double(r->min_activation));
    json_object_object_add(o, "max_activation", json_object_new_double(r->max_activation));
    json_object_object_add(o, "max_force_N", json_object_new_double(r->max_force_N));
    rc = msyn_json_write_file(msyn_cli_path(path, sizeof path, out, "scene.json"), o, err, n);
    json_object_put(o);
    return rc;
}

int msyn_cmd_scene(int argc, char **argv)
{
    msyn_scene_job_def d = msyn_default_scene_job_def();
    const char *out = NULL, *glb = NULL;
    int status = parse_args(&d, &out, &glb, argc, argv);
    if (status >= 0)
        return status;
    char err[512];
    msyn_scene_job_result r;
    run_bodies bodies;
    memset(&bodies, 0, sizeof bodies);
    d.record = &bodies;
    int rc = msyn_scene_job_run(&d, &r, err, sizeof err);
    if (rc) {
        run_bodies_free(&bodies);
        fprintf(stderr, "msyn scene: %s\n", err);
        return rc == MSYN_EINVAL ? MSYN_EXIT_BAD_INPUT : MSYN_EXIT_INTERNAL;
    }
    if (msyn_cli_mkdir("scene", out)) {
        msyn_scene_job_free(&r);
        run_bodies_free(&bodies);
        return MSYN_EXIT_BAD_INPUT;
    }
    rc = write_outputs(&d, &r, out, err, sizeof err);
    if (!rc)
        rc = run_bodies_write(&bodies, out, err, sizeof err);
    msyn_gltf_motion m = run_bodies_motion(&bodies);
    if (!rc && glb)
        rc = msyn_gltf_write(&m, glb, err, sizeof err);
    run_bodies_free(&bodies);
    if (rc)
        fprintf(stderr, "msyn scene: %s\n", err);
    else
        printf("scene %.1f s: %ld arm-box, %ld arm-pendulum contacts; activations [%.3f, %.3f], "
               "max force %.0f N; energy never above E0 + muscle work by more than %.3f J\n",
               d.duration, r.arm_box_contacts, r.arm_pendulum_contacts, r.min_activation,
               r.max_activation, r.max_force_N, r.max_excess_J);
    msyn_scene_job_free(&r);
    return rc ? MSYN_EXIT_INTERNAL : MSYN_EXIT_OK;
}
