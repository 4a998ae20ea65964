// msyn atlas: build a throw atlas (plugin/throw_atlas.h) over a grid of
// target distances and heights, or plot one.
#include "cli.h"
#include "throw_atlas.h"
#include "skeleton_table.h"
#include "throw_input.h"

#include <cairo.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: msyn atlas --out ATLAS.json [--distances A:B:S] [--heights A:B:S]\n"
            "                  [--from-twin | --synergies W.csv --coeffs C.csv --params P.json\n"
            "                   [--recorded T.csv] [--kinematics K.csv]] [--threads N]\n"
            "                  [--global-bursts EVALS]\n"
            "       msyn atlas --plot ATLAS.json [--out PLOT.png]\n\n"
            "Fit a throw to every target of a grid (distance d from the thrower's feet,\n"
            "height h above them): each synergy's recorded C(t) scaled and shifted, the\n"
            "whole paced, the release solved; continuation from the fitted neighbours.\n"
            "  --distances A:B:S  d grid in m (default 2:9:0.5)\n"
            "  --heights A:B:S    h grid in m (default 0:2:0.5)\n"
            "  --threads N        worker threads (default: the number of cores); the atlas is\n"
            "                     the same for any N\n"
            "  --global-bursts EVALS  a global burst search (CRS2, at most EVALS rollouts)\n"
            "                     where a chain of burst cells starts (default 0: local only;\n"
            "                     reaches farther, but its cells interpolate badly)\n"
            "  --plot ATLAS.json  draw its reachable region and each cell's error (PNG,\n"
            "                     default ATLAS.json with .png for .json)\n");
}

typedef struct atlas_run {
    msyn_atlas_options o;
    const char *out, *plot;
    int from_twin, given;
    long threads, global;
    msyn_throw_input source;
    msyn_skel_throw_def def;
    char recorded[4096], kinematics[4096];
} atlas_run;

// A:B:S into a, b, s; 0 or -1 with a message.
static int parse_range(const char *opt, const char *text, double *a, double *b, double *s)
{
    char tail;
    if (sscanf(text, "%lf:%lf:%lf%c", a, b, s, &tail) != 3 || !isfinite(*a) || !isfinite(*b) ||
        !(*s > 0) || *b < *a) {
        fprintf(stderr, "msyn atlas: --%s %s: want A:B:S with A <= B and S > 0\n", opt, text);
        return -1;
    }
    return 0;
}

static int parse_options(atlas_run *r, int argc, char **argv)
{
    static const struct option opts[] = {
        {"out", required_argument, 0, 'o'},       {"distances", required_argument, 0, 'd'},
        {"heights", required_argument, 0, 'H'},   {"from-twin", no_argument, 0, 'T'},
        {"synergies", required_argument, 0, 'W'}, {"coeffs", required_argument, 0, 'C'},
        {"params", required_argument, 0, 'P'},    {"recorded", required_argument, 0, 'Q'},
        {"kinematics", required_argument, 0, 'K'}, {"threads", required_argument, 0, 't'},
        {"plot", required_argument, 0, 'p'},      {"global-bursts", required_argument, 0, 'g'},      {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0}};
    optind = 1;
    for (int c; (c = getopt_long(argc, argv, "h", opts, NULL)) != -1;) {
        int bad = 0;
        switch (c) {
        case 'o': r->out = optarg; break;
        case 'd': bad = parse_range("distances", optarg, &r->o.d0, &r->o.d1, &r->o.dstep); break;
        case 'H': bad = parse_range("heights", optarg, &r->o.h0, &r->o.h1, &r->o.hstep); break;
        case 'T': r->from_twin = 1; break;
        case 'W': r->source.synergies = optarg; break;
        case 'C': r->source.coeffs = optarg; break;
        case 'P': r->source.params = optarg; break;
        case 'Q': r->source.recorded = optarg; break;
        case 'K': r->source.kinematics = optarg; break;
        case 't': bad = msyn_cli_int("atlas", "threads", optarg, 1, 64, &r->threads); break;
        case 'p': r->plot = optarg; break;
        case 'g': bad = msyn_cli_int("atlas", "global-bursts", optarg, 0, 1000000, &r->global); break;
        case 'h': help(stdout); return MSYN_EXIT_OK;
        default: help(stderr); return MSYN_EXIT_BAD_INPUT;
        }
        if (bad)
            return MSYN_EXIT_BAD_INPUT;
    }
    r->given = !!r->source.synergies + !!r->source.coeffs + !!r->source.params;
    const char *msg = optind < argc ? "unexpected argument"
                      : !r->out && !r->plot ? "--out ATLAS.json is required"
                      : r->given && r->given < 3 ? "--synergies, --coeffs and --params go together"
                      : r->given && r->from_twin ? "give --from-twin or --synergies/--coeffs/--params, not both"
                      : !(r->o.d0 > 0) || !(r->o.h0 >= 0) ? "distances must be > 0, heights >= 0"
                                                          : NULL;
    if (msg) {
        fprintf(stderr, "msyn atlas: %s\n", msg);
        return MSYN_EXIT_BAD_INPUT;
    }
    r->o.threads = (int)r->threads;
    r->o.burst_global_evals = (int)r->global;
    return -1;
}

// The factory of build jobs' throws: the twin's, or the files' model on a new skeleton.
static int make_throw(void *ctx, msyn_skel_throw *s, char *err, size_t n)
{
    atlas_run *r = ctx;
    if (!r->given)
        return msyn_skel_throw_init_twin(s, err, n);
    msyn_skel_throw_def def = r->def;
    def.skeleton = msyn_skeleton_create_default(1.86, 72.0, 0, err, n);
    return def.skeleton ? msyn_skel_throw_init(s, &def, err, n) : MSYN_EINVAL;
}

static void progress(void *ctx, int done, int total, const msyn_atlas_cell *c)
{
    (void)ctx;
    if (c->error < 100) // m; a cell no throw came down on has 1e9
        fprintf(stderr, "\ratlas: %d/%d cells (last d %.1f m, h %.1f m: %s %.1f cm)      ", done,
                total, c->d, c->h, c->reachable ? "reached" : "missed", 100 * c->error);
    else
        fprintf(stderr, "\ratlas: %d/%d cells (last d %.1f m, h %.1f m: nothing came down)", done,
                total, c->d, c->h);
}

// The built atlas's figures on stdout.
static void print_summary(const msyn_throw_atlas *a)
{
    double corr, angle, *sec = malloc(sizeof(double) * (size_t)(a->nd * a->nh));
    int reach = msyn_throw_atlas_summary(a, &corr, &angle), m = 0;
    for (int i = 0; sec && i < a->nd * a->nh; i++)
        sec[m++] = a->cell[i].seconds;
    for (int i = 1; i < m; i++)
        for (int k = i; k > 0 && sec[k - 1] > sec[k]; k--) {
            double t = sec[k];
            sec[k] = sec[k - 1], sec[k - 1] = t;
        }
    int bursts = 0;
    for (int i = 0; i < a->nd * a->nh; i++)
        bursts += a->cell[i].reachable && a->cell[i].bursts;
    printf("\natlas: %d x %d cells, %d reachable (within %.0f cm; %d of them of bursts); over "
           "them median C(t) correlation %.3f, lowest release angle %.1f deg; built in %.1f s, "
           "median cell fit %.2f s\n", a->nd, a->nh, reach, 100 * a->reach_radius, bursts, corr,
           angle, a->build_seconds, m ? sec[m / 2] : 0.0);
    free(sec);
}

static int build(atlas_run *r)
{
    char err[512];
    if (r->given) {
        int rc;
        r->def = msyn_character_skel_throw_def();
        if ((rc = msyn_cli_bundled("atlas", &r->source.recorded, "twin/target.csv", r->recorded,
                                   sizeof r->recorded)) ||
            (rc = msyn_cli_bundled("atlas", &r->source.kinematics, "twin/kinematics.csv",
                                   r->kinematics, sizeof r->kinematics)) ||
            (rc = msyn_throw_input_load(&r->source, &r->def)))
            return rc;
        msyn_skeleton_destroy(r->def.skeleton); // each job makes its own
        r->def.skeleton = NULL;
    }
    r->o.progress = progress;
    msyn_throw_atlas a;
    int rc = msyn_throw_atlas_build(make_throw, r, &r->o, &a, err, sizeof err);
    if (!rc) {
        print_summary(&a);
        rc = msyn_throw_atlas_write(r->out, &a, err, sizeof err);
        msyn_throw_atlas_free(&a);
    }
    if (rc)
        fprintf(stderr, "\nmsyn atlas: %s\n", err);
    return rc == MSYN_EINVAL ? MSYN_EXIT_BAD_INPUT : rc ? MSYN_EXIT_INTERNAL : MSYN_EXIT_OK;
}

// One cell of the plot: green reachable (paler the larger the error), red
// unreachable, "B" on burst cells, the error in cm.
static void draw_cell(cairo_t *cr, const msyn_atlas_cell *c, double x, double y, double w, double h,
                      double reach)
{
    double e = fmin(c->error / reach, 1.0);
    if (c->reachable)
        cairo_set_source_rgb(cr, 0.55 + 0.35 * e, 0.85, 0.55 + 0.35 * e); // paler the larger the error
    else
        cairo_set_source_rgb(cr, 0.8, 0.55, 0.5);
    cairo_rectangle(cr, x + 1, y + 1, w - 2, h - 2);
    cairo_fill(cr);
    char label[32];
    if (c->error < 100)
        snprintf(label, sizeof label, "%.1f%s", 100 * c->error, c->bursts ? " B" : "");
    else
        snprintf(label, sizeof label, "-");
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, x + 6, y + h / 2 + 5);
    cairo_show_text(cr, label);
}

static int plot(const char *in, const char *out)
{
    char err[512], path[4096];
    msyn_throw_atlas a;
    int rc = msyn_throw_atlas_read(in, &a, err, sizeof err);
    if (rc) {
        fprintf(stderr, "msyn atlas: %s\n", err);
        return rc == MSYN_ENOMEM || rc == MSYN_EIO ? MSYN_EXIT_INTERNAL : MSYN_EXIT_BAD_INPUT;
    }
    if (!out) {
        size_t L = strlen(in);
        snprintf(path, sizeof path, "%.*s.png", (int)(L > 5 && !strcmp(in + L - 5, ".json") ? L - 5 : L), in);
        out = path;
    }
    const double cw = 56, ch = 40, left = 70, top = 50;
    int W = (int)(left + cw * a.nd + 20), H = (int)(top + ch * a.nh + 60);
    cairo_surface_t *sf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
    cairo_t *cr = cairo_create(sf);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_set_font_size(cr, 12);
    for (int ih = 0; ih < a.nh; ih++)
        for (int id = 0; id < a.nd; id++)
            draw_cell(cr, &a.cell[ih * a.nd + id], left + id * cw, top + (a.nh - 1 - ih) * ch, cw,
                      ch, a.reach_radius);
    cairo_set_source_rgb(cr, 0, 0, 0);
    char label[160];
    for (int id = 0; id < a.nd; id++) {
        snprintf(label, sizeof label, "%g", a.d0 + id * a.dstep);
        cairo_move_to(cr, left + id * cw + cw / 2 - 8, top + a.nh * ch + 16), cairo_show_text(cr, label);
    }
    for (int ih = 0; ih < a.nh; ih++) {
        snprintf(label, sizeof label, "h %g", a.h0 + ih * a.hstep);
        cairo_move_to(cr, 10, top + (a.nh - 1 - ih) * ch + ch / 2 + 5), cairo_show_text(cr, label);
    }
    cairo_move_to(cr, left, top + a.nh * ch + 36);
    cairo_show_text(cr, "target distance d (m); cells: landing error (cm), green reachable "
                        "(<= 10 cm, paler the larger), red not (-: none came down), B bursts");
    int reach = msyn_throw_atlas_summary(&a, NULL, NULL);
    snprintf(label, sizeof label, "throw atlas: %d of %d cells reachable", reach, a.nd * a.nh);
    cairo_move_to(cr, left, 30), cairo_show_text(cr, label);
    cairo_status_t st = cairo_surface_write_to_png(sf, out);
    cairo_destroy(cr);
    cairo_surface_destroy(sf);
    msyn_throw_atlas_free(&a);
    if (st != CAIRO_STATUS_SUCCESS) {
        fprintf(stderr, "msyn atlas: cannot write %s\n", out);
        return MSYN_EXIT_INTERNAL;
    }
    printf("wrote %s\n", out);
    return MSYN_EXIT_OK;
}

int msyn_cmd_atlas(int argc, char **argv)
{
    atlas_run *r = calloc(1, sizeof *r);
    if (!r) {
        fprintf(stderr, "msyn atlas: out of memory\n");
        return MSYN_EXIT_INTERNAL;
    }
    r->o = msyn_default_atlas_options();
    r->threads = 0; // the number of cores (msyn_pool_create)
    int status = parse_options(r, argc, argv);
    if (status < 0)
        status = r->plot ? plot(r->plot, r->out) : build(r);
    msyn_throw_input_free(&r->source);
    free(r);
    return status;
}
