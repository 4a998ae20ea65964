// A game's own world with msyn characters in it, as a game would write it:
// y up, a ground plane and five loose boxes of its own, four muscle-driven
// characters at different places, each throwing at a target of its own,
// marked by a 1 m square (balls pass through it), that jumps to a new random
// point every second. Whenever a character is free (its last ball down, its
// motion over), the game plans a throw at where its target is now from the
// bundled throw atlas (msyn_throw_plan: interpolation, then a refinement of at
// most 20 ms), and spawns the character again facing it with the plan's C(t)
// and release. Everything is stepped by the game, with dWorldStep (default) or
// dWorldQuickStep at ODE's default 20 iterations (--quickstep), and collided
// by the game's own near callback, which hands the library its pairs first;
// balls bounce off the boxes and knock them about. Prints each throw: where
// the ball came down to the target's height against where the plan said it
// would; writes a top view (game.png) and every body every 20 ms as glTF 2.0
// (game.glb) and as a run folder (bodies.json + bodies.csv: `msyn view
// OUT_DIR`), through the library's exporter.
// Exit status 0 when every character's throws came down, a ball hit a box, no
// joint passed its stop by more than 1 degree, and (dWorldStep, the physics the
// atlas was fitted on) every throw that no box deflected came down within 1 cm
// of its plan's prediction. Under QuickStep the offsets are printed, not checked: its
// iterative solver is other physics than the atlas's.
//   cc -std=c11 game.c $(pkg-config --cflags --libs msyn cairo)
//   ./a.out [--quickstep] [OUT_DIR]     (default out/game)
#include <cairo.h>
#include <math.h>
#include <msyn/msyn.h>
#include <ode/ode.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

enum { CHARACTERS = 4, BOXES = 5, FRAMES = 5000, MAX_THROWS = 16, PATH_MAX_POINTS = 600 };
enum { SEGMENTS = 21, BODIES = CHARACTERS * (SEGMENTS + 1) + BOXES, EVERY = 10,
       SAMPLES = FRAMES / EVERY };
static const double dt = 0.002; // divides the throw's 10 ms control period

typedef struct throw_log {
    double target[3], predicted[3], crossed[3]; // world (y up)
    int done, reachable, rollouts, deflected; // deflected: hit a box before coming down
    double plan_us, refine_ms;
} throw_log;

typedef struct game {
    dWorldID world;
    dSpaceID space;
    dJointGroupID contacts;
    dGeomID ground, platform[CHARACTERS];
    dBodyID box[BOXES];
    dGeomID box_geom[BOXES];
    int quickstep;
    int box_hits[CHARACTERS]; // steps on which a character's ball touched a box
    double target[CHARACTERS][3];       // where each character's target is now
    msyn_character *who[CHARACTERS];
    throw_log log[CHARACTERS][MAX_THROWS];
    int n_throws[CHARACTERS];
    double path[CHARACTERS][PATH_MAX_POINTS][2]; // the last throw's ball (x, z)
    int n_path[CHARACTERS];
    uint64_t seed;
    // every body every EVERY frames, for the glTF export
    msyn_gltf_body body[BODIES];
    dBodyID body_id[BODIES];
    int n_bodies, n_samples;
    double time[SAMPLES], pos[SAMPLES][BODIES][3], quat[SAMPLES][BODIES][4];
} game;

// The bodies the export shows: each character's segments and ball, the boxes.
static int list_bodies(game *g, char *err, size_t n)
{
    static const double tint[CHARACTERS][3] = {{0.85, 0.4, 0.2}, {0.2, 0.5, 0.85},
                                               {0.3, 0.7, 0.3}, {0.6, 0.35, 0.75}};
    g->n_bodies = 0;
    for (int c = 0; c < CHARACTERS; c++) {
        const msyn_skeleton *sk = g->who[c]->skeleton;
        if (sk->n_bodies != SEGMENTS)
            return snprintf(err, n, "character %d: %d segments", c + 1, sk->n_bodies), -1;
        for (int b = 0; b <= SEGMENTS; b++) {
            msyn_gltf_body *o = g->body + g->n_bodies++;
            char name[64];
            snprintf(name, sizeof name, "c%d_%s", c + 1, b < SEGMENTS ? sk->spec[b].name : "ball");
            *o = b < SEGMENTS ? msyn_gltf_body_from_spec(sk->spec + b)
                              : msyn_gltf_default_body(name, MSYN_GLTF_SPHERE,
                                                       g->who[c]->ball.def.radius, 0, 0);
            snprintf(o->name, sizeof o->name, "%s", name);
            for (int k = 0; k < 3; k++)
                o->color[k] = b < SEGMENTS ? tint[c][k] : 0.95;
            o->group = b < SEGMENTS ? MSYN_GLTF_SIMULATED : MSYN_GLTF_PROP;
        }
    }
    for (int i = 0; i < BOXES; i++) {
        char name[16];
        snprintf(name, sizeof name, "box_%d", i + 1);
        if (msyn_gltf_body_from_geom(g->box_geom[i], name, g->body + g->n_bodies, err, n))
            return -1;
        g->body[g->n_bodies].color[0] = 0.6, g->body[g->n_bodies].color[1] = 0.45;
        g->body[g->n_bodies].color[2] = 0.3, g->body[g->n_bodies].group = MSYN_GLTF_PROP;
        g->body_id[g->n_bodies++] = g->box[i];
    }
    return 0;
}

// Character c's bodies into the export's list (a character spawned again for
// a new throw has new bodies in the same order).
static void bind_bodies(game *g, int c)
{
    const msyn_character *ch = g->who[c];
    dBodyID *id = g->body_id + c * (SEGMENTS + 1);
    for (int b = 0; b < SEGMENTS; b++)
        id[b] = ch->skeleton->body[b];
    id[SEGMENTS] = ch->ball.body;
}

// OUT/game.glb and OUT/bodies.json + bodies.csv (y up, as this world is).
static int export_bodies(const game *g, const char *out, char *err, size_t n)
{
    char path[4096];
    msyn_gltf_motion m = {.n_bodies = g->n_bodies, .n_samples = g->n_samples, .body = g->body,
                          .time = g->time, .pos = &g->pos[0][0][0], .quat = &g->quat[0][0][0],
                          .ball = -1, .y_up = 1};
    snprintf(path, sizeof path, "%s/game.glb", out);
    return msyn_gltf_write(&m, path, err, n) || msyn_gltf_write_run(&m, out, err, n) ? -1 : 0;
}

// The box a geom is, or -1.
static int box_of(const game *g, dGeomID x)
{
    for (int i = 0; i < BOXES; i++)
        if (g->box_geom[i] == x)
            return i;
    return -1;
}

// A ball touching a box before it came down: that throw was deflected.
static void note_deflection(game *g, dGeomID a, dGeomID b)
{
    if (box_of(g, a) < 0 && box_of(g, b) < 0)
        return;
    for (int c = 0; c < CHARACTERS; c++) {
        dGeomID ball = g->who[c]->ball.geom;
        if ((a == ball || b == ball) && g->n_throws[c] > 0 &&
            dCollide(a, b, 1, &(dContact){0}.geom, sizeof(dContact)) > 0) {
            throw_log *l = &g->log[c][g->n_throws[c] - 1];
            g->box_hits[c]++;
            l->deflected |= !l->done;
        }
    }
}

// The game's contacts: the library's pairs first (a ball against anything),
// then its own: box-box and box-ground (the markers collide with nothing).
static void near(void *data, dGeomID a, dGeomID b)
{
    game *g = data;
    note_deflection(g, a, b);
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

static void add_boxes(game *g, const double at[BOXES][3])
{
    for (int i = 0; i < BOXES; i++) {
        const double side = 0.5;
        g->box[i] = dBodyCreate(g->world);
        dMass m;
        dMassSetBoxTotal(&m, 3.0, side, side, side);
        dBodySetMass(g->box[i], &m);
        dBodySetPosition(g->box[i], at[i][0], side / 2, at[i][2]);
        g->box_geom[i] = dCreateBox(g->space, side, side, side);
        dGeomSetBody(g->box_geom[i], g->box[i]);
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
    bind_bodies(g, c);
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
    for (int i = 0; i < BOXES; i++) { // the boxes where they ended up
        const dReal *p = dBodyGetPosition(g->box[i]), *R = dBodyGetRotation(g->box[i]);
        cairo_save(cr);
        cairo_translate(cr, cx + p[0] * s, cz + p[2] * s);
        cairo_rotate(cr, atan2(R[2], R[0]));
        cairo_rectangle(cr, -0.25 * s, -0.25 * s, 0.5 * s, 0.5 * s); // 0.5 m boxes
        cairo_set_source_rgb(cr, 0.6, 0.45, 0.3);
        cairo_fill(cr);
        cairo_restore(cr);
    }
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
                        "where each ball came down, last paths, boxes");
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
            if (!l->deflected)
                worst = off > worst ? off : worst;
            printf("character %d throw %d: target (%.2f, %.2f, %.2f) m, planned in %.1f us + %.1f ms "
                   "(%d rollouts); came down %.1f cm from it, %.2f mm from the plan's prediction%s\n",
                   c + 1, t + 1, l->target[0], l->target[1], l->target[2], l->plan_us, l->refine_ms,
                   l->rollouts, 100 * miss, 1e3 * off, l->deflected ? " (deflected by a box)" : "");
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
    static game g;
    int a = 1;
    if (a < argc && !strcmp(argv[a], "--quickstep"))
        g.quickstep = 1, a++;
    const char *out = a < argc ? argv[a] : "out/game";
    char err[512];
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
        def[c].stepper = g.quickstep ? MSYN_STEPPER_QUICKSTEP : MSYN_STEPPER_STEP;
        memcpy(def[c].position, spawn[c], sizeof def[c].position);
        move_target(&g, c, &atlas, spawn[c]);
        if (start_throw(&g, c, &atlas, &sim, &def[c], C[c], err, sizeof err))
            return fprintf(stderr, "game: character %d: %s\n", c + 1, err), 1;
    }
    // Loose boxes: two just beyond where characters 1 and 3 throw first (their
    // balls come down, bounce on and knock them), three in the open.
    double box[BOXES][3] = {{0}, {0}, {1.5, 0, 0.6}, {-1.0, 0, 0.3}, {2.5, 0, 2.5}};
    for (int i = 0; i < 2; i++) {
        const double *t = g.log[2 * i][0].target, *p = spawn[2 * i];
        double dx = t[0] - p[0], dz = t[2] - p[2], d = hypot(dx, dz);
        box[i][0] = t[0] + 0.7 * dx / d, box[i][2] = t[2] + 0.7 * dz / d;
    }
    add_boxes(&g, (const double(*)[3])box);
    if (list_bodies(&g, err, sizeof err))
        return fprintf(stderr, "game: %s\n", err), 1;
    for (int c = 0; c < CHARACTERS; c++)
        bind_bodies(&g, c);
    double worst_stop = 0;
    for (int f = 1; f <= FRAMES; f++) {
        if ((f - 1) % EVERY == 0 && g.n_samples < SAMPLES) { // the pose before this step
            g.time[g.n_samples] = (f - 1) * dt;
            msyn_gltf_sample_bodies(g.body_id, g.n_bodies, g.pos[g.n_samples][0], g.quat[g.n_samples][0]);
            g.n_samples++;
        }
        double p0[CHARACTERS][3], v0[CHARACTERS][3];
        for (int c = 0; c < CHARACTERS; c++) {
            if (msyn_character_before_step(g.who[c], dt, err, sizeof err))
                return fprintf(stderr, "game: character %d: %s\n", c + 1, err), 1;
            const dReal *p = dBodyGetPosition(g.who[c]->ball.body), *v = dBodyGetLinearVel(g.who[c]->ball.body);
            for (int k = 0; k < 3; k++)
                p0[c][k] = p[k], v0[c][k] = v[k];
        }
        dSpaceCollide(g.space, &g, near);
        if (g.quickstep)
            dWorldQuickStep(g.world, dt);
        else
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
    int throws = 0, down = 0, hits = 0;
    for (int c = 0; c < CHARACTERS; c++)
        hits += g.box_hits[c];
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
    if (export_bodies(&g, out, err, sizeof err))
        return fprintf(stderr, "game: %s\n", err), 1;
    printf("game (%s): %d throws, %d came down; worst %.2f mm from the plan's prediction (throws "
           "no box deflected); balls touched boxes on %d steps; worst joint-stop violation %.3f deg; "
           "wrote %s, game.glb, bodies.json, bodies.csv\n", g.quickstep ? "dWorldQuickStep" : "dWorldStep",
           throws, down, 1e3 * worst, hits, worst_stop * 180 / M_PI, png);
    for (int c = 0; c < CHARACTERS; c++)
        msyn_character_destroy(g.who[c]);
    msyn_skel_throw_free(&sim);
    msyn_throw_atlas_free(&atlas);
    dJointGroupDestroy(g.contacts);
    dSpaceDestroy(g.space);
    dWorldDestroy(g.world);
    dCloseODE();
    // throws came down, no joint more than 1 degree past its stop, and on the
    // atlas's own physics every undeflected throw within 1 cm of its prediction
    return down >= CHARACTERS && hits > 0 && (g.quickstep || worst <= 0.01) && worst_stop * 180 / M_PI <= 1.0
               ? 0
               : 1;
}
