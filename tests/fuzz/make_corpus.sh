#!/bin/sh
# Rebuild the fuzzers' seed corpora (tests/fuzz/corpus/NAME/) from the real files
# in models/data/ and tests/fixtures/, cut small so each run explores fast.
# The parameter-file seed is written by the library itself (needs build/libmsyn.a).
set -eu
cd "$(dirname "$0")/../.."
C=tests/fuzz/corpus
rm -rf "$C"
mkdir -p "$C/csv" "$C/emg" "$C/synergy" "$C/bvh" "$C/params" "$C/c3d"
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

# c3d: the pyomeca file cut to its first 2 frames (Intel, float storage), and
# small synthetic files: MIPS integer storage, DEC float storage with events
python3 - "$D/pyomeca/markers_analogs.c3d" "$C/c3d" <<'PY'
import struct, sys
d = bytearray(open(sys.argv[1], 'rb').read())
start = struct.unpack_from('<H', d, 16)[0]
frame = 4 * (4 * 51 + 38 * 20)
cut = d[:(start - 1) * 512 + 2 * frame]
struct.pack_into('<H', cut, 8, 2)                   # last frame
i = cut.find(b'ACTUAL_END_FIELD')                   # TRIAL:ACTUAL_END_FIELD = 2
struct.pack_into('<hh', cut, i + 16 + 2 + 3, 2, 0)
open(sys.argv[2] + '/pyomeca_2frames.c3d', 'wb').write(cut)

def synth(path, proc, storage_float):
    end = '>' if proc == 3 else '<'
    def f32(v):
        if proc == 2:
            b = struct.pack('<f', v * 4)
            return bytes((b[2], b[3], b[0], b[1]))
        return struct.pack(end + 'f', v)
    def rec(gid, name, body):
        return struct.pack('bb', len(name), gid) + name + struct.pack(end + 'h', 2 + len(body)) + body
    def par(gid, name, t, dims, data):
        return rec(gid, name, struct.pack('bB', t, len(dims)) + bytes(dims) + data + b'\0')
    scale = -0.1 if storage_float else 0.1
    h = bytearray(512)
    h[0], h[1] = 2, 0x50
    struct.pack_into(end + 'HHHH', h, 2, 2, 2, 1, 3)
    h[12:16] = f32(scale)
    struct.pack_into(end + 'HH', h, 16, 4, 1)
    h[20:24] = f32(25.0)
    struct.pack_into(end + 'HH', h, 298, 12345, 1)
    h[304:308] = f32(0.04)
    h[396:400] = b'HS  '
    p = bytearray(b'\x01\x50\x02' + bytes((83 + proc,)))
    p += rec(-1, b'POINT', b'\0') + par(1, b'USED', 2, [], struct.pack(end + 'h', 2))
    p += par(1, b'SCALE', 4, [], f32(scale)) + par(1, b'RATE', 4, [], f32(25.0))
    p += par(1, b'LABELS', -1, [4, 1], b'RS  ') + par(1, b'LABELS2', -1, [4, 1], b'US  ')
    p += rec(-2, b'ANALOG', b'\0') + par(2, b'USED', 2, [], struct.pack(end + 'h', 2))
    p += par(2, b'SCALE', 4, [2], f32(0.5) + f32(2.0)) + par(2, b'OFFSET', 2, [2], struct.pack(end + 'hh', 1, -1))
    p += par(2, b'GEN_SCALE', 4, [], f32(1.5)) + par(2, b'LABELS', -1, [3, 2], b'EMGACC')
    p += rec(-3, b'EVENT', b'\0') + par(3, b'USED', 2, [], struct.pack(end + 'h', 1))
    p += par(3, b'TIMES', 4, [2, 1], f32(0.0) + f32(0.08))
    p += bytes(2 * 512 - len(p))
    data = bytearray()
    for f in range(3):
        for k in range(2):
            res = -1 if (f, k) == (1, 1) else 5
            xyz = [10.0 * f + k, 2.0, -3.5]
            if storage_float:
                data += b''.join(f32(v) for v in xyz) + f32(res)
            else:
                data += struct.pack(end + 'hhhh', *[int(round(v / 0.1)) for v in xyz], res)
        for a in range(2):
            data += f32(f - a) if storage_float else struct.pack(end + 'h', f - a)
    open(path, 'wb').write(bytes(h) + bytes(p) + bytes(data))

synth(sys.argv[2] + '/mips_int.c3d', 3, False)
synth(sys.argv[2] + '/dec_float.c3d', 2, True)
synth(sys.argv[2] + '/intel_int.c3d', 1, False)
PY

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
