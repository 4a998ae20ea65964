#!/bin/sh
# Rebuild the fuzzers' seed corpora (tests/fuzz/corpus/NAME/) from the real files
# in models/data/ and tests/fixtures/, cut small so each run explores fast.
# The parameter-file seed is written by the library itself (needs build/libmsyn.a).
set -eu
cd "$(dirname "$0")/../.."
C=tests/fuzz/corpus
rm -rf "$C"
mkdir -p "$C/csv" "$C/emg" "$C/synergy" "$C/bvh" "$C/params"
D=models/data
M=$D/musclesyneRgies

# csv: trajectory, W (label column), C, filter coefficients; with and without CRs
head -n 12 $D/cmu/124_01_flexion.csv > $C/csv/trajectory.csv
head -n 7 $M/ID0001_TW_01_M.csv > $C/csv/w_labels.csv
head -n 10 $M/ID0001_TW_01_P.csv | sed '1s/^time/time_s/' > $C/csv/c_time.csv
head -n 10 tests/fixtures/emg_scipy_coef.csv > $C/csv/coef.csv
head -n 6 $D/cmu/124_01_flexion.csv | sed 's/$/\r/' > $C/csv/crlf.csv

# emg: raw EMG at 2 kHz (pyomeca), scipy fixture at 1 kHz; 40 samples, few channels
head -n 41 $D/pyomeca/markers_analogs_emg.csv | cut -d, -f1-4 > $C/emg/pyomeca.csv
head -n 41 tests/fixtures/emg_scipy_fs1000.csv | cut -d, -f1-2 > $C/emg/scipy1000.csv
head -n 8 $D/pyomeca/markers_analogs_emg.csv | cut -d, -f1,5,6 > $C/emg/short.csv

# synergy: W.csv, then a NUL byte and C.csv (time_s, Syn1..)
head -n 7 $M/ID0001_TW_01_M.csv > $C/synergy/w_only.csv
{ head -n 7 $M/ID0002_TW_01_M.csv; printf '\0'; head -n 12 $M/ID0002_TW_01_P.csv | sed '1s/^time/time_s/'; } \
  > $C/synergy/w_and_c.bin
{ head -n 4 $M/ID0003_TW_01_M.csv | cut -d, -f1-3; printf '\0'; head -n 5 $M/ID0003_TW_01_P.csv | cut -d, -f1-3 | sed '1s/^time/time_s/'; } \
  > $C/synergy/w2_and_c2.bin

# bvh: the CMU hierarchy with its first 2 frames, and a one-joint file
B=$D/cmu/124_01.bvh
h=$(grep -n '^MOTION' $B | cut -d: -f1)
{ head -n "$h" $B; echo "Frames: 2"; sed -n "$((h + 2))p" $B; sed -n "$((h + 3)),$((h + 4))p" $B; } > $C/bvh/cmu_124_01_2frames.bvh
printf 'HIERARCHY\nROOT hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n\tJOINT arm\n\t{\n\t\tOFFSET 0 1 0\n\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 1 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 2\nFrame Time: 0.01\n0 0 0 0 0 0 10 20 30\n1 2 3 4 5 6 7 8 9\n' \
  > $C/bvh/small.bvh

# params: the six default arm muscles, as the library writes them, and one muscle
cat > /tmp/msyn_seed_$$.c <<'C'
#include "arm_muscles.h"
#include "param_file.h"
#include <stdio.h>
int main(int argc, char **argv)
{
    static msyn_param_set ps, one;
    char err[256];
    (void)argc;
    msyn_arm_param_defaults(&ps);
    msyn_param_set_add(&one, &ps.muscles[2], ps.joints[2]);
    one.activation = ps.activation;
    one.muscles[0].moment_arm_slope = 0.01;
    if (msyn_param_set_write(argv[1], &ps, err, sizeof err) || msyn_param_set_write(argv[2], &one, err, sizeof err))
        return puts(err), 1;
    return 0;
}
C
cc -std=c11 -D_DEFAULT_SOURCE -Icore -Iplugin -Imodels $(pkg-config --cflags ode json-c) -o /tmp/msyn_seed_$$ /tmp/msyn_seed_$$.c \
  build/libmsyn.a $(pkg-config --libs ode nlopt json-c lapacke openblas) -lm
/tmp/msyn_seed_$$ $C/params/arm_defaults.json $C/params/one_muscle.json
rm -f /tmp/msyn_seed_$$ /tmp/msyn_seed_$$.c
ls -l $C/*
