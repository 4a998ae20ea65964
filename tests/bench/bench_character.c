// Characters in a host's world: the cost of one host frame (every character's
// before_step, the host's collision pass, one dWorldQuickStep at ODE's default
// 20 iterations, every after_step) with one character and with eight in the
// same y-up world, over the twin's whole throw (1.5 s at 2 ms a step).
#include "bench.h"
#include "character.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_CHARACTERS = 8, FRAMES = 750 };

typedef struct scene {
    int n;
    msyn_twin tw;
    msyn_character_motion motion;
} scene;

static double frame_us(void *arg)
{
    scene *s = arg;
    dWorldID w = dWorldCreate();
    dSpaceID space = dHashSpaceCreate(0);
    dWorldSetGravity(w, 0, -9.81, 0);
    dCreatePlane(space, 0, 1, 0, 0);
    msyn_character_def d = msyn_default_character_def();
    d.world = w, d.space = space;
    d.up[1] = 1, d.up[2] = 0;
    d.stepper = MSYN_STEPPER_QUICKSTEP;
    msyn_character_def_set_motion(&d, &s->motion);
    msyn_character *c[MAX_CHARACTERS];
    char err[256];
    for (int i = 0; i < s->n; i++) {
        d.position[0] = 3.0 * (i % 4), d.position[2] = 3.0 * (i / 4), d.heading = 0.5 * i;
        if (!(c[i] = msyn_character_create(&d, err, sizeof err))) {
            fprintf(stderr, "bench_character: %s\n", err);
            exit(1);
        }
    }
    double t0 = bench_now();
    for (int f = 0; f < FRAMES; f++) {
        for (int i = 0; i < s->n; i++)
            msyn_character_before_step(c[i], d.dt, err, sizeof err);
        dSpaceCollide(space, NULL, msyn_character_near_callback);
        dWorldQuickStep(w, d.dt);
        for (int i = 0; i < s->n; i++)
            msyn_character_after_step(c[i], err, sizeof err);
    }
    double us = (bench_now() - t0) * 1e6 / FRAMES;
    for (int i = 0; i < s->n; i++)
        msyn_character_destroy(c[i]);
    dSpaceDestroy(space);
    dWorldDestroy(w);
    return us;
}

void bench_character(void)
{
    static scene s;
    char err[256];
    msyn_twin_def td = msyn_default_twin_def();
    if (msyn_twin_make(&td, &s.tw, err, sizeof err) ||
        msyn_character_motion_twin(&s.motion, &s.tw, err, sizeof err)) {
        fprintf(stderr, "bench_character: %s\n", err);
        return;
    }
    dInitODE2(0);
    s.n = 1;
    double one = bench_median(frame_us, &s, 5);
    bench_report("character_frame_us", one, "us", "host frame, 1 character, QuickStep 20");
    s.n = 8;
    double eight = bench_median(frame_us, &s, 5);
    bench_report("characters8_frame_us", eight, "us", "<= 8.5 x character_frame_us");
    bench_report("characters8_ratio", eight / one, "x", "<= 8.5");
    dCloseODE();
    msyn_character_motion_free(&s.motion);
    msyn_twin_free(&s.tw);
}
