#!/bin/sh
# glTF export and the 3-D viewer end to end, with Node and headless Chromium:
# the demo's, a throw's, the scene's and the game example's .glb pass the Khronos
# glTF validator (0 errors, 0 warnings), the throw's is at most 2 MB, and the throw's view.html
# loads in Chromium without console errors, draws, plays, and leaves
# view_0.png .. view_2.png in its run folder ($VIEW_OUT/throw).
# Needs MSYN (the CLI; the game example is installed/game beside it), NODE_DIR
# (npm ci of tests/browser/package*.json), VIEW_OUT.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
export NODE_PATH="$NODE_DIR/node_modules"
out=$VIEW_OUT
rm -rf "$out" && mkdir -p "$out"
"$MSYN" demo --out "$out/demo" > /dev/null
"$MSYN" throw --out "$out/throw" > /dev/null
"$MSYN" scene --out "$out/scene" > /dev/null
"$(dirname "$MSYN")/installed/game" "$out/game" > /dev/null
for run in demo throw scene; do
  "$MSYN" export "$out/$run" --glb "$out/$run.glb" > /dev/null
done
node "$here/validate.js" "$out/demo.glb" "$out/throw.glb" "$out/scene.glb" "$out/game/game.glb"
size=$(wc -c < "$out/throw.glb")
echo "view: throw.glb $size bytes"
[ "$size" -le 2097152 ] || { echo "view: throw.glb is over 2 MB"; exit 1; }
"$MSYN" view "$out/throw" --out "$out/throw/view.html" > /dev/null
# three instants of the recorded throw (run time from its first sample, s):
# the wind-up, the release (1.15 s), the ball in flight
node "$here/view_test.js" "$out/throw/view.html" "$out/throw" 0.55,1.1,1.5
