#!/bin/sh
# The game example stepped with dWorldQuickStep at ODE's default 20 iterations
# (GAME: the installed build of demos/game/game.c): every character's throws
# come down, a ball hits a box and no joint passes its stop by more than 1
# degree (the game's own exit status checks these). The plain run of the game
# (dWorldStep) is a test of its own.
set -eu
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$GAME" --quickstep "$tmp/game" | tail -n 1
