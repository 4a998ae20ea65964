// The throw atlas (plugin/throw_atlas.h): bilinear interpolation at
// hand-computed points (an unreachable corner dropped, outside the grid the
// nearest reachable cell), the plan's heading and predicted landing in z-up
// and y-up worlds, the JSON round trip and the refusal of another format,
// version, model or synergy set, a truncated file and NaN cells; then a small
// atlas of the twin's throw: the same bytes for 1 and 2 threads (and, on a
// 4 x 2 grid swept both ways along d, for 1, 2 and 3 threads), releases
// upward or level, and a refined plan a character lands within 1 cm of;
// `msyn throw --target` on 1 and 2 threads writes the same report (wall times
// aside).
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <json.h>

#include "character.h"
#include "ode_world.h"
#include "test_cli.h"
#include "throw_atlas.h"
#include "twin_throw.h"

// A 3 x 2 atlas (d 2, 3, 4 m; h 0, 1 m) of two synergies whose numbers are
// linear in (d, h): gain_0 = d + 10 h, gain_1 = 1, shift_0 = 0.01 d, pace 1,
// release 1 + 0.1 h; bearing 0.3 rad, landing 2 cm beyond d.
static void synthetic(msyn_throw_atlas *a)
{
    memset(a, 0, sizeof *a);
    a->nd = 3, a->nh = 2, a->d0 = 2, a->dstep = 1, a->h0 = 0, a->hstep = 1;
    a->n_syn = 2, a->n_target = 4, a->t0 = 0, a->period = 0.5, a->pivot = 1, a->dt = 0.002;
    a->reach_radius = 0.1, a->ball_radius = 0.11, a->gravity = 9.81, a->predictive_stops = 1;
    a->spawn[0] = -0.25, a->spawn[1] = 0.5;
    snprintf(a->model_fp, sizeof a->model_fp, "0123456789abcdef");
    snprintf(a->synergy_fp, sizeof a->synergy_fp, "fedcba9876543210");
    a->C0 = calloc(8, sizeof(double));
    a->cell = calloc(6, sizeof *a->cell);
    for (int i = 0; i < 8; i++)
        a->C0[i] = 0.1 * i;
    for (int ih = 0; ih < 2; ih++)
        for (int id = 0; id < 3; id++) {
            msyn_atlas_cell *c = &a->cell[ih * 3 + id];
            c->d = 2 + id, c->h = ih;
            c->shape.gain[0] = c->d + 10 * c->h, c->shape.gain[1] = 1;
            c->shape.shift[0] = 0.01 * c->d, c->shape.pace = 1, c->shape.release = 1 + 0.1 * c->h;
            c->reachable = 1, c->error = 0.02, c->bearing = 0.3;
            c->landing[0] = (c->d + 0.02) * cos(0.3), c->landing[1] = (c->d + 0.02) * sin(0.3);
            c->landing[2] = c->h, c->correlation = 0.9, c->release_angle_deg = 20, c->rollouts = 7;
        }
}

// Cell (4 m, 1 m) of the burst family: burst b of synergy j at 1 + 0.1 j + 0.3 b
// s, 0.25 + 0.05 b long.
static void burst_corner(msyn_throw_atlas *a)
{
    msyn_atlas_cell *c = &a->cell[5];
    c->bursts = c->shape.bursts = 1;
    for (int j = 0; j < 2; j++)
        for (int b = 0; b < MSYN_ST_BURSTS; b++)
            c->shape.burst_on[j][b] = 1 + 0.1 * j + 0.3 * b, c->shape.burst_len[j][b] = 0.25 + 0.05 * b;
}

static void interpolation_hand_points(void **st)
{
    (void)st;
    msyn_throw_atlas a;
    synthetic(&a);
    msyn_throw_shape sh;
    double psi, e;
    int reach;
    // (2.5, 0.25): corners (2,0) (3,0) (2,1) (3,1) weighted 0.375 0.375 0.125 0.125
    assert_int_equal(msyn_throw_atlas_interpolate(&a, 2.5, 0.25, &sh, &psi, &e, &reach), 0);
    assert_true(fabs(sh.gain[0] - 5.0) < 1e-12);  // 2.5 + 10 * 0.25
    assert_true(fabs(sh.shift[0] - 0.025) < 1e-12);
    assert_true(fabs(sh.release - 1.025) < 1e-12);
    assert_true(fabs(psi - 0.3) < 1e-12 && fabs(e - 0.02) < 1e-12 && reach == 1);
    // corner (3, 1) unreachable: weights 0.375, 0.375, 0.125 renormalised by 0.875
    a.cell[1 * 3 + 1].reachable = 0;
    assert_int_equal(msyn_throw_atlas_interpolate(&a, 2.5, 0.25, &sh, &psi, &e, &reach), 0);
    double want = (0.375 * 2 + 0.375 * 3 + 0.125 * 12) / 0.875;
    assert_true(fabs(sh.gain[0] - want) < 1e-12);
    assert_int_equal(reach, 0);
    // on the grid's last cell exactly, and outside it: the nearest reachable cell
    assert_int_equal(msyn_throw_atlas_interpolate(&a, 4.0, 1.0, &sh, &psi, &e, &reach), 0);
    assert_true(fabs(sh.gain[0] - 14.0) < 1e-12 && reach == 1);
    assert_int_equal(msyn_throw_atlas_interpolate(&a, 9.0, 0.2, &sh, &psi, &e, &reach), 0);
    assert_true(fabs(sh.gain[0] - 4.0) < 1e-12 && reach == 0); // (4, 0)
    // the midway correction: 4 u (1 - u) times the midway errors, blended along the other axis
    a.cell[1 * 3 + 1].reachable = 1;
    a.cell[0].mid_d_error = 0.1, a.cell[3].mid_d_error = 0.3; // (2 -> 3 m at h 0 and 1)
    assert_int_equal(msyn_throw_atlas_interpolate(&a, 2.5, 0.25, &sh, &psi, &e, &reach), 0);
    double delta = 1.0 * (0.75 * 0.1 + 0.25 * 0.3); // u = 0.5: the bump is 1
    assert_true(fabs(sh.gain[0] - (2.5 - delta + 2.5)) < 1e-12); // asked for d - delta
    a.cell[0].mid_h_error = 0.2;                                  // (h 0 -> 1 at 2 m)
    assert_int_equal(msyn_throw_atlas_interpolate(&a, 2.5, 0.25, &sh, &psi, &e, &reach), 0);
    delta += 4 * 0.25 * 0.75 * (0.5 * 0.2 + 0.5 * 0.0);
    assert_true(fabs(sh.gain[0] - (2.5 - delta + 2.5)) < 1e-12);
    // families never mixed: (4, 1) of bursts; at (3.75, 0.75) it weighs most
    // (0.5625), so the plan is its bursts alone; at (3.25, 0.75) (3, 1) weighs
    // most: the smooth corners (3,0) 0.1875, (4,0) 0.0625, (3,1) 0.5625 renormalised
    a.cell[0].mid_d_error = a.cell[3].mid_d_error = a.cell[0].mid_h_error = 0;
    burst_corner(&a);
    assert_int_equal(msyn_throw_atlas_interpolate(&a, 3.75, 0.75, &sh, &psi, &e, &reach), 0);
    assert_true(sh.bursts && reach == 0);
    assert_memory_equal(sh.burst_on, a.cell[5].shape.burst_on, sizeof sh.burst_on);
    assert_memory_equal(sh.burst_len, a.cell[5].shape.burst_len, sizeof sh.burst_len);
    assert_int_equal(msyn_throw_atlas_interpolate(&a, 3.25, 0.75, &sh, &psi, &e, &reach), 0);
    assert_true(!sh.bursts && reach == 0);
    assert_true(fabs(sh.gain[0] - (0.1875 * 3 + 0.0625 * 4 + 0.5625 * 13) / 0.8125) < 1e-12);
    // a burst plan's C(t): full drive inside a burst (its ramps 10 ms), 0 outside
    msyn_planned_throw p = {.shape = a.cell[5].shape};
    double C[8];
    msyn_throw_plan_coeffs(&a, &p, C); // samples at 0, 0.5, 1, 1.5 s
    assert_true(C[0] == 0 && C[2] == 0 && C[4] == 0.5 && C[5] == 0); // c0 at 1 s: the ramp's middle
    assert_true(C[6] == 1 && C[7] == 1); // 1.5 s: inside both second bursts (1.3-1.6, 1.4-1.7 s)
    for (int i = 0; i < 6; i++)
        a.cell[i].reachable = 0;
    assert_int_equal(msyn_throw_atlas_interpolate(&a, 2.5, 0.25, &sh, &psi, &e, &reach), MSYN_EINVAL);
    msyn_throw_atlas_free(&a);
}

static void plan_geometry(void **st)
{
    (void)st;
    msyn_throw_atlas a;
    synthetic(&a);
    char err[256];
    // z up, thrower at (1, 2, 0.5); target 2.5 m away at bearing 1 rad, 0.25 m up
    msyn_thrower_place pl = {{1, 2, 0.5}, {0, 0, 1}};
    double T[3] = {1 + 2.5 * cos(1.0), 2 + 2.5 * sin(1.0), 0.75};
    msyn_planned_throw p;
    assert_int_equal(msyn_throw_plan(&a, &pl, T, NULL, &p, err, sizeof err), 0);
    assert_true(fabs(p.d - 2.5) < 1e-12 && fabs(p.h - 0.25) < 1e-12);
    assert_true(fabs(p.heading - 0.7) < 1e-12); // bearing 1 minus the landing's 0.3
    assert_true(fabs(p.predicted_landing[0] - (1 + 2.52 * cos(1.0))) < 1e-12);
    assert_true(fabs(p.predicted_landing[1] - (2 + 2.52 * sin(1.0))) < 1e-12);
    assert_true(fabs(p.predicted_landing[2] - 0.75) < 1e-12);
    assert_true(fabs(p.predicted_error - 0.02) < 1e-12 && p.reachable && !p.refined);
    // y up: left is up x +x = -z, so a target along -z is at bearing +pi/2
    msyn_thrower_place py = {{0, 0, 0}, {0, 1, 0}};
    double Ty[3] = {0, 0.5, -3};
    assert_int_equal(msyn_throw_plan(&a, &py, Ty, NULL, &p, err, sizeof err), 0);
    assert_true(fabs(p.d - 3) < 1e-12 && fabs(p.h - 0.5) < 1e-12);
    assert_true(fabs(p.heading - (M_PI / 2 - 0.3)) < 1e-12);
    assert_true(fabs(p.predicted_landing[2] + 3.02) < 1e-12);
    // the C(t) of the plan: min(1, max(0, g c0(pivot + (t - pivot - shift) / pace)))
    double C[8];
    msyn_throw_plan_coeffs(&a, &p, C);
    for (int k = 0; k < 4; k++) { // g_1 = 1, shift_1 = 0: the recorded column
        assert_true(fabs(C[2 * k + 1] - 0.1 * (2 * k + 1)) < 1e-12);
        assert_true(C[2 * k] >= 0 && C[2 * k] <= 1);
    }
    // a task-space goal: the reachable cell of the nearest release (speed, angle)
    a.cell[4].release_speed = 6.0, a.cell[4].release_angle_deg = 30;  // (3 m, 1 m)
    a.cell[2].release_speed = 6.5, a.cell[2].release_angle_deg = 20;  // (4 m, 0 m)
    double gd, gh;
    int gc;
    assert_int_equal(msyn_throw_atlas_release_goal(&a, 6.2, 27, &gd, &gh, &gc), 0);
    assert_true(gc == 4 && gd == 3.0 && gh == 1.0); // 0.04 + 0.09 against 0.09 + 0.49
    assert_int_equal(msyn_throw_atlas_release_goal(&a, 6.4, 21, &gd, &gh, &gc), 0);
    assert_true(gc == 2 && gd == 4.0 && gh == 0.0);
    a.cell[2].reachable = 0;
    assert_int_equal(msyn_throw_atlas_release_goal(&a, 6.4, 21, &gd, &gh, &gc), 0);
    assert_int_equal(gc, 4);
    double bad[3] = {NAN, 0, 0};
    assert_int_equal(msyn_throw_plan(&a, &pl, bad, NULL, &p, err, sizeof err), MSYN_EINVAL);
    msyn_throw_atlas_free(&a);
}

// The file's text with the first `from` replaced by `to`, into path.
static void rewrite(const char *src, const char *path, const char *from, const char *to, long cut)
{
    FILE *f = fopen(src, "rb");
    assert_non_null(f);
    static char buf[1 << 20], out[1 << 20];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    if (cut > 0)
        buf[cut] = 0;
    char *at = from ? strstr(buf, from) : NULL;
    if (from)
        assert_non_null(at);
    if (at)
        snprintf(out, sizeof out, "%.*s%s%s", (int)(at - buf), buf, to, at + strlen(from));
    else
        snprintf(out, sizeof out, "%s", buf);
    f = fopen(path, "wb");
    fputs(out, f);
    fclose(f);
}

static void refused(const char *path, const char *needle)
{
    msyn_throw_atlas b;
    char err[512] = "";
    assert_int_not_equal(msyn_throw_atlas_read(path, &b, err, sizeof err), 0);
    print_message("refused: %s\n", err);
    assert_non_null(strstr(err, path));
    assert_non_null(strstr(err, needle));
}

static void json_round_trip_and_refusals(void **st)
{
    (void)st;
    msyn_throw_atlas a, b;
    synthetic(&a);
    a.cell[4].reachable = 0, a.cell[4].error = 0.25;
    burst_corner(&a);
    char path[300], bad[300], err[512];
    snprintf(path, sizeof path, "%s/atlas.json", test_dir);
    snprintf(bad, sizeof bad, "%s/bad.json", test_dir);
    assert_int_equal(msyn_throw_atlas_write(path, &a, err, sizeof err), 0);
    assert_int_equal(msyn_throw_atlas_read(path, &b, err, sizeof err), 0);
    assert_int_equal(b.nd, 3), assert_int_equal(b.nh, 2), assert_int_equal(b.n_syn, 2);
    assert_string_equal(b.model_fp, a.model_fp);
    assert_string_equal(b.synergy_fp, a.synergy_fp);
    assert_memory_equal(b.C0, a.C0, 8 * sizeof(double));
    assert_true(b.pivot == a.pivot && b.dt == a.dt && b.spawn[1] == a.spawn[1]);
    for (int i = 0; i < 6; i++) { // every number bitwise
        const msyn_atlas_cell *x = &a.cell[i], *y = &b.cell[i];
        assert_memory_equal(&x->shape, &y->shape, sizeof x->shape);
        assert_true(x->d == y->d && x->h == y->h && x->error == y->error);
        assert_int_equal(x->reachable, y->reachable);
        assert_memory_equal(x->landing, y->landing, sizeof x->landing);
        assert_true(x->bearing == y->bearing && x->correlation == y->correlation);
    }
    msyn_throw_atlas_free(&b);
    rewrite(path, bad, "\"version\": 2", "\"version\": 1", 0);
    refused(bad, "version 1");
    rewrite(path, bad, "\n          0.25,\n", "\n          -0.25,\n", 0); // cell 5's first length
    refused(bad, "cells[5].burst_len_s[0][0]");
    rewrite(path, bad, "\"burst_on_s\"", "\"burst_onset\"", 0);
    refused(bad, "cells[5].burst_on_s is missing");
    rewrite(path, bad, "msyn-throw-atlas", "msyn-other", 0);
    refused(bad, "format");
    rewrite(path, bad, "\"landing_error_m\": 0.25", "\"landing_error_m\": NaN", 0);
    refused(bad, "cells[4].landing_error_m");
    rewrite(path, bad, "\"pace\": 1", "\"pace\": -1", 0);
    refused(bad, "pace");
    rewrite(path, bad, "\"synergy_fingerprint\"", "\"synergy_print\"", 0);
    refused(bad, "synergy_fingerprint");
    rewrite(path, bad, NULL, NULL, 900);
    refused(bad, "truncated");
    // another model or synergy set: the twin's throw against these fingerprints
    msyn_skel_throw s;
    assert_int_equal(msyn_skel_throw_init_twin(&s, err, sizeof err), 0);
    assert_int_equal(msyn_throw_atlas_check(&a, &s, path, err, sizeof err), MSYN_EINVAL);
    assert_non_null(strstr(err, "model_fingerprint"));
    msyn_throw_atlas_fingerprints(&s, a.model_fp, a.synergy_fp);
    a.synergy_fp[0] = a.synergy_fp[0] == '0' ? '1' : '0';
    assert_int_equal(msyn_throw_atlas_check(&a, &s, path, err, sizeof err), MSYN_EINVAL);
    assert_non_null(strstr(err, "synergy_fingerprint"));
    msyn_skel_throw_free(&s);
    msyn_throw_atlas_free(&a);
}

static int make_twin(void *ctx, msyn_skel_throw *s, char *err, size_t n)
{
    (void)ctx;
    return msyn_skel_throw_init_twin(s, err, n);
}

static void twin_atlas(void **st)
{
    (void)st;
    char err[512];
    msyn_atlas_options o = msyn_default_atlas_options();
    o.d0 = 2.5, o.d1 = 3.0, o.h0 = 0.0, o.h1 = 0.5;
    msyn_throw_atlas a1, a2;
    o.threads = 1;
    assert_int_equal(msyn_throw_atlas_build(make_twin, NULL, &o, &a1, err, sizeof err), 0);
    o.threads = 2;
    assert_int_equal(msyn_throw_atlas_build(make_twin, NULL, &o, &a2, err, sizeof err), 0);
    assert_int_equal(a1.nd * a1.nh, 4);
    for (int i = 0; i < 4; i++) {
        const msyn_atlas_cell *x = &a1.cell[i], *y = &a2.cell[i];
        assert_memory_equal(&x->shape, &y->shape, sizeof x->shape); // any thread count
        assert_true(x->error == y->error && x->bearing == y->bearing);
        print_message("cell d %.1f h %.1f: %.2f cm, release %.3f s at %.1f deg, r %.3f, %d rollouts\n",
                      x->d, x->h, 100 * x->error, x->shape.release, x->release_angle_deg,
                      x->correlation, x->rollouts);
        assert_true(x->reachable && x->release_angle_deg >= 0.0);
        assert_true(x->correlation > 0.8 && x->correlation <= 1.0 + 1e-12);
    }
    msyn_skel_throw s;
    assert_int_equal(make_twin(NULL, &s, err, sizeof err), 0);
    assert_int_equal(msyn_throw_atlas_check(&a1, &s, "atlas", err, sizeof err), 0);
    // a refined plan, thrown by a character in a host world, lands where it says
    msyn_character_def def = msyn_default_character_def();
    msyn_character_def_set_throw(&def, &s);
    def.position[0] = 2, def.position[1] = -1;
    msyn_thrower_place pl = msyn_character_place(&def);
    msyn_plan_options po = msyn_default_plan_options();
    po.sim = &s, po.refine_ms = 1000, po.max_rollouts = 4;
    const double T[2][3] = {{2 + 2.0, -1 + 1.75, 0.3}, {2 - 8, -1, 0}}; // inside; far outside
    for (int i = 0; i < 2; i++) {
        msyn_planned_throw p;
        double L[3];
        assert_int_equal(msyn_throw_plan(&a1, &pl, T[i], &po, &p, err, sizeof err), 0);
        assert_int_equal(msyn_character_throw_plan(&def, &a1, &p, T[i], L, NULL, err, sizeof err), 0);
        double off = sqrt(pow(L[0] - p.predicted_landing[0], 2) + pow(L[1] - p.predicted_landing[1], 2) +
                          pow(L[2] - p.predicted_landing[2], 2));
        double miss = sqrt(pow(L[0] - T[i][0], 2) + pow(L[1] - T[i][1], 2) + pow(L[2] - T[i][2], 2));
        print_message("target %d: reachable %d, %d rollouts; lands %.4f m from the prediction, %.3f "
                      "m from the target\n", i, p.reachable, p.rollouts, off, miss);
        assert_true(p.refined && p.rollouts >= 1 && off < 0.01);
        assert_int_equal(p.reachable, i == 0);
        if (i == 0)
            assert_true(miss < 0.01);
    }
    msyn_skel_throw_free(&s);
    msyn_throw_atlas_free(&a1);
    msyn_throw_atlas_free(&a2);
}

// Two cells the same, wall time aside (field by field: no padding compared).
static void assert_same_cell(const msyn_atlas_cell *x, const msyn_atlas_cell *y)
{
    assert_memory_equal(&x->shape, &y->shape, sizeof x->shape);
    assert_memory_equal(x->landing, y->landing, sizeof x->landing);
    assert_memory_equal(x->release_pos, y->release_pos, sizeof x->release_pos);
    assert_memory_equal(x->release_vel, y->release_vel, sizeof x->release_vel);
    assert_true(x->error == y->error && x->bearing == y->bearing && x->correlation == y->correlation);
    assert_true(x->mid_d_error == y->mid_d_error && x->mid_h_error == y->mid_h_error);
    assert_true(x->reachable == y->reachable && x->rollouts == y->rollouts);
}

// The build's columns overlap on the pool (a column's h0 cell waits for the
// one before it in the sweep): d 2.5..4 m, the sweep starting at 3 m (the
// recorded throw's), so it goes both ways; 1, 2 and 3 threads fit the same
// cells, with the same starts, as a serial sweep (few rollouts: a quick test).
static void atlas_any_threads(void **st)
{
    (void)st;
    char err[512];
    msyn_atlas_options o = msyn_default_atlas_options();
    o.d0 = 2.5, o.d1 = 4.0, o.h0 = 0.0, o.h1 = 0.5, o.evals = 40, o.burst_evals = 40;
    msyn_throw_atlas a[3];
    for (int t = 0; t < 3; t++) {
        o.threads = t + 1;
        assert_int_equal(msyn_throw_atlas_build(make_twin, NULL, &o, &a[t], err, sizeof err), 0);
        assert_int_equal(a[t].nd * a[t].nh, 8);
    }
    int reachable = 0;
    for (int i = 0; i < 8; i++) {
        reachable += a[0].cell[i].reachable;
        assert_true(a[0].cell[i].rollouts > 0 && a[0].cell[i].error < 100);
        for (int t = 1; t < 3; t++)
            assert_same_cell(&a[0].cell[i], &a[t].cell[i]);
    }
    print_message("4 x 2 atlas, 40 rollouts per cell: %d of 8 cells reachable, the same on 1, 2, 3 "
                  "threads\n", reachable);
    // a serial sweep's starts: the first row's 2.5 m cell is started from the 3 m one
    msyn_skel_throw s;
    assert_int_equal(make_twin(NULL, &s, err, sizeof err), 0);
    s.sk->predictive_stops = o.predictive_stops;
    msyn_atlas_cell c;
    assert_int_equal(msyn_throw_atlas_fit_cell(&s, &a[1], 2.5, 0.0, &a[1].cell[1].shape, &o, &c,
                                               err, sizeof err), 0);
    assert_memory_equal(&c.shape, &a[1].cell[0].shape, sizeof c.shape);
    assert_true(c.error == a[1].cell[0].error);
    msyn_skel_throw_free(&s);
    for (int t = 0; t < 3; t++)
        msyn_throw_atlas_free(&a[t]);
}

// The CLI: bad atlases and options exit 2 naming file and field; the bundled
// atlas plans and throws, its report has every per-target field.
static void command_line(void **st)
{
    (void)st;
    msyn_throw_atlas a;
    synthetic(&a);
    char path[300], bad[300], err[512];
    snprintf(path, sizeof path, "%s/other.json", test_dir);
    snprintf(bad, sizeof bad, "%s/v2.json", test_dir);
    assert_int_equal(msyn_throw_atlas_write(path, &a, err, sizeof err), 0);
    rewrite(path, bad, "\"version\": 2", "\"version\": 1", 0);
    assert_int_equal(test_cli_run("throw --atlas $D/v2.json --target 3,0,0 --out $D/t"), 2);
    assert_true(test_cli_stderr_has("v2.json: version 1, this library reads version 2"));
    assert_int_equal(test_cli_run("throw --atlas $D/other.json --target 3,0,0 --out $D/t"), 2);
    assert_true(test_cli_stderr_has("other.json: model_fingerprint"));
    assert_int_equal(test_cli_run("atlas --plot $D/v2.json"), 2);
    assert_int_equal(test_cli_run("atlas --distances 3:2:0.5 --out $D/x.json"), 2);
    assert_int_equal(test_cli_run("throw --target 3,0 --out $D/t"), 2);
    assert_int_equal(test_cli_run("throw --target 3,0,0 --target-distance 4 --out $D/t"), 2);
    assert_int_equal(test_cli_run("throw --target 3,1,0.3 --target 20,0,0 --refine-ms 50 "
                                  "--out $D/t"), 0);
    char rep[400], buf[1 << 14] = "";
    snprintf(rep, sizeof rep, "%s/t/report.json", test_dir);
    FILE *f = fopen(rep, "r");
    assert_non_null(f);
    buf[fread(buf, 1, sizeof buf - 1, f)] = 0;
    fclose(f);
    const char *fields[] = {"landing_error_m", "predicted_landing", "plan_us", "refine_ms",
                            "rollouts", "reachable"};
    for (size_t i = 0; i < sizeof fields / sizeof *fields; i++)
        assert_non_null(strstr(buf, fields[i]));
    assert_non_null(strstr(buf, "\"reachable\": false")); // the 20 m target
    assert_int_equal(test_cli_run("atlas --plot $D/other.json --out $D/other.png"), 0);
    // a task-space goal and frames of every throw
    assert_int_equal(test_cli_run("throw --release 5,30 --release 6 --out $D/g"), 2);
    assert_int_equal(test_cli_run("throw --release 5,30 --target-distance 3 --out $D/g"), 2);
    assert_int_equal(test_cli_run("throw --target 3,0,0 --release 5.5,25 --frames --out $D/g"), 0);
    snprintf(rep, sizeof rep, "%s/g/report.json", test_dir);
    json_object *r = json_object_from_file(rep), *arr, *g, *v;
    assert_non_null(r);
    assert_true(json_object_object_get_ex(r, "targets", &arr) && json_object_array_length(arr) == 2);
    g = json_object_array_get_idx(arr, 1);
    assert_true(json_object_object_get_ex(g, "release_goal", &v));
    assert_true(json_object_object_get_ex(v, "speed_mps", &v) && json_object_get_double(v) == 5.5);
    assert_true(json_object_object_get_ex(g, "goal_cell", &v));
    assert_true(json_object_object_get_ex(g, "landing_error_m", &v));
    assert_false(json_object_object_get_ex(json_object_array_get_idx(arr, 0), "release_goal", &v));
    json_object_put(r);
    const char *files[] = {"g/strip.png", "g/throw.gif", "g/frames/frame_000.png", "g/strip_2.png",
                           "g/throw_2.gif", "g/frames_2/frame_000.png"};
    for (size_t i = 0; i < sizeof files / sizeof *files; i++) {
        snprintf(rep, sizeof rep, "%s/%s", test_dir, files[i]);
        f = fopen(rep, "rb");
        assert_non_null(f);
        fclose(f);
    }
    msyn_throw_atlas_free(&a);
}

// A report without its wall times (plan_us, refine_ms), as text (free it).
static char *report_untimed(const char *dir)
{
    char path[400];
    snprintf(path, sizeof path, "%s/%s/report.json", test_dir, dir);
    json_object *o = json_object_from_file(path), *arr;
    assert_non_null(o);
    assert_true(json_object_object_get_ex(o, "targets", &arr));
    assert_int_equal(json_object_array_length(arr), 5);
    for (size_t i = 0; i < json_object_array_length(arr); i++) {
        json_object *t = json_object_array_get_idx(arr, i), *v;
        assert_true(json_object_object_get_ex(t, "plan_us", &v));
        assert_true(json_object_object_get_ex(t, "refine_ms", &v));
        json_object_object_del(t, "plan_us");
        json_object_object_del(t, "refine_ms");
    }
    char *text = strdup(json_object_to_json_string_ext(o, JSON_C_TO_STRING_PLAIN));
    json_object_put(o);
    return text;
}

// Targets in parallel: the refinement's budget in rollouts only (a wall-clock
// budget that binds would make the rollouts depend on the machine's load),
// the 20 m target using all of it.
static void throw_threads(void **st)
{
    (void)st;
    const char *targets = "throw --target 3,1,0.3 --target 2.5,-1,0 --target 20,0,0 "
                          "--target 4,0,0.5 --target 3.5,0.5,0.2 --refine-ms 60000";
    char cmd[400];
    snprintf(cmd, sizeof cmd, "%s --threads 1 --out $D/p1", targets);
    assert_int_equal(test_cli_run(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s --threads 2 --out $D/p2", targets);
    assert_int_equal(test_cli_run(cmd), 0);
    char *one = report_untimed("p1"), *two = report_untimed("p2");
    assert_non_null(strstr(one, "\"rollouts\":6")); // the 20 m target: every rollout allowed
    assert_string_equal(one, two);
    free(one), free(two);
    assert_int_equal(test_cli_run("throw --threads 0 --target 3,0,0 --out $D/p0"), 2);
    assert_int_equal(test_cli_run("throw --threads 2 --target-distance 3 --out $D/p0"), 2);
}

int main(void)
{
    msyn_ode_init();
    const struct CMUnitTest tests[] = {cmocka_unit_test(interpolation_hand_points),
                                       cmocka_unit_test(plan_geometry),
                                       cmocka_unit_test(json_round_trip_and_refusals),
                                       cmocka_unit_test(twin_atlas),
                                       cmocka_unit_test(atlas_any_threads),
                                       cmocka_unit_test(command_line),
                                       cmocka_unit_test(throw_threads)};
    int rc = cmocka_run_group_tests(tests, test_cli_setup, test_dir_teardown);
    msyn_ode_close();
    return rc;
}
