// Bad input across the loaders and the command line, as one table: each case
// writes its input files into a fresh directory, runs `msyn ARGS`, and expects
// exit status 2, its message fragment on stderr, and nothing written there (no
// output file, no leftover temporary). The binary is $MSYN (default build/msyn).
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static char root[] = "/tmp/msyn_badin_XXXXXX";
static const char *msyn;

// Generated inputs (filled in by setup): EMG at 2 kHz and 100 Hz, unevenly sampled EMG.
static char emg_2k[8192], emg_100[8192], emg_uneven[8192], emg_short[1024];

#define ACT6 "time_s,m1,m2,m3,m4,m5,m6\n"
#define ONE_MUSCLE(F0, JOINT)                                                                 \
    "{\"activation\": {\"tau_ne\": 0.001, \"tau_act\": 0.05, \"tau_deact\": 0.05},\n"        \
    " \"muscles\": [{\"name\": \"m3\", \"joint\": \"" JOINT "\", \"f0\": " F0 ",\n"         \
    "  \"l_opt\": 0.1157, \"l_tendon\": 0.2723, \"l_rest\": 0.1157, \"moment_arm\": 0.03,\n" \
    "  \"q_rest_deg\": 60, \"v_max\": 10, \"curves\": \"degroote2016\"}]}\n"
#define BVH_HEAD                                                                              \
    "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition "     \
    "Zrotation Yrotation Xrotation\n End Site\n {\n  OFFSET 0 1 0\n }\n}\n"

typedef struct file {
    const char *name, *text; // "<NUL>" in text is written as a 0 byte
} file;

typedef struct bad_case {
    const char *args;  // $D is the case's directory
    const char *frag;  // expected on stderr
    file in[3];
} bad_case;

static const bad_case cases[] = {
    // --- the program and its subcommands' arguments -------------------------
    {"", "usage: msyn COMMAND", {{0}}},
    {"frobnicate", "unknown command 'frobnicate'", {{0}}},
    {"demo --out $D/o extra", "unexpected argument 'extra'", {{0}}},
    {"demo --bogus", "usage: msyn demo", {{0}}},
    {"simulate --activations $D/a.csv --out $D/t.csv", "--model is required", {{"a.csv", ACT6 "0,0,0,0,0,0,0\n"}}},
    {"simulate --model leg --activations $D/a.csv --out $D/t.csv", "--model must be 'arm'",
     {{"a.csv", ACT6 "0,0,0,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv", "--out is required", {{"a.csv", ACT6 "0,0,0,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --excitations $D/a.csv --out $D/t.csv",
     "give exactly one of", {{"a.csv", ACT6 "0,0,0,0,0,0,0\n"}}},
    {"simulate --model arm --synergies $D/a.csv --out $D/t.csv", "--synergies and --coeffs go together",
     {{"a.csv", ACT6 "0,0,0,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --dt 0 --out $D/t.csv", "--dt must be > 0",
     {{"a.csv", ACT6 "0,0,0,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --dt fast --out $D/t.csv",
     "--dt: 'fast' is not a finite number", {{"a.csv", ACT6 "0,0,0,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --duration nan --out $D/t.csv",
     "--duration: 'nan' is not a finite number", {{"a.csv", ACT6 "0,0,0,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --rate 5000 --out $D/t.csv",
     "--rate must be > 0 and at most 1/dt", {{"a.csv", ACT6 "0,0,0,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --q0 1,2 --out $D/t.csv",
     "--q0: '1,2' is not three numbers", {{"a.csv", ACT6 "0,0,0,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --q0 0,500,0 --out $D/t.csv",
     "elbow_flexion 500 deg is outside the joint's range", {{"a.csv", ACT6 "0,0,0,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --lock knee --out $D/t.csv",
     "--lock: 'knee' is not shoulder, elbow or wrist", {{"a.csv", ACT6 "0,0,0,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --out $D/t.csv extra", "unexpected argument: extra",
     {{"a.csv", ACT6 "0,0,0,0,0,0,0\n"}}},
    // --- numeric CSV tables (activations here; every loader shares them) -----
    {"simulate --model arm --activations $D/missing.csv --out $D/t.csv", "missing.csv: cannot open", {{0}}},
    {"simulate --model arm --activations $D/a.csv --out $D/t.csv", "a.csv:1: empty file", {{"a.csv", ""}}},
    {"simulate --model arm --activations $D/a.csv --out $D/t.csv", "a.csv:2: no data rows",
     {{"a.csv", ACT6}}},
    {"simulate --model arm --activations $D/a.csv --out $D/t.csv", "a.csv: binary data (NUL byte)",
     {{"a.csv", ACT6 "0,0,0<NUL>,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --out $D/t.csv",
     "a.csv:1:1: first column must be 'time_s', not 't'",
     {{"a.csv", "t,m1,m2,m3,m4,m5,m6\n0,0,0,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --out $D/t.csv", "a.csv:1:3: column 'm1' appears twice",
     {{"a.csv", "time_s,m1,m1,m3,m4,m5,m6\n0,0,0,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --out $D/t.csv", "a.csv:1:4: empty column name",
     {{"a.csv", "time_s,m1,m2,,m4,m5,m6\n0,0,0,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --out $D/t.csv", "a.csv:3:3 (m2): 'abc' is not a number",
     {{"a.csv", ACT6 "0,0,0,0,0,0,0\n0.1,0,abc,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --out $D/t.csv", "a.csv:2:4 (m3): 'nan' is not finite",
     {{"a.csv", ACT6 "0,0,0,nan,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --out $D/t.csv", "a.csv:2:7 (m6): '-inf' is not finite",
     {{"a.csv", ACT6 "0,0,0,0,0,0,-inf\n"}}},
    {"simulate --model arm --activations $D/a.csv --out $D/t.csv", "a.csv:2:2 (m1): '1e999' is not finite",
     {{"a.csv", ACT6 "0,1e999,0,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --out $D/t.csv", "a.csv:3: 6 fields, the header has 7",
     {{"a.csv", ACT6 "0,0,0,0,0,0,0\n1,0,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --out $D/t.csv", "a.csv:2: 8 fields, the header has 7",
     {{"a.csv", ACT6 "0,0,0,0,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --out $D/t.csv",
     "a.csv:4:1 (time_s): time 0.1 does not increase (previous 0.2)",
     {{"a.csv", ACT6 "0,0,0,0,0,0,0\n0.2,0,0,0,0,0,0\n0.1,0,0,0,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --out $D/t.csv", "a.csv:2:4 (m3): 1.5 is outside [0, 1]",
     {{"a.csv", ACT6 "0,0,0,1.5,0,0,0\n"}}},
    {"simulate --model arm --activations $D/a.csv --out $D/t.csv",
     "a.csv:1:8: column 'm9' names no muscle of the model", {{"a.csv", "time_s,m1,m2,m3,m4,m5,m6,m9\n0,0,0,0,0,0,0,0\n"}}},
    {"simulate --model arm --excitations $D/u.csv --out $D/t.csv", "u.csv:1: no column for muscle 'm6'",
     {{"u.csv", "time_s,m1,m2,m3,m4,m5\n0,0,0,0,0,0\n"}}},
    // --- synergy W.csv / C.csv ----------------------------------------------
    {"simulate --model arm --synergies $D/W.csv --coeffs $D/C.csv --out $D/t.csv",
     "W.csv:3:2 (w1): weight -1 is negative",
     {{"W.csv", "muscle,w1\nm1,1\nm2,-1\nm3,0\nm4,0\nm5,0\nm6,0\n"}, {"C.csv", "time_s,c1\n0,0.5\n"}}},
    {"simulate --model arm --synergies $D/W.csv --coeffs $D/C.csv --out $D/t.csv",
     "C.csv has 2 coefficient columns, " ,
     {{"W.csv", "muscle,w1\nm1,1\nm2,1\nm3,0\nm4,0\nm5,0\nm6,0\n"}, {"C.csv", "time_s,c1,c2\n0,0.5,0.5\n"}}},
    {"simulate --model arm --synergies $D/W.csv --coeffs $D/C.csv --out $D/t.csv",
     "W.csv: no row for muscle 'm6'",
     {{"W.csv", "muscle,w1\nm1,1\nm2,1\nm3,0\nm4,0\nm5,0\n"}, {"C.csv", "time_s,c1\n0,0.5\n"}}},
    {"simulate --model arm --synergies $D/W.csv --coeffs $D/C.csv --out $D/t.csv",
     "C.csv:2:2 (c1): coefficient -0.5 is negative",
     {{"W.csv", "muscle,w1\nm1,1\nm2,1\nm3,0\nm4,0\nm5,0\nm6,0\n"}, {"C.csv", "time_s,c1\n0,-0.5\n"}}},
    {"simulate --model arm --synergies $D/W.csv --coeffs $D/C.csv --out $D/t.csv",
     "W.csv:1: header has no data column", {{"W.csv", "muscle\nm1\n"}, {"C.csv", "time_s,c1\n0,0.5\n"}}},
    // --- parameter JSON ---------------------------------------------------------
    {"simulate --model arm --params $D/p.json --activations $D/a.csv --out $D/t.csv",
     "p.json:2:3: JSON syntax error", {{"p.json", "{\"activation\":\n {,}\n"}, {"a.csv", "time_s,m3\n0,0\n"}}},
    {"simulate --model arm --params $D/p.json --activations $D/a.csv --out $D/t.csv",
     "p.json: top level: unknown key \"muscle\"", {{"p.json", "{\"muscle\": []}"}, {"a.csv", "time_s,m3\n0,0\n"}}},
    {"simulate --model arm --params $D/p.json --activations $D/a.csv --out $D/t.csv",
     "p.json: muscles[0]: muscle m3: f0 = -5 must be finite and > 0",
     {{"p.json", ONE_MUSCLE("-5", "elbow_flexion")}, {"a.csv", "time_s,m3\n0,0\n"}}},
    {"simulate --model arm --params $D/p.json --activations $D/a.csv --out $D/t.csv",
     "p.json: muscles[0].f0: must be a number",
     {{"p.json", ONE_MUSCLE("\"big\"", "elbow_flexion")}, {"a.csv", "time_s,m3\n0,0\n"}}},
    {"simulate --model arm --params $D/p.json --activations $D/a.csv --out $D/t.csv",
     "p.json: muscles[0].f0: must be finite",
     {{"p.json", ONE_MUSCLE("NaN", "elbow_flexion")}, {"a.csv", "time_s,m3\n0,0\n"}}},
    {"simulate --model arm --params $D/p.json --activations $D/a.csv --out $D/t.csv",
     "p.json: muscles[0].f0: must be finite",
     {{"p.json", ONE_MUSCLE("-Infinity", "elbow_flexion")}, {"a.csv", "time_s,m3\n0,0\n"}}},
    {"simulate --model arm --params $D/p.json --activations $D/a.csv --out $D/t.csv",
     "p.json: muscles[0].f0: must be finite",
     {{"p.json", ONE_MUSCLE("1e999", "elbow_flexion")}, {"a.csv", "time_s,m3\n0,0\n"}}},
    {"simulate --model arm --params $D/p.json --activations $D/a.csv --out $D/t.csv",
     "\"knee\" is not one of", {{"p.json", ONE_MUSCLE("500", "knee")}, {"a.csv", "time_s,m3\n0,0\n"}}},
    // A legal but absurd F0 (1e9 N): the simulation must stop, naming time and joint.
    {"simulate --model arm --params $D/p.json --activations $D/a.csv --out $D/t.csv",
     "msyn simulate: t = 0.0010 s: joint ",
     {{"p.json", ONE_MUSCLE("1e9", "elbow_flexion")}, {"a.csv", "time_s,m3\n0,1\n1,1\n"}}},
    // --- EMG for msyn extract ---------------------------------------------------
    {"extract --out $D/out", "--emg FILE.csv is required", {{0}}},
    {"extract --emg $D/e.csv", "--out DIR is required", {{"e.csv", emg_2k}}},
    {"extract --emg $D/e.csv --out $D/out --synergies 2 --vaf 0.9", "give --synergies N or --vaf X, not both",
     {{"e.csv", emg_2k}}},
    {"extract --emg $D/e.csv --out $D/out --vaf 1.5", "--vaf: 1.5 must lie in (0, 1]", {{"e.csv", emg_2k}}},
    {"extract --emg $D/e.csv --out $D/out --synergies 0", "--synergies: '0' is not an integer in",
     {{"e.csv", emg_2k}}},
    {"extract --emg $D/e.csv --out $D/out --rate -5", "--rate: -5 Hz must be > 0", {{"e.csv", emg_2k}}},
    {"extract --emg $D/e.csv --out $D/out --mvc 1,1 --no-normalise", "--mvc and --no-normalise exclude",
     {{"e.csv", emg_2k}}},
    {"extract --emg $D/e.csv --out $D/out", "e.csv:1:2: no EMG channel after time_s",
     {{"e.csv", "time_s\n0\n0.001\n"}}},
    {"extract --emg $D/e.csv --out $D/out", "sampled at 100 Hz; raw EMG needs >= 1000 Hz",
     {{"e.csv", emg_100}}},
    {"extract --emg $D/e.csv --out $D/out", "samples must be evenly spaced", {{"e.csv", emg_uneven}}},
    {"extract --emg $D/e.csv --out $D/out", "the zero-phase band-pass needs more than 27",
     {{"e.csv", emg_short}}},
    {"extract --emg $D/e.csv --out $D/out", "e.csv: the envelope overflows at sample",
     {{"e.csv", "time_s,a\n0,1e308\n0.0005,-1e308\n0.001,1e308\n0.0015,-1e308\n0.002,1e308\n"
                "0.0025,-1e308\n0.003,1e308\n0.0035,-1e308\n0.004,1e308\n0.0045,-1e308\n"
                "0.005,1e308\n0.0055,-1e308\n0.006,1e308\n0.0065,-1e308\n0.007,1e308\n"
                "0.0075,-1e308\n0.008,1e308\n0.0085,-1e308\n0.009,1e308\n0.0095,-1e308\n"
                "0.01,1e308\n0.0105,-1e308\n0.011,1e308\n0.0115,-1e308\n0.012,1e308\n"
                "0.0125,-1e308\n0.013,1e308\n0.0135,-1e308\n0.014,1e308\n0.0145,-1e308\n"}}},
    {"extract --emg $D/e.csv --out $D/out --envelope", "negative envelope value",
     {{"e.csv", "time_s,a,b\n0,0.1,0.2\n0.01,-0.1,0.2\n0.02,0.1,0.2\n"}}},
    {"extract --emg $D/e.csv --out $D/out --channels a,zz", "no channel or muscle named 'zz'",
     {{"e.csv", emg_2k}}},
    {"extract --emg $D/e.csv --out $D/out --keep a=,b", "--keep: empty name", {{"e.csv", emg_2k}}},
    {"extract --emg $D/e.csv --emg $D/f.csv --out $D/out", "f.csv:1: no channel or muscle named 'b'",
     {{"e.csv", emg_2k}, {"f.csv", "time_s,a\n0,1\n0.0005,2\n"}}},
    // --- BVH for msyn bvh / msyn replay -------------------------------------
    {"bvh --out $D/q.csv", "missing FILE.bvh", {{0}}},
    {"bvh $D/m.bvh", "missing --out FILE.csv", {{"m.bvh", BVH_HEAD}}},
    {"bvh $D/none.bvh --out $D/q.csv", "none.bvh: cannot open", {{0}}},
    {"bvh $D/m.bvh --out $D/q.csv", "m.bvh:1: expected 'HIERARCHY', found 'HIERARCH'",
     {{"m.bvh", "HIERARCH\n"}}},
    {"bvh $D/m.bvh --out $D/q.csv", "m.bvh:11: unexpected end of file, expected 'MOTION'",
     {{"m.bvh", BVH_HEAD}}},
    // Frames far beyond the data: refused without allocating for the claimed count.
    {"bvh $D/m.bvh --out $D/q.csv", "truncated motion: 1 of 99999999 frames",
     {{"m.bvh", BVH_HEAD "MOTION\nFrames: 99999999\nFrame Time: 0.01\n0 0 0 0 0 0\n"}}},
    {"bvh $D/m.bvh --out $D/q.csv", "frame 1, value 4: 'nan' is not a finite number",
     {{"m.bvh", BVH_HEAD "MOTION\nFrames: 2\nFrame Time: 0.01\n0 0 0 0 0 0\n0 0 0 nan 0 0\n"}}},
    {"bvh $D/m.bvh --out $D/q.csv", "frame 0 has 5 values, the hierarchy has 6 channels",
     {{"m.bvh", BVH_HEAD "MOTION\nFrames: 1\nFrame Time: 0.01\n0 0 0 0 0\n"}}},
    // A form feed inside a frame once made the value loop spin forever.
    {"bvh $D/m.bvh --out $D/q.csv", "frame 0 has 5 values, the hierarchy has 6 channels",
     {{"m.bvh", BVH_HEAD "MOTION\nFrames: 1\nFrame Time: 0.01\n0 0 0\f 0 0\n"}}},
    {"bvh $D/m.bvh --out $D/q.csv", "Frame Time must be positive",
     {{"m.bvh", BVH_HEAD "MOTION\nFrames: 1\nFrame Time: -0.01\n0 0 0 0 0 0\n"}}},
    {"bvh models/data/cmu/124_01.bvh --out $D/q.csv --rate 1e9", "rate 1e+09 Hz not in (0, 1e5]", {{0}}},
    {"bvh models/data/cmu/124_01.bvh --out $D/q.csv --from 100", "time window [100, ", {{0}}},
    {"replay models/data/cmu/124_01.bvh --out $D/out --mass -1", "0 < --mass < 500", {{0}}},
    {"replay models/data/cmu/124_01.bvh --out $D/out --frames 0", "--frames: '0' is not an integer", {{0}}},
    {"replay $D/m.bvh --out $D/out", "m.bvh: binary data (NUL byte)",
     {{"m.bvh", "HIERARCHY<NUL>\n"}}},
};

enum { N_CASES = sizeof cases / sizeof cases[0] };

static void emg_text(char *buf, size_t cap, double fs, int n, int uneven)
{
    size_t k = (size_t)snprintf(buf, cap, "time_s,a,b\n");
    for (int i = 0; i < n && k < cap; i++) {
        double t = i / fs + (uneven && i == n / 2 ? 0.4 / fs : 0.0);
        k += (size_t)snprintf(buf + k, cap - k, "%.6f,%.4f,%.4f\n", t, 0.1 * ((i * 7) % 5 - 2),
                              0.05 * ((i * 3) % 7 - 3));
    }
}

static int setup(void **s)
{
    (void)s;
    msyn = getenv("MSYN") ? getenv("MSYN") : "build/msyn";
    if (!mkdtemp(root))
        return -1;
    emg_text(emg_2k, sizeof emg_2k, 2000, 100, 0);
    emg_text(emg_100, sizeof emg_100, 100, 100, 0);
    emg_text(emg_uneven, sizeof emg_uneven, 2000, 100, 1);
    emg_text(emg_short, sizeof emg_short, 2000, 20, 0);
    return 0;
}

static int teardown(void **s)
{
    (void)s;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", root);
    return system(cmd) == 0 ? 0 : -1;
}

static int is_input(const bad_case *c, const char *name)
{
    if (!strcmp(name, "err.txt"))
        return 1;
    for (int f = 0; f < 3 && c->in[f].name; f++)
        if (!strcmp(name, c->in[f].name))
            return 1;
    return 0;
}

// Every entry of dir that is not an input: an output or a temporary left behind.
static int stray_files(const bad_case *c, const char *dir, char *what, size_t n)
{
    DIR *d = opendir(dir);
    int k = 0;
    what[0] = '\0';
    for (struct dirent *e; d && (e = readdir(d));) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..") || is_input(c, e->d_name))
            continue;
        k++;
        snprintf(what + strlen(what), n - strlen(what), " %s", e->d_name);
    }
    if (d)
        closedir(d);
    return k;
}

// Run case i; 0 if it behaved, else 1 with the details printed.
static int one_case(int i)
{
    const bad_case *c = &cases[i];
    char dir[128], path[256], cmd[4096];
    snprintf(dir, sizeof dir, "%s/%02d", root, i);
    if (mkdir(dir, 0700))
        return print_error("case %d: cannot create %s\n", i, dir), 1;
    for (int f = 0; f < 3 && c->in[f].name; f++) {
        snprintf(path, sizeof path, "%s/%s", dir, c->in[f].name);
        FILE *fp = fopen(path, "wb");
        if (!fp)
            return print_error("case %d: cannot write %s\n", i, path), 1;
        for (const char *t = c->in[f].text; *t; t++)
            if (!strncmp(t, "<NUL>", 5))
                fputc('\0', fp), t += 4;
            else
                fputc(*t, fp);
        fclose(fp);
    }
    snprintf(cmd, sizeof cmd, "D=%s; %s %s 2> %s/err.txt > /dev/null", dir, msyn, c->args, dir);
    int st = system(cmd);
    int status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    char msg[4096] = "";
    snprintf(path, sizeof path, "%s/err.txt", dir);
    FILE *fp = fopen(path, "r");
    if (fp) {
        msg[fread(msg, 1, sizeof msg - 1, fp)] = '\0';
        fclose(fp);
    }
    char stray[512];
    int n_stray = stray_files(c, dir, stray, sizeof stray);
    if (status == 2 && strstr(msg, c->frag) && !n_stray)
        return 0;
    print_error("case %d: msyn %s\n  exit %d (want 2)\n  want \"%s\"\n  stderr: %s  written:%s\n", i,
                c->args, status, c->frag, msg, n_stray ? stray : " nothing");
    return 1;
}

static void table_has_enough_cases(void **s)
{
    (void)s;
    assert_true(N_CASES >= 30);
}

static void every_case(void **s)
{
    (void)s;
    int failed = 0;
    for (int i = 0; i < N_CASES; i++)
        failed += one_case(i);
    if (failed)
        print_error("%d of %d bad-input cases failed\n", failed, N_CASES);
    assert_int_equal(failed, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(table_has_enough_cases),
        cmocka_unit_test(every_case),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
