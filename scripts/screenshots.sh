#!/usr/bin/env bash
# Screenshots of the editor for docs/editor.md: posing a rig, the timeline
# with keys, morph targets with their panel, IK with a target. Each is one
# scripted `kinema edit` run at a fixed 1280x800 whose last frame is read
# back from the swapchain (--screenshot).
# Runs on an Xvfb of its own when DISPLAY is unset.
#
# usage: scripts/screenshots.sh [BUILD_DIR]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
kinema="$build/cli/kinema"
[ -x "$kinema" ] || { echo "screenshots.sh: $kinema is not built" >&2; exit 1; }
assets=../shared/assets
out=docs/images
mkdir -p "$out"
work=$(mktemp -d)
xvfb_pid=""
cleanup() {
  [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
if [ -z "${DISPLAY:-}" ]; then
  n=$((100 + $$ % 100))
  Xvfb ":$n" -screen 0 1400x900x24 -nolisten tcp >/dev/null 2>&1 &
  xvfb_pid=$!
  export DISPLAY=":$n"
  for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X$n" ] && break; sleep 0.1; done
fi

shoot() {  # name rig script-text
  printf '%s\nwait-frames 3\nquit\n' "$3" > "$work/$1.txt"
  "$kinema" edit "$2" --size 1280x800 --script "$work/$1.txt" --screenshot "$out/$1.png"
  echo "wrote $out/$1.png"
}

figure=assets/default/figure.json
[ -f "$figure" ] || figure=$assets/course/robot-arm.json

shoot editor-pose "$figure" "select 3
set-angles 3 0 35 20
set-angles 5 10 -30 0
display weights on

frame-all"

shoot editor-timeline "$assets/course/robot-arm.json" "select 5
scrub 2.2
display wireframe on"

shoot editor-morphs assets/morph/blob.gltf "scrub 1.2
set-morph blob nose 0.9
key-morph blob nose
select 1"

shoot editor-ik "$assets/course/ikea-lamp.json" "select 4
add-target 4
drag-target 0 -0.6 1.3 0.22 12
wait-frames 2
add-target 2
pin-target 1 on
select 3"
