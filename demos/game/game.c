// A game's own world with msyn characters in it, as a game would write it:
// y up, a ground plane of its own, four muscle-driven characters at different
// places, each throwing at a target of its own, marked by a 1 m box (balls
// pass through it), that jumps to a new random point every second. Whenever a character is free (its last ball
// down, its motion over), the game plans a throw at where its target is now
// from the bundled throw atlas (msyn_throw_plan: interpolation, then a
// refinement of at most 20 ms), and spawns the character again facing it
// with the plan's C(t) and release. Everything is stepped by the game with
// dWorldStep and collided by the game's own near callback, which hands the
// library its pairs first. Prints each throw: where the ball came down to the
// target's height against where the plan said it would; writes a top view
// (game.png). Exit status 0 when every throw came down within 1 cm of its
// plan's prediction and no joint passed its stop by more than 1 degree.
//   cc -std=c11 game.c $(pkg-config --cflags --libs msyn cairo)
//   ./a.out [OUT_DIR]     (default out/game)
#include <cairo.h>
#include <math.h>
#include <msyn/msyn.h>
#include <ode/ode.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

enum { CHARACTERS = 4, FRAMES = 5000, MAX_THROWS = 16, PATH_MAX_POINTS = 600 };
static const double dt = 0.002; // divides the throw's 10 ms control period

typedef struct throw_log {
    double target[3], predicted[3], crossed[3]; // world (y up)
    int done, reachable, rollouts;
    double plan_us, refine_ms;
} throw_log;

typedef struct game {
    dWorldID world;
    dSpaceID space;
    dJointGroupID contacts;
    dGeomID ground, platform[CHARACTERS];
    double target[CHARACTERS][3];       // where each character's target is now
    msyn_character *who[CHARACTERS];
    throw_log log[CHARACTERS][MAX_THROWS];
    int n_throws[CHARACTERS];
    double path[CHARACTERS][PATH_MAX_POINTS][2]; // the last throw's ball (x, z)
    int n_path[CHARACTERS];
    uint64_t seed;
} game;

// The game's contacts: the library's pairs first, then its own (none here
// but the ground, which the library's balls handle; the markers collide with nothing).
static void near(void *data, dGeomID a, dGeomID b)
{
    game *g = data;
    if (msyn_character_near(a, b))
        return;
    dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    if (!ba && !bb)
        return;
    dContact c[4];
    int n = dCollide(a, b, 4, &c[0].geom, sizeof c[0]);
    for (int i = 0; i < n; i++) {
        c[i].surface.mode = dContactApprox1;
        c[i].surface.mu = 0.7;
        dJointAttach(dJointCreateContact(g->world, g->contacts, &c[i]), ba, bb);
    }
}

static double uniform(uint64_t *s)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(*s >> 11) / 9007199254740992.0;
}

// A new random target for character c inside the atlas's reachable region:
// d, h drawn until the atlas says reachable, any bearing; its marker moved there.
static void move_target(game *g, int c, const msyn_throw_atlas *a, const double *spawn)
{
    double d, h, psi, e;
    msyn_throw_shape sh;
    int reach = 0;
    while (!reach) {
        d = a->d0 + (a->nd - 1) * a->dstep * uniform(&g->seed);
        h = a->h0 + (a->nh - 1) * a->hstep * uniform(&g->seed);
        if (msyn_throw_atlas_interpolate(a, d, h, &sh, &psi, &e, &reach))
            reach = 0;
    }
    double b = 2 * M_PI * uniform(&g->seed);
    g->target[c][0] = spawn[0] + d * cos(b), g->target[c][1] = h, g->target[c][2] = spawn[2] + d * sin(b);
    dGeomBoxSetLengths(g->platform[c], 1.0, h > 0.01 ? h : 0.01, 1.0);
    dGeomSetPosition(g->platform[c], g->target[c][0], 0.5 * (h > 0.01 ? h : 0.01), g->target[c][2]);
}

// A throw planned at character c's target now, the character spawned for it.
static int start_throw(game *g, int c, const msyn_throw_atlas *a, msyn_skel_throw *sim,
                       msyn_character_def *def, double *C, char *err, size_t n)
{
    msyn_thrower_place place = msyn_character_place(def);
    msyn_plan_options po = msyn_default_plan_options();
    po.sim = sim, po.refine_ms = 20; // the frame's budget for it
    msyn_planned_throw p;
    int rc = msyn_throw_plan(a, &place, g->target[c], &po, &p, err, n);
    if (!rc)
        rc = msyn_character_def_set_plan(def, a, &p, C, err, n);
    if (rc)
        return rc;
    msyn_character_destroy(g->who[c]);
    if (!(g->who[c] = msyn_character_create(def, err, n)))
        return -1;
    throw_log *l = &g->log[c][g->n_throws[c]++];
    memcpy(l->target, g->target[c], sizeof l->target);
    memcpy(l->predicted, p.predicted_landing, sizeof l->predicted);
    l->reachable = p.reachable, l->rollouts = p.rollouts;
    l->plan_us = p.plan_us, l->refine_ms = p.refine_ms;
    g->n_path[c] = 0;
    return 0;
}

// After a step: where the ball's underside came down through the target's
// height (from its state before the step, ODE's discrete parabola).
static void watch_ball(game *g, int c, const double *p0, const double *v0)
{
    msyn_character *ch = g->who[c];
    throw_log *l = &g->log[c][g->n_throws[c] - 1];
    const dReal *p = dBodyGetPosition(ch->ball.body);
    if (!ch->ball.report.release_count)
        return;
    if (g->n_path[c] < PATH_MAX_POINTS && !ch->ball.report.landed)
        g->path[c][g->n_path[c]][0] = p[0], g->path[c][g->n_path[c]++][1] = p[2];
    double r = ch->ball.def.radius, h = l->target[1];
    if (l->done || !(p[1] - r < h) || !(p0[1] - r >= h))
        return;
    double vy = v0[1] - 0.5 * 9.81 * dt, z = p0[1] - r - h;
    double tau = (vy + sqrt(vy * vy + 2 * 9.81 * z)) / 9.81;
    l->crossed[0] = p0[0] + v0[0] * tau, l->crossed[1] = h, l->crossed[2] = p0[2] + v0[2] * tau;
    l->done = 1;
}

// Top view (x right, z down): throwers, targets where they ended, last ball paths.
static int draw(const game *g, const char *path)
{
    const int W = 1000, H = 800;
    const double s = 40, cx = W / 2.0, cz = H / 2.0 + 10; // 40 px per m
    static const double colour[CHARACTERS][3] = {
        {0.8, 0.25, 0.2}, {0.2, 0.4, 0.8}, {0.2, 0.6, 0.25}, {0.6, 0.3, 0.7}};
    cairo_surface_t *sf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
    cairo_t *cr = cairo_create(sf);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    for (int k = -20; k <= 20; k++) { // 1 m grid
        cairo_move_to(cr, cx + k * s, 0), cairo_line_to(cr, cx + k * s, H);
        cairo_move_to(cr, 0, cz + k * s), cairo_line_to(cr, W, cz + k * s);
    }
    cairo_stroke(cr);
    cairo_set_font_size(cr, 16);
    for (int c = 0; c < CHARACTERS; c++) {
        cairo_set_source_rgb(cr, colour[c][0], colour[c][1], colour[c][2]);
        for (int t = 0; t < g->n_throws[c]; t++) { // every target thrown at, and its landing
            const throw_log *l = &g->log[c][t];
            cairo_rectangle(cr, cx + l->target[0] * s - 0.5 * s, cz + l->target[2] * s - 0.5 * s, s, s);
            cairo_stroke(cr);
            if (l->done)
                cairo_arc(cr, cx + l->crossed[0] * s, cz + l->crossed[2] * s, 4, 0, 2 * M_PI),
                cairo_fill(cr);
        }
        const msyn_character *ch = g->who[c];
        double start[3] = {ch->sim.def.kinematics->value[0], ch->sim.def.kinematics->value[1], 0}, w[3];
        msyn_skeleton_from_frame(ch->skeleton, start, 0, w);
        cairo_arc(cr, cx + w[0] * s, cz + w[2] * s, 8, 0, 2 * M_PI);
        cairo_fill(cr);
        char label[64];
        snprintf(label, sizeof label, "character %d", c + 1);
        cairo_move_to(cr, cx + w[0] * s + 12, cz + w[2] * s - 10);
        cairo_show_text(cr, label);
        cairo_set_line_width(cr, 2);
        for (int k = 0; k < g->n_path[c]; k++)
            (k ? cairo_line_to : cairo_move_to)(cr, cx + g->path[c][k][0] * s, cz + g->path[c][k][1] * s);
        cairo_stroke(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, 20, 30);
    cairo_show_text(cr, "top view (x right, z down, 1 m grid): throwers, 1 m targets thrown at, "
                        "where each ball came down, last paths");
    cairo_status_t st = cairo_surface_write_to_png(sf, path);
    cairo_destroy(cr);
    cairo_surface_destroy(sf);
    return st == CAIRO_STATUS_SUCCESS ? 0 : -1;
}

// Every throw's line; returns the worst distance (m) from its prediction.
static double report(const game *g)
{
    double worst = 0;
    for (int c = 0; c < CHARACTERS; c++)
        for (int t = 0; t < g->n_throws[c]; t++) {
            const throw_log *l = &g->log[c][t];
            if (!l->done)
                continue; // still in the air when the game ended
            double off = 0, miss = 0;
            for (int k = 0; k < 3; k++)
                off += pow(l->crossed[k] - l->predicted[k], 2), miss += pow(l->crossed[k] - l->target[k], 2);
            off = sqrt(off), miss = sqrt(miss);
            worst = off > worst ? off : worst;
            printf("character %d throw %d: target (%.2f, %.2f, %.2f) m, planned in %.1f us + %.1f ms "
                   "(%d rollouts); came down %.1f cm from it, %.2f mm from the plan's prediction\n",
                   c + 1, t + 1, l->target[0], l->target[1], l->target[2], l->plan_us, l->refine_ms,
                   l->rollouts, 100 * miss, 1e3 * off);
        }
    return worst;
}

static int setup(game *g, msyn_throw_atlas *a, msyn_skel_throw *sim, char *err, size_t n)
{
    char path[4096];
    dInitODE2(0);
    g->world = dWorldCreate();
    dWorldSetGravity(g->world, 0, -9.81, 0);
    g->space = dHashSpaceCreate(0);
    g->contacts = dJointGroupCreate(0);
    g->ground = dCreatePlane(g->space, 0, 1, 0, 0);
    for (int c = 0; c < CHARACTERS; c++)
        g->platform[c] = dCreateBox(g->space, 1, 0.01, 1), // a marker: it collides with nothing
        dGeomSetCategoryBits(g->platform[c], 0), dGeomSetCollideBits(g->platform[c], 0);
    g->seed = 2026;
    // the bundled atlas of the twin's throw, and the same throw for refinements
    if (msyn_data_path("throw_atlas.json", path, sizeof path, err, n) ||
        msyn_throw_atlas_read(path, a, err, n) || msyn_skel_throw_init_twin(sim, err, n) ||
        msyn_throw_atlas_check(a, sim, path, err, n))
        return -1;
    return 0;
}

int main(int argc, char **argv)
{
    const char *out = argc > 1 ? argv[1] : "out/game";
    char err[512];
    static game g;
    static msyn_throw_atlas atlas;
    static msyn_skel_throw sim;
    if (setup(&g, &atlas, &sim, err, sizeof err))
        return fprintf(stderr, "game: %s\n", err), 1;
    msyn_character_def def[CHARACTERS];
    static double C[CHARACTERS][4096];
    if (atlas.n_target * atlas.n_syn > 4096)
        return fprintf(stderr, "game: C(t) too long\n"), 1;
    const double spawn[CHARACTERS][3] = {{-6, 0, -4}, {5, 0, -5}, {-5, 0, 4}, {4, 0, 5}};
    for (int c = 0; c < CHARACTERS; c++) {
        def[c] = msyn_default_character_def();
        msyn_character_def_set_throw(&def[c], &sim);
        def[c].world = g.world, def[c].space = g.space, def[c].hold_ball = 1;
        def[c].up[0] = 0, def[c].up[1] = 1, def[c].up[2] = 0;
        memcpy(def[c].position, spawn[c], sizeof def[c].position);
        move_target(&g, c, &atlas, spawn[c]);
        if (start_throw(&g, c, &atlas, &sim, &def[c], C[c], err, sizeof err))
            return fprintf(stderr, "game: character %d: %s\n", c + 1, err), 1;
    }
    double worst_stop = 0;
    for (int f = 1; f <= FRAMES; f++) {
        double p0[CHARACTERS][3], v0[CHARACTERS][3];
        for (int c = 0; c < CHARACTERS; c++) {
            if (msyn_character_before_step(g.who[c], dt, err, sizeof err))
                return fprintf(stderr, "game: character %d: %s\n", c + 1, err), 1;
            const dReal *p = dBodyGetPosition(g.who[c]->ball.body), *v = dBodyGetLinearVel(g.who[c]->ball.body);
            for (int k = 0; k < 3; k++)
                p0[c][k] = p[k], v0[c][k] = v[k];
        }
        dSpaceCollide(g.space, &g, near);
        dWorldStep(g.world, dt);
        dJointGroupEmpty(g.contacts);
        for (int c = 0; c < CHARACTERS; c++) {
            if (msyn_character_after_step(g.who[c], err, sizeof err))
                return fprintf(stderr, "game: character %d: %s\n", c + 1, err), 1;
            double v = msyn_character_stop_violation(g.who[c]);
            worst_stop = v > worst_stop ? v : worst_stop;
            watch_ball(&g, c, p0[c], v0[c]);
        }
        if (f % 500 == 0) // every second, every target jumps
            for (int c = 0; c < CHARACTERS; c++)
                move_target(&g, c, &atlas, spawn[c]);
        for (int c = 0; c < CHARACTERS; c++) // a free character throws at its target now
            if (g.who[c]->settling && g.who[c]->ball.report.landed && g.n_throws[c] < MAX_THROWS &&
                start_throw(&g, c, &atlas, &sim, &def[c], C[c], err, sizeof err))
                return fprintf(stderr, "game: character %d: %s\n", c + 1, err), 1;
    }
    double worst = report(&g);
    int throws = 0, down = 0;
    for (int c = 0; c < CHARACTERS; c++)
        for (int t = 0; t < g.n_throws[c]; t++)
            throws++, down += g.log[c][t].done;
    char png[4096];
    snprintf(png, sizeof png, "%s/game.png", out);
    for (char *p = png + 1; *p; p++) // mkdir -p of the folder
        if (*p == '/') {
            *p = '\0';
            mkdir(png, 0755);
            *p = '/';
        }
    if (draw(&g, png))
        return fprintf(stderr, "game: cannot write %s\n", png), 1;
    printf("game: %d throws, %d came down; worst %.2f mm from the plan's prediction; worst "
           "joint-stop violation %.3f deg; wrote %s\n", throws, down, 1e3 * worst,
           worst_stop * 180 / M_PI, png);
    for (int c = 0; c < CHARACTERS; c++)
        msyn_character_destroy(g.who[c]);
    msyn_skel_throw_free(&sim);
    msyn_throw_atlas_free(&atlas);
    dJointGroupDestroy(g.contacts);
    dSpaceDestroy(g.space);
    dWorldDestroy(g.world);
    dCloseODE();
    // every throw down within 1 cm of its prediction, no joint more than 1 degree past its stop
    return down >= CHARACTERS && worst <= 0.01 && worst_stop * 180 / M_PI <= 1.0 ? 0 : 1;
}
