// msyn view: a run folder's glTF scene in one self-contained HTML page (the
// template and three.js from the bundled data's viewer/ folder, the .glb inline
// as base64).
#include "atomic_write.h"
#include "cli.h"
#include "data_path.h"
#include "errors.h"
#include "run_bodies.h"
#include "text_file.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: msyn view RUN_DIR --out view.html\n\n"
            "The run's bodies (as `msyn export` makes them) in one HTML file that needs no\n"
            "server and no network (three.js inlined): orbit camera (drag, wheel), ground grid,\n"
            "play/pause, time scrubber, speed, toggles for the recorded copy, the ball's path\n"
            "and muscle colouring (segments redden with their muscles' activation), and the\n"
            "time and the three flexion angles.\n"
            "  --out view.html   the page to write\n");
}

static void put_base64(FILE *fp, const unsigned char *b, size_t n)
{
    static const char a[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (size_t i = 0; i < n; i += 3) {
        unsigned v = (unsigned)b[i] << 16 | (i + 1 < n ? (unsigned)b[i + 1] << 8 : 0) |
                     (i + 2 < n ? b[i + 2] : 0);
        char q[4] = {a[v >> 18 & 63], a[v >> 12 & 63], i + 1 < n ? a[v >> 6 & 63] : '=',
                     i + 2 < n ? a[v & 63] : '='};
        fwrite(q, 1, 4, fp);
    }
}

static const char *const slots[4][2] = {{"THREE", "viewer/three/three.module.min.js"},
                                        {"BGU", "viewer/three/BufferGeometryUtils.js"},
                                        {"GLTF", "viewer/three/GLTFLoader.js"},
                                        {"ORBIT", "viewer/three/OrbitControls.js"}};

// The template with every @@SLOT@@ filled into f; 0 or an MSYN_E* code.
static int fill(FILE *fp, const char *tpl, char *const *js, const unsigned char *glb, size_t glb_len,
                const char *title)
{
    for (const char *p = tpl; *p;) {
        const char *s = strstr(p, "@@");
        const char *e = s ? strstr(s + 2, "@@") : NULL;
        if (!e) {
            fputs(p, fp);
            break;
        }
        fwrite(p, 1, (size_t)(s - p), fp);
        size_t len = (size_t)(e - s - 2);
        int done = 0;
        for (int k = 0; k < 4 && !done; k++)
            if (strlen(slots[k][0]) == len && !strncmp(s + 2, slots[k][0], len))
                fputs(js[k], fp), done = 1;
        if (!done && len == 3 && !strncmp(s + 2, "GLB", 3))
            put_base64(fp, glb, glb_len), done = 1;
        if (!done && len == 5 && !strncmp(s + 2, "TITLE", 5))
            fputs(title, fp), done = 1;
        if (!done)
            fwrite(s, 1, 2, fp), e = s; // not a slot: copy "@@", go on after it
        p = e + 2;
    }
    return ferror(fp) ? MSYN_EIO : 0;
}

// Read the template and scripts, write the page; 0 or an MSYN_E* code with a message.
static int write_page(const char *dir, const char *out, const unsigned char *glb, size_t glb_len,
                      char *err, size_t n)
{
    char path[4096], *tpl = NULL, *js[4] = {0};
    int rc = msyn_data_path("viewer/viewer.html", path, sizeof path, err, n);
    if (!rc)
        tpl = msyn_read_text_file(path, "HTML", err, n, &rc);
    for (int k = 0; k < 4 && !rc; k++)
        if (!(rc = msyn_data_path(slots[k][1], path, sizeof path, err, n)))
            js[k] = msyn_read_text_file(path, "JavaScript", err, n, &rc);
    const char *title = strrchr(dir, '/') && strrchr(dir, '/')[1] ? strrchr(dir, '/') + 1 : dir;
    msyn_atomic_file f;
    if (!rc && !(rc = msyn_atomic_open(&f, out, err, n))) {
        if (fill(f.fp, tpl, js, glb, glb_len, strchr(title, '<') ? "run" : title)) {
            msyn_atomic_abort(&f);
            rc = msyn_fail(err, n, MSYN_EIO, "%s: write failed", out);
        } else {
            rc = msyn_atomic_commit(&f, err, n);
        }
    }
    free(tpl);
    for (int k = 0; k < 4; k++)
        free(js[k]);
    return rc;
}

int msyn_cmd_view(int argc, char **argv)
{
    const char *out = NULL;
    static const struct option opts[] = {{"out", required_argument, 0, 'o'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    optind = 1;
    for (int c; (c = getopt_long(argc, argv, "h", opts, NULL)) != -1;) {
        if (c == 'o')
            out = optarg;
        else if (c == 'h')
            return help(stdout), MSYN_EXIT_OK;
        else
            return help(stderr), MSYN_EXIT_BAD_INPUT;
    }
    if (optind + 1 != argc || !out) {
        fprintf(stderr, "msyn view: %s\n", !out ? "--out view.html is required" : "give one RUN_DIR");
        return MSYN_EXIT_BAD_INPUT;
    }
    char err[1024];
    run_bodies rb;
    int rc = run_bodies_read(&rb, argv[optind], err, sizeof err);
    if (rc) {
        fprintf(stderr, "msyn view: %s\n", err);
        return rc == MSYN_ENOMEM ? MSYN_EXIT_INTERNAL : MSYN_EXIT_BAD_INPUT;
    }
    msyn_gltf_motion m = run_bodies_motion(&rb);
    unsigned char *glb = NULL;
    size_t len = 0;
    rc = msyn_gltf_encode(&m, &glb, &len, err, sizeof err);
    if (!rc)
        rc = write_page(argv[optind], out, glb, len, err, sizeof err);
    if (rc)
        fprintf(stderr, "msyn view: %s\n", err);
    else
        printf("wrote %s (%d bodies, %d samples; open it in a browser)\n", out, rb.n_bodies, rb.n_samples);
    free(glb);
    run_bodies_free(&rb);
    return rc == MSYN_EINVAL ? MSYN_EXIT_BAD_INPUT : rc ? MSYN_EXIT_INTERNAL : MSYN_EXIT_OK;
}
