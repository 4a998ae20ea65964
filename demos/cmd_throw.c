// msyn throw: the recorded twin's throw with a ball in the right hand, and
// throws to new targets by adapting the synergy coefficients C(t) (W fixed)
// and the release time (demos/skel_throw.h).
#include "cli.h"
#include "csv_table.h"
#include "json_file.h"
#include "plot.h"
#include "skel_throw.h"
#include "throw_frames.h"
#include "throw_input.h"

#include <getopt.h>
#include <json.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_TARGETS = 4 };

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: msyn throw [--from-twin | --synergies W.csv --coeffs C.csv --params P.json\n"
            "                  [--recorded T.csv] [--kinematics K.csv]] [--target-distance D[,D...]]\n"
            "                  [--release-time S] [--restitution E] [--friction MU]\n"
            "                  [--report FILE.json] [--frames] --out DIR\n\n"
            "A recorded throw on the skeleton with a size-5 football (0.43 kg, r 0.11 m) in the\n"
            "right hand, released at peak hand speed along the throw direction; free flight,\n"
            "ground and target contacts through ODE. The other DOF follow the recorded motion.\n"
            "  --from-twin          the twin's own throw: its hidden parameters P*, synergies W*,\n"
            "                       coefficients C*(t) (the default)\n"
            "  --synergies W.csv    a calibrated model instead: W (rows m1..m6), C(t), muscle\n"
            "  --coeffs C.csv       parameters, e.g. msyn pipeline's W.csv, C_adapted.csv and\n"
            "  --params P.json      params_calibrated.json\n"
            "  --recorded T.csv     the flexion angles C.csv replays (its first sample is the start\n"
            "                       pose; default models/data/twin/target.csv)\n"
            "  --kinematics K.csv   the other DOF (default models/data/twin/kinematics.csv)\n"
            "  --target-distance D  adapt C(t) (W fixed) and the release time so the ball lands on\n"
            "                       a target D m ahead (up to 4 targets, comma separated):\n"
            "                       c_j(t) = g_j c_j(t - s_j); cost = landing error + change from\n"
            "                       the recorded C(t) and release + effort. Where that lands short\n"
            "                       by 10 cm or more, C(t) made anew of two full-drive bursts per\n"
            "                       synergy (10 ms ramps; global search, seeded: the same throw\n"
            "                       every run; the release time solved per rollout from the\n"
            "                       held ball's free flight; 10-60 s). Reports whether each\n"
            "                       lands within 10 cm.\n"
            "  --release-time S     without a target: release at S s instead of at peak speed\n"
            "  --restitution E      ball bounce, [0, 1] (default 0.5)\n"
            "  --friction MU        ball friction, >= 0 (default 0.6)\n"
            "  --report FILE.json   the ball report (default DIR/report.json)\n"
            "  --frames             pictures (cairo, side view) of the first target's throw (or the\n"
            "                       recorded one): DIR/frames/frame_NNN.png every 20 ms, DIR/strip.png,\n"
            "                       DIR/throw.gif (the frames animated, looping)\n"
            "Writes DIR/report.json, DIR/C_recorded.csv, and per target DIR/C_adapted_<D>m.csv,\n"
            "DIR/ball_path_<D>m.csv, and DIR/throws.png (ball paths and C(t)).\n");
}

static json_object *ball_json(const msyn_skel_throw_result *r, double D, int n)
{
    const msyn_ball_report *b = &r->report;
    const msyn_skel_throw_change *c = &r->change;
    json_object *o = json_object_new_object();
#define NUM(k, v) json_object_object_add(o, k, isfinite(v) ? json_object_new_double(v) : NULL)
    NUM("target_distance_m", D);
    json_object_object_add(o, "released", json_object_new_int(b->release_count));
    NUM("release_time_s", b->release_time_s);
    NUM("release_speed_mps", b->release_speed_mps);
    NUM("release_angle_deg", b->release_angle_deg);
    NUM("release_height_m", b->release_pos[2]);
    json_object_object_add(o, "landed", json_object_new_boolean(b->landed));
    json_object_object_add(o, "landed_on_target", json_object_new_boolean(b->landed_on_target));
    NUM("landing_distance_m", b->landed ? b->landing_distance_m : NAN);
    NUM("landing_error_m", b->landed && D > 0 ? b->landing_error_m : NAN);
    NUM("flight_time_s", b->landed ? b->flight_time_s : NAN);
    if (D > 0)
        json_object_object_add(o, "hit", json_object_new_boolean(b->landed && b->landing_error_m < 0.1));
    json_object_object_add(o, "c_form", json_object_new_string(c->bursts ? "bursts" : "scaled"));
    if (!c->bursts) {
        json_object *g = json_object_new_array(), *sh = json_object_new_array();
        for (int j = 0; j < n; j++) {
            json_object_array_add(g, json_object_new_double(c->gain[j]));
            json_object_array_add(sh, json_object_new_double(c->shift[j]));
        }
        json_object_object_add(o, "synergy_gains", g);
        json_object_object_add(o, "synergy_shifts_s", sh);
    } else { // per synergy, its bursts' [start, end] (s)
        json_object *bs = json_object_new_array();
        for (int j = 0; j < n; j++) {
            json_object *bj = json_object_new_array();
            for (int k = 0; k < MSYN_ST_BURSTS; k++)
                if (c->burst_len[j][k] > 0) {
                    json_object *iv = json_object_new_array();
                    json_object_array_add(iv, json_object_new_double(c->burst_on[j][k]));
                    json_object_array_add(iv, json_object_new_double(c->burst_on[j][k] + c->burst_len[j][k]));
                    json_object_array_add(bj, iv);
                }
            json_object_array_add(bs, bj);
        }
        json_object_object_add(o, "synergy_bursts_s", bs);
    }
    NUM("c_change_rms", r->c_change_rms);
    if (D > 0)
        json_object_object_add(o, "throws_simulated", json_object_new_int(r->evaluations));
#undef NUM
    return o;
}

static int write_C(const char *path, const msyn_skel_throw *s, const msyn_skel_throw_result *r,
                   char *err, size_t n)
{
    int N = s->n_syn;
    const char *names[1 + MSYN_ST_NMAX] = {"time_s", "c1", "c2", "c3", "c4", "c5", "c6", "c7", "c8"};
    msyn_table t;
    int rc = msyn_table_init(&t, s->n_target, 1 + N, names, NULL, NULL);
    if (rc)
        return msyn_fail(err, n, rc, "out of memory");
    for (int k = 0; k < s->n_target; k++) {
        t.data[k * (1 + N)] = s->target_time[k];
        for (int j = 0; j < N; j++)
            t.data[k * (1 + N) + 1 + j] = msyn_skel_throw_coeff(s, r, k, j);
    }
    rc = msyn_table_write(path, &t, 9, err, n);
    msyn_table_free(&t);
    return rc;
}

static int write_path(const char *path, const msyn_skel_throw_result *r, char *err, size_t n)
{
    const char *names[4] = {"time_s", "x_m", "y_m", "z_m"};
    msyn_table t;
    int rc = msyn_table_init(&t, r->n_path, 4, names, NULL, NULL);
    if (rc)
        return msyn_fail(err, n, rc, "out of memory");
    memcpy(t.data, r->path, sizeof(double) * 4 * (size_t)r->n_path);
    rc = msyn_table_write(path, &t, 9, err, n);
    msyn_table_free(&t);
    return rc;
}

// Ball paths (distance ahead vs height), then one panel of c_j(t) per throw:
// recorded dashed, adapted solid.
static int plot(const char *path, const msyn_skel_throw *s, const msyn_skel_throw_result *r,
                const double *D, int nt, char *err, size_t n)
{
    static double px[MAX_TARGETS][400], pz[MAX_TARGETS][400];
    static double ct[MAX_TARGETS + 1][MSYN_ST_NMAX][400], tt[400];
    static char lab[MAX_TARGETS][32], title[MAX_TARGETS][64];
    static const char *const cname[MSYN_ST_NMAX] = {"c1", "c2", "c3", "c4", "c5", "c6", "c7", "c8"};
    msyn_series ps[MAX_TARGETS], cs[MAX_TARGETS][2 * MSYN_ST_NMAX];
    int N = s->n_syn;
    msyn_panel p[1 + MAX_TARGETS];
    int m = s->n_target < 400 ? s->n_target : 400;
    const msyn_ball_def *bd = &s->ball_def;
    for (int k = 0; k < m; k++)
        tt[k] = s->target_time[k];
    for (int j = 0; j < N; j++)
        for (int k = 0; k < m; k++)
            ct[MAX_TARGETS][j][k] = s->C0[k * N + j];
    for (int i = 0; i < nt; i++) {
        for (int k = 0; k < r[i].n_path; k++) {
            const double *q = r[i].path + 4 * k;
            px[i][k] = (q[1] - bd->origin[0]) * bd->direction[0] + (q[2] - bd->origin[1]) * bd->direction[1];
            pz[i][k] = q[3];
        }
        snprintf(lab[i], sizeof lab[i], "target %.1f m", D[i]);
        ps[i] = (msyn_series){.label = lab[i], .x = px[i], .y = pz[i], .n = r[i].n_path, .color = i + 1};
        for (int j = 0; j < N; j++) {
            for (int k = 0; k < m; k++)
                ct[i][j][k] = msyn_skel_throw_coeff(s, &r[i], k, j);
            cs[i][j] = (msyn_series){.label = cname[j], .x = tt, .y = ct[i][j], .n = m, .color = j + 1};
            cs[i][N + j] = (msyn_series){.x = tt, .y = ct[MAX_TARGETS][j], .n = m, .dashed = 1,
                                         .color = j + 1};
        }
        snprintf(title[i], sizeof title[i], "C(t) to %.1f m, dashed: recorded", D[i]);
        p[1 + i] = (msyn_panel){.title = title[i], .xlabel = "time (s)", .ylabel = "c",
                                .series = cs[i], .n_series = 2 * N};
    }
    p[0] = (msyn_panel){.title = "ball paths", .xlabel = "distance ahead (m)", .ylabel = "height (m)",
                        .series = ps, .n_series = nt};
    int cols = nt > 1 ? 2 : 1 + nt, rows = (1 + nt + cols - 1) / cols;
    return msyn_plot_lines(path, 700 * cols, 450 * rows, p, 1 + nt, cols, err, n);
}

int msyn_cmd_throw(int argc, char **argv)
{
    double D[MAX_TARGETS] = {0}, release = -1, restitution = 0.5, friction = 0.6;
    int nt = 0, frames = 0;
    const char *out = NULL, *report = NULL;
    static const struct option opts[] = {
        {"from-twin", no_argument, 0, 'T'},          {"target-distance", required_argument, 0, 'D'},
        {"release-time", required_argument, 0, 'r'}, {"restitution", required_argument, 0, 'e'},
        {"friction", required_argument, 0, 'f'},     {"report", required_argument, 0, 'R'},
        {"out", required_argument, 0, 'o'},          {"help", no_argument, 0, 'h'},
        {"frames", no_argument, 0, 'F'},            {"synergies", required_argument, 0, 'W'},
        {"coeffs", required_argument, 0, 'C'},       {"params", required_argument, 0, 'P'},
        {"recorded", required_argument, 0, 'Q'},     {"kinematics", required_argument, 0, 'K'},
        {0, 0, 0, 0}};
    static msyn_throw_input source;
    memset(&source, 0, sizeof source);
    int from_twin = 0;
    optind = 1;
    for (int c; (c = getopt_long(argc, argv, "h", opts, NULL)) != -1;) {
        switch (c) {
        case 'T': from_twin = 1; break;
        case 'W': source.synergies = optarg; break;
        case 'C': source.coeffs = optarg; break;
        case 'P': source.params = optarg; break;
        case 'Q': source.recorded = optarg; break;
        case 'K': source.kinematics = optarg; break;
        case 'F': frames = 1; break;
        case 'D': {
            char buf[256];
            snprintf(buf, sizeof buf, "%s", optarg);
            nt = 0;
            for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
                if (nt == MAX_TARGETS) {
                    fprintf(stderr, "msyn throw: --target-distance: at most %d targets\n", MAX_TARGETS);
                    return MSYN_EXIT_BAD_INPUT;
                }
                if (msyn_cli_double("throw", "target-distance", tok, &D[nt]))
                    return MSYN_EXIT_BAD_INPUT;
                if (!(D[nt] > 0 && D[nt] <= 50)) {
                    fprintf(stderr, "msyn throw: --target-distance %g must be in (0, 50] m\n", D[nt]);
                    return MSYN_EXIT_BAD_INPUT;
                }
                nt++;
            }
            break;
        }
        case 'r':
            if (msyn_cli_double("throw", "release-time", optarg, &release))
                return MSYN_EXIT_BAD_INPUT;
            break;
        case 'e':
            if (msyn_cli_double("throw", "restitution", optarg, &restitution))
                return MSYN_EXIT_BAD_INPUT;
            break;
        case 'f':
            if (msyn_cli_double("throw", "friction", optarg, &friction))
                return MSYN_EXIT_BAD_INPUT;
            break;
        case 'R': report = optarg; break;
        case 'o': out = optarg; break;
        case 'h': help(stdout); return MSYN_EXIT_OK;
        default: help(stderr); return MSYN_EXIT_BAD_INPUT;
        }
    }
    if (!out || optind < argc) {
        fprintf(stderr, "msyn throw: %s\n", out ? "unexpected argument" : "--out DIR is required");
        return MSYN_EXIT_BAD_INPUT;
    }
    int given = !!source.synergies + !!source.coeffs + !!source.params;
    if (given && given < 3) {
        fprintf(stderr, "msyn throw: --synergies, --coeffs and --params go together\n");
        return MSYN_EXIT_BAD_INPUT;
    }
    if (given && from_twin) {
        fprintf(stderr, "msyn throw: give --from-twin or --synergies/--coeffs/--params, not both\n");
        return MSYN_EXIT_BAD_INPUT;
    }
    if (!(restitution >= 0 && restitution <= 1) || !(friction >= 0)) {
        fprintf(stderr, "msyn throw: --restitution must be in [0, 1], --friction >= 0\n");
        return MSYN_EXIT_BAD_INPUT;
    }
    if (nt && release >= 0) {
        fprintf(stderr, "msyn throw: --release-time is adapted with --target-distance; give one\n");
        return MSYN_EXIT_BAD_INPUT;
    }
    if (release != -1 && !(release >= 0 && release <= 60)) {
        fprintf(stderr, "msyn throw: --release-time must be in [0, 60] s (within the throw)\n");
        return MSYN_EXIT_BAD_INPUT;
    }
    char err[512];
    static msyn_skel_throw s;
    msyn_skel_throw_def def;
    int rc;
    static char rec_path[4096], kin_path[4096]; // default: the bundled twin's
    if (given) {
        if ((rc = msyn_cli_bundled("throw", &source.recorded, "twin/target.csv", rec_path,
                                   sizeof rec_path)) ||
            (rc = msyn_cli_bundled("throw", &source.kinematics, "twin/kinematics.csv", kin_path,
                                   sizeof kin_path)) ||
            (rc = msyn_throw_input_load(&source, MSYN_ST_DT, &def))) {
            msyn_throw_input_free(&source);
            return rc;
        }
        rc = msyn_skel_throw_init(&s, &def, err, sizeof err);
    } else {
        rc = msyn_skel_throw_init_twin(&s, err, sizeof err);
    }
    if (rc) {
        if (given) // the model is the user's: say which files made it
            fprintf(stderr, "msyn throw: %s (%s, %s, %s)\n", err, source.params, source.synergies,
                    source.coeffs);
        else
            fprintf(stderr, "msyn throw: %s\n", err);
        msyn_throw_input_free(&source);
        return rc == MSYN_EINVAL || (given && rc == MSYN_EDIVERGED) ? MSYN_EXIT_BAD_INPUT
                                                                    : MSYN_EXIT_INTERNAL;
    }
    double t_end = s.target_time[s.n_target - 1];
    if (release > t_end) {
        fprintf(stderr, "msyn throw: --release-time %g s is after the throw's end (%g s)\n", release,
                t_end);
        msyn_skel_throw_free(&s);
        msyn_throw_input_free(&source);
        return MSYN_EXIT_BAD_INPUT;
    }
    s.ball_def.restitution = restitution;
    s.ball_def.friction = friction;
    static msyn_skel_throw_result res[MAX_TARGETS], nominal;
    rc = msyn_skel_throw_eval(&s, NULL, release, 0.0, &nominal);
    for (int i = 0; !rc && i < nt; i++)
        rc = msyn_skel_throw_fit(&s, D[i], &res[i], err, sizeof err);
    if (rc) {
        fprintf(stderr, "msyn throw: %s\n", err[0] ? err : msyn_strerror(rc));
        msyn_skel_throw_free(&s);
        msyn_throw_input_free(&source);
        return MSYN_EXIT_INTERNAL;
    }
    const msyn_ball_report *b = &nominal.report;
    printf("recorded throw (%s): release %.3f s at %.2f m/s, %.1f deg, %.2f m high; lands %.3f m "
           "ahead after %.3f s\n", given ? "calibrated model" : "the twin's truth",
           b->release_time_s, b->release_speed_mps, b->release_angle_deg, b->release_pos[2],
           b->landing_distance_m, b->flight_time_s);
    int hits = 0;
    for (int i = 0; i < nt; i++) {
        b = &res[i].report;
        int hit = b->landed && b->landing_error_m < 0.1;
        hits += hit;
        const msyn_skel_throw_change *c = &res[i].change;
        printf("target %.2f m: ", D[i]);
        if (c->bursts) { // C(t) made anew
            printf("C(t) of bursts (s)");
            for (int j = 0; j < s.n_syn; j++) {
                printf(" c%d", j + 1);
                int any = 0;
                for (int k = 0; k < MSYN_ST_BURSTS; k++)
                    if (c->burst_len[j][k] > 0)
                        printf("%s%.2f-%.2f", any++ ? "," : " ", c->burst_on[j][k],
                               c->burst_on[j][k] + c->burst_len[j][k]);
                if (!any)
                    printf(" -");
            }
        } else {
            printf("gains");
            for (int j = 0; j < s.n_syn; j++)
                printf(" %.2f", c->gain[j]);
            printf(", shifts (ms)");
            for (int j = 0; j < s.n_syn; j++)
                printf(" %.0f", 1e3 * c->shift[j]);
        }
        printf(" (C change %.3f RMS), release %.3f s at %.2f m/s, %.1f deg; lands %.3f m ahead, "
               "%.3f m from the centre: %s\n", res[i].c_change_rms, b->release_time_s,
               b->release_speed_mps, b->release_angle_deg, b->landing_distance_m, b->landing_error_m,
               hit ? "hit (within 10 cm)" : "MISSED (more than 10 cm)");
    }
    if (msyn_cli_mkdir("throw", out)) {
        msyn_skel_throw_free(&s);
        msyn_throw_input_free(&source);
        return MSYN_EXIT_BAD_INPUT;
    }
    char path[4096];
    json_object *o = json_object_new_object();
    json_object_object_add(o, "model", json_object_new_string(source.synergies ? "calibrated" : "twin"));
    json_object_object_add(o, "recorded", ball_json(&nominal, 0, s.n_syn));
    json_object *arr = json_object_new_array();
    for (int i = 0; i < nt; i++)
        json_object_array_add(arr, ball_json(&res[i], D[i], s.n_syn));
    json_object_object_add(o, "targets", arr);
    json_object_object_add(o, "targets_hit", json_object_new_int(hits));
    // the first throw's fields at the top level: the target's if any, else the recorded one's
    json_object *first = ball_json(nt ? &res[0] : &nominal, nt ? D[0] : 0, s.n_syn);
    json_object_object_foreach(first, key, val) json_object_object_add(o, key, json_object_get(val));
    json_object_put(first);
    rc = msyn_json_write_file(report ? report : msyn_cli_path(path, sizeof path, out, "report.json"),
                              o, err, sizeof err);
    json_object_put(o);
    if (!rc)
        rc = write_C(msyn_cli_path(path, sizeof path, out, "C_recorded.csv"), &s, NULL, err, sizeof err);
    for (int i = 0; !rc && i < nt; i++) {
        char name[64];
        snprintf(name, sizeof name, "C_adapted_%gm.csv", D[i]);
        rc = write_C(msyn_cli_path(path, sizeof path, out, name), &s, &res[i], err, sizeof err);
        snprintf(name, sizeof name, "ball_path_%gm.csv", D[i]);
        if (!rc)
            rc = write_path(msyn_cli_path(path, sizeof path, out, name), &res[i], err, sizeof err);
    }
    if (!rc) {
        if (nt)
            rc = plot(msyn_cli_path(path, sizeof path, out, "throws.png"), &s, res, D, nt, err, sizeof err);
        else
            rc = plot(msyn_cli_path(path, sizeof path, out, "throws.png"), &s, &nominal,
                      &nominal.report.landing_distance_m, 1, err, sizeof err);
    }
    if (!rc && frames) { // the first throw again, captured from 0.5 s on
        static msyn_frames fr;
        static msyn_skel_throw_result again;
        memset(&fr, 0, sizeof fr);
        fr.t_from = 0.5;
        s.on_sample = msyn_frames_capture;
        s.sample_ctx = &fr;
        rc = nt ? msyn_skel_throw_eval(&s, &res[0].change, res[0].report.release_time_s, D[0], &again)
                : msyn_skel_throw_eval(&s, NULL, release, 0.0, &again);
        s.on_sample = NULL;
        char title[128], fdir[4096], gpath[4096];
        if (nt)
            snprintf(title, sizeof title, "throw to a %.1f m target (landed %.2f m)", D[0],
                     again.report.landing_distance_m);
        else
            snprintf(title, sizeof title, "recorded throw (landed %.2f m)", again.report.landing_distance_m);
        msyn_cli_path(fdir, sizeof fdir, out, "frames");
        if (rc)
            snprintf(err, sizeof err, "the throw for the frames failed");
        else if (msyn_cli_mkdir("throw", fdir))
            rc = MSYN_EIO, snprintf(err, sizeof err, "cannot create the frames directory");
        else
            rc = msyn_frames_write(&fr, fdir, 2, msyn_cli_path(path, sizeof path, out, "strip.png"),
                                   msyn_cli_path(gpath, sizeof gpath, out, "throw.gif"), title, err,
                                   sizeof err);
    }
    msyn_skel_throw_free(&s);
    msyn_throw_input_free(&source);
    if (rc) {
        fprintf(stderr, "msyn throw: %s\n", err);
        return MSYN_EXIT_INTERNAL;
    }
    return MSYN_EXIT_OK;
}
