#!/bin/sh
# Run every test program given; print one closing line "tests: N passed, M failed".
# A program counts its cmocka tests; the embed example and other plain programs
# count as one test each (exit status 0 = passed).
# Third-party leaks LeakSanitizer should not report (sanitizer builds), for every test
# and the msyn processes the tests start.
here=$(cd "$(dirname "$0")" && pwd)
export LSAN_OPTIONS="suppressions=$here/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
passed=0 failed=0 bad=""
for t in "$@"; do
  log=$(mktemp)
  if "$t" >"$log" 2>&1; then ok=1; else ok=0; fi
  # cmocka: "[  PASSED  ] N test(s)." and "[  FAILED  ] N test(s), listed below:"
  p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -n 1)
  f=$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test(s), listed.*/\1/p' "$log" | tail -n 1)
  if [ -z "$p" ] && [ -z "$f" ]; then
    if [ $ok = 1 ]; then p=1; f=0; else p=0; f=1; fi
  fi
  p=${p:-0}; f=${f:-0}
  if [ $ok = 0 ] && [ "$f" = 0 ]; then f=1; fi   # crashed or exited non-zero
  passed=$((passed + p)); failed=$((failed + f))
  if [ "$f" != 0 ]; then
    bad="$bad $t"; echo "---- $t failed:"; cat "$log"
  else
    echo "ok   $t ($p)"
  fi
  rm -f "$log"
done
echo "tests: $passed passed, $failed failed"
[ "$failed" = 0 ]
