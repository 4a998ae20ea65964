#!/bin/sh
# The installed CLI finds its bundled data from any directory: `msyn demo` of a
# staged install (STAGE_BIN), run from an empty temporary folder, reports the
# same figures as the build's msyn (MSYN) run in the source tree (timings and
# file names aside).
set -eu
here=$(pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$MSYN" demo --out "$tmp/src" >/dev/null
(cd "$tmp" && mkdir elsewhere && cd elsewhere && "$STAGE_BIN/msyn" demo --out inst >/dev/null)
strip() { grep -v -e '"seconds"' -e '"total_seconds"' -e '"file"' "$1"; }
strip "$tmp/src/report.json" > "$tmp/a"
strip "$tmp/elsewhere/inst/report.json" > "$tmp/b"
if ! cmp -s "$tmp/a" "$tmp/b"; then
  echo "cli_elsewhere: the installed demo's report differs:"; diff "$tmp/a" "$tmp/b" | head -20
  exit 1
fi
[ "$(wc -l < "$tmp/a")" -gt 100 ] || { echo "cli_elsewhere: report too short"; exit 1; }
echo "cli_elsewhere: installed msyn demo from $tmp/elsewhere: report figures equal the source tree's"
cd "$here"
