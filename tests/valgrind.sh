#!/bin/sh
# valgrind --leak-check=full on the demo's pipeline (one pass) and msyn simulate (a small input):
# any definite or possible leak outside the third-party caches listed in
# tests/valgrind.supp, or any invalid read/write/free or use of an uninitialised
# value, fails (exit 1). MSYN names the binary (default build/msyn).
set -u
msyn=${MSYN:-build/msyn}
here=$(cd "$(dirname "$0")" && pwd)
dir=$(mktemp -d /tmp/msyn_valgrind_XXXXXX)
trap 'rm -rf "$dir"' EXIT INT TERM
vg() {
  name=$1; shift
  st=0
  valgrind --leak-check=full --show-leak-kinds=definite,indirect,possible \
    --errors-for-leak-kinds=definite,indirect,possible --error-exitcode=99 \
    --suppressions="$here/valgrind.supp" --log-file="$dir/$name.vg" "$@" \
    > "$dir/$name.out" 2>&1 || st=$?
  errors=$(sed -n 's/.*ERROR SUMMARY: \([0-9]*\) errors.*/\1/p' "$dir/$name.vg" | tail -n 1)
  lost=$(sed -n 's/.*definitely lost: \([0-9,]*\) bytes.*/\1/p' "$dir/$name.vg" | tail -n 1)
  echo "valgrind $name: exit $st, ${errors:-?} errors, definitely lost ${lost:-0} bytes (after suppressions)"
  if [ "$st" != 0 ] || [ "${errors:-1}" != 0 ]; then
    cat "$dir/$name.vg"; cat "$dir/$name.out"; fail=1
  fi
}
fail=0
printf 'time_s,m1,m2,m3,m4,m5,m6\n0,0,0,0.3,0,0,0\n0.25,0,0,0,0.4,0,0\n0.5,0.1,0.1,0.1,0.1,0.1,0.1\n' > "$dir/a.csv"
# the demo's pipeline on the bundled twin, one calibration + adaptation pass
# (the demo keeps two: the same code, twice over)
tw=models/data/twin
vg demo "$msyn" pipeline --target $tw/target.csv --emg $tw/emg.csv --kinematics $tw/kinematics.csv \
  --passes 1 --out "$dir/demo"
vg simulate "$msyn" simulate --model arm --excitations "$dir/a.csv" --out "$dir/traj.csv"
[ -s "$dir/traj.csv" ] && [ -s "$dir/demo/angles_adapted.png" ] || { echo "valgrind: outputs missing"; fail=1; }
[ $fail = 0 ] && echo "valgrind: 2 passed, 0 failed" || echo "valgrind: failed"
exit $fail
