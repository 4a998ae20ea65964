// A game's own world with msyn characters in it, as a game would write it:
// y up, a ground plane and boxes of its own, four muscle-driven characters at
// different places and headings, each throwing a ball, all stepped by the game
// with dWorldQuickStep (ODE's default 20 iterations) and collided by the
// game's own near callback, which hands the library its pairs first. Prints
// each character's landing point and worst joint-stop violation; writes a top
// view of the four ball paths and the boxes (game.png), and every body every
// 10 ms as glTF 2.0 (game.glb) and as a run folder (bodies.json + bodies.csv:
// `msyn view OUT_DIR`), through the library's exporter. Exit status 0 when
// every ball landed and no joint passed its stop by more than 1 degree.
//   cc -std=c11 game.c $(pkg-config --cflags --libs msyn cairo)
//   ./a.out [OUT_DIR]     (default out/game)
#include <cairo.h>
#include <math.h>
#include <msyn/msyn.h>
#include <ode/ode.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

enum { CHARACTERS = 4, BOXES = 5, FRAMES = 1750, PATH_MAX_POINTS = 2000 };
enum { SEGMENTS = 21, BODIES = CHARACTERS * (SEGMENTS + 1) + BOXES, EVERY = 5,
       SAMPLES = FRAMES / EVERY };
static const double dt = 0.002; // divides the throw's 10 ms control period

typedef struct game {
    dWorldID world;
    dSpaceID space;
    dJointGroupID contacts;
    dGeomID ground;
    dBodyID box[BOXES];
    dGeomID box_geom[BOXES];
    msyn_character *who[CHARACTERS];
    double path[CHARACTERS][PATH_MAX_POINTS][2]; // ball (x, z) after release
    int n_path[CHARACTERS];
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
            msyn_gltf_body *o = g->body + g->n_bodies;
            char name[64];
            snprintf(name, sizeof name, "c%d_%s", c + 1, b < SEGMENTS ? sk->spec[b].name : "ball");
            *o = b < SEGMENTS ? msyn_gltf_body_from_spec(sk->spec + b)
                              : msyn_gltf_default_body(name, MSYN_GLTF_SPHERE,
                                                       g->who[c]->ball.def.radius, 0, 0);
            snprintf(o->name, sizeof o->name, "%s", name);
            for (int k = 0; k < 3; k++)
                o->color[k] = b < SEGMENTS ? tint[c][k] : 0.95;
            o->group = b < SEGMENTS ? MSYN_GLTF_SIMULATED : MSYN_GLTF_PROP;
            g->body_id[g->n_bodies++] = b < SEGMENTS ? sk->body[b] : g->who[c]->ball.body;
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

// The game's contacts: the library's pairs first, then box-box and box-ground.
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

// Grow the box lo..hi (x, z) to hold p.
static void grow(double lo[2], double hi[2], double x, double z)
{
    lo[0] = fmin(lo[0], x), hi[0] = fmax(hi[0], x), lo[1] = fmin(lo[1], z), hi[1] = fmax(hi[1], z);
}

// Top view (x right, z down) fitted around the throwers, paths and boxes.
static int draw(const game *g, const char *path)
{
    const int W = 1000, H = 800;
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (int i = 0; i < BOXES; i++)
        grow(lo, hi, dBodyGetPosition(g->box[i])[0], dBodyGetPosition(g->box[i])[2]);
    for (int c = 0; c < CHARACTERS; c++) {
        grow(lo, hi, dBodyGetPosition(g->who[c]->skeleton->body[0])[0],
             dBodyGetPosition(g->who[c]->skeleton->body[0])[2]);
        for (int k = 0; k < g->n_path[c]; k++)
            grow(lo, hi, g->path[c][k][0], g->path[c][k][1]);
    }
    const double margin = 1.5; // m
    double s = fmin(W / (hi[0] - lo[0] + 2 * margin), (H - 40) / (hi[1] - lo[1] + 2 * margin));
    double cx = W / 2.0 - s * 0.5 * (lo[0] + hi[0]), cz = 20 + H / 2.0 - s * 0.5 * (lo[1] + hi[1]);
    static const double colour[CHARACTERS][3] = {
        {0.8, 0.25, 0.2}, {0.2, 0.4, 0.8}, {0.2, 0.6, 0.25}, {0.6, 0.3, 0.7}};
    cairo_surface_t *sf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
    cairo_t *cr = cairo_create(sf);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    for (int k = -40; k <= 40; k++) { // 1 m grid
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
        const msyn_character *ch = g->who[c];
        double start[3] = {ch->sim.def.kinematics->value[0], ch->sim.def.kinematics->value[1], 0};
        double w[3];
        msyn_skeleton_from_frame(ch->skeleton, start, 0, w);
        cairo_set_source_rgb(cr, colour[c][0], colour[c][1], colour[c][2]);
        cairo_arc(cr, cx + w[0] * s, cz + w[2] * s, 8, 0, 2 * M_PI);
        cairo_fill(cr);
        char label[64];
        snprintf(label, sizeof label, "character %d", c + 1);
        cairo_move_to(cr, cx + w[0] * s + 12, cz + w[2] * s - 10);
        cairo_show_text(cr, label);
        cairo_set_line_width(cr, 3);
        for (int k = 0; k < g->n_path[c]; k++) {
            double x = cx + g->path[c][k][0] * s, z = cz + g->path[c][k][1] * s;
            if (k == 0)
                cairo_move_to(cr, x, z);
            else
                cairo_line_to(cr, x, z);
        }
        cairo_stroke(cr);
        const double *l = ch->ball.report.landing_point_world;
        if (ch->ball.report.landed) {
            cairo_arc(cr, cx + l[0] * s, cz + l[2] * s, 6, 0, 2 * M_PI);
            cairo_stroke(cr);
        }
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, 20, 30);
    cairo_show_text(cr, "top view (x right, z down, 1 m grid): ball paths from release, "
                        "landing circles, boxes");
    cairo_status_t st = cairo_surface_write_to_png(sf, path);
    cairo_destroy(cr);
    cairo_surface_destroy(sf);
    return st == CAIRO_STATUS_SUCCESS ? 0 : -1;
}

int main(int argc, char **argv)
{
    const char *out = argc > 1 ? argv[1] : "out/game";
    char err[512];
    dInitODE2(0);
    static game g;
    g.world = dWorldCreate();
    dWorldSetGravity(g.world, 0, -9.81, 0);
    g.space = dHashSpaceCreate(0);
    g.contacts = dJointGroupCreate(0);
    g.ground = dCreatePlane(g.space, 0, 1, 0, 0);

    // The motion every character plays: the bundled twin's recorded throw,
    // released when the recorded throw releases (found once, offline).
    msyn_twin tw;
    msyn_twin_def td = msyn_default_twin_def();
    static msyn_skel_throw offline;
    msyn_character_motion motion;
    if (msyn_twin_make(&td, &tw, err, sizeof err) ||
        msyn_character_motion_twin(&motion, &tw, err, sizeof err) ||
        msyn_skel_throw_init_twin(&offline, err, sizeof err))
        return fprintf(stderr, "game: %s\n", err), 1;
    msyn_character_def def = msyn_default_character_def();
    def.world = g.world, def.space = g.space;
    def.up[0] = 0, def.up[1] = 1, def.up[2] = 0;
    def.dt = dt;
    def.stepper = MSYN_STEPPER_QUICKSTEP; // this game steps with dWorldQuickStep
    msyn_character_def_set_motion(&def, &motion);
    def.hold_ball = 1;
    def.ball = offline.ball_def;
    def.ball.release_time = offline.release0;

    // Four throwers around the origin, facing different ways.
    const double spawn[CHARACTERS][3] = {{-6, 0, -4}, {5, 0, -5}, {-5, 0, 4}, {4, 0, 5}};
    const double heading[CHARACTERS] = {0.3, 2.2, -1.0, 3.6};
    for (int c = 0; c < CHARACTERS; c++) {
        memcpy(def.position, spawn[c], sizeof def.position);
        def.heading = heading[c];
        if (!(g.who[c] = msyn_character_create(&def, err, sizeof err)))
            return fprintf(stderr, "game: character %d: %s\n", c + 1, err), 1;
    }
    // Boxes in the way of characters 1 and 3 (on their recorded landing), three in the open.
    double box[BOXES][3] = {{0}, {0}, {1.5, 0, 0}, {1.5, 0, 0.6}, {-1.0, 0, 0.3}};
    for (int i = 0; i < 2; i++) {
        msyn_skel_throw_result r;
        msyn_skel_throw_eval(&offline, NULL, offline.release0, 0, &r);
        msyn_skeleton_from_frame(g.who[2 * i]->skeleton, r.report.landing_point, 0, box[i]);
    }
    add_boxes(&g, (const double(*)[3])box);
    msyn_skel_throw_free(&offline);
    if (list_bodies(&g, err, sizeof err))
        return fprintf(stderr, "game: %s\n", err), 1;

    double worst[CHARACTERS] = {0};
    for (int f = 0; f < FRAMES; f++) {
        for (int c = 0; c < CHARACTERS; c++)
            if (msyn_character_before_step(g.who[c], dt, err, sizeof err))
                return fprintf(stderr, "game: character %d: %s\n", c + 1, err), 1;
        if (f % EVERY == 0 && g.n_samples < SAMPLES) { // the pose before this step, at f dt
            g.time[g.n_samples] = f * dt;
            msyn_gltf_sample_bodies(g.body_id, g.n_bodies, g.pos[g.n_samples][0], g.quat[g.n_samples][0]);
            g.n_samples++;
        }
        dSpaceCollide(g.space, &g, near);
        dWorldQuickStep(g.world, dt);
        dJointGroupEmpty(g.contacts);
        for (int c = 0; c < CHARACTERS; c++) {
            msyn_character *ch = g.who[c];
            if (msyn_character_after_step(ch, err, sizeof err))
                return fprintf(stderr, "game: character %d: %s\n", c + 1, err), 1;
            double v = msyn_character_stop_violation(ch);
            worst[c] = v > worst[c] ? v : worst[c];
            if (ch->ball.report.release_count && g.n_path[c] < PATH_MAX_POINTS &&
                (!ch->ball.report.landed || f % 10 == 0)) {
                const dReal *p = dBodyGetPosition(ch->ball.body);
                g.path[c][g.n_path[c]][0] = p[0], g.path[c][g.n_path[c]++][1] = p[2];
            }
        }
    }
    int landed = 0;
    double worst_all = 0;
    for (int c = 0; c < CHARACTERS; c++) {
        const msyn_ball_report *r = &g.who[c]->ball.report;
        landed += r->landed;
        worst_all = worst[c] > worst_all ? worst[c] : worst_all;
        printf("character %d: released at %.3f s, %.2f m/s; landed %s at (%.3f, %.3f, %.3f) m; "
               "worst joint-stop violation %.3f deg\n", c + 1, r->release_time_s,
               r->release_speed_mps, r->landed ? "yes" : "no", r->landing_point_world[0],
               r->landing_point_world[1], r->landing_point_world[2], worst[c] * 180 / M_PI);
    }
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
    printf("game: %d of %d balls landed; worst joint-stop violation %.3f deg; wrote %s, "
           "game.glb, bodies.json, bodies.csv\n", landed, CHARACTERS, worst_all * 180 / M_PI, png);
    for (int c = 0; c < CHARACTERS; c++)
        msyn_character_destroy(g.who[c]);
    msyn_character_motion_free(&motion);
    msyn_twin_free(&tw);
    dJointGroupDestroy(g.contacts);
    dSpaceDestroy(g.space);
    dWorldDestroy(g.world);
    dCloseODE();
    // every ball landed, no joint more than 1 degree past its stop
    return landed == CHARACTERS && worst_all * 180 / M_PI <= 1.0 ? 0 : 1;
}
