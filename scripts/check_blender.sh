#!/usr/bin/env bash
# A second, independent client of Kinema's glTF export: Blender's own glTF
# importer. Exports the shared rigs and a scripted editor document with
# `kinema export`, imports each file into Blender (Debian's `blender`, 3.4),
# evaluates the deformed meshes at times between the samples of every clip,
# and compares them with `kinema pose` as point sets. Prints a table and exits
# 1 when a deviation exceeds the bound in scripts/blender/report.py. The
# morph-target sample (assets/morph/blob.gltf) checks that Blender plays the
# exported shape keys and their weights channel as Kinema does. Figures:
# docs/blender.md. Blender is heavy, so this is not part of CI.
#
# usage: scripts/check_blender.sh [OUT_DIR]   (a new or empty folder; default
#        build/blender-check, replaced on each run)
# Needs ../shared/assets, and a display for the editor: Xvfb, started here.
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
assets="$root/../shared/assets"
out="$(realpath -m "${1:-$root/build/blender-check}")"
times_per_clip=7

# The default folder is this script's own and starts afresh; a folder given
# on the command line must be new or empty, so nothing else is deleted.
if [ $# -eq 0 ]; then
  rm -rf "$out"
elif [ -e "$out" ] && [ -n "$(ls -A "$out")" ]; then
  echo "check_blender: $out is not empty" >&2
  exit 2
fi

sudo_if_needed() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

# Debian's python3 and numpy, not whatever python3 comes first on the PATH:
# the helpers use only what Debian ships, and Blender's numpy is Debian's too.
if ! command -v blender >/dev/null || ! command -v Xvfb >/dev/null || ! /usr/bin/python3 -c 'import numpy' 2>/dev/null; then
  sudo_if_needed apt-get update
  sudo_if_needed env DEBIAN_FRONTEND=noninteractive apt-get install -y blender python3-numpy xvfb
fi
python=/usr/bin/python3

for asset in course/robot-arm.json course/ikea-lamp.json gltf/Fox/Fox.glb gltf/RiggedFigure/RiggedFigure.gltf \
             gltf/RiggedSimple/RiggedSimple.gltf gltf/SimpleSkin/SimpleSkin.gltf; do
  [ -f "$assets/$asset" ] || { echo "check_blender: missing $assets/$asset" >&2; exit 1; }
done

[ -f "$root/build/CMakeCache.txt" ] || cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$root/build" --target kinema
kinema="$root/build/cli/kinema"
mkdir -p "$out"

# The scripted document: an editor session under a virtual display of its own.
display=""
for n in $(seq 54 99); do
  if [ ! -e "/tmp/.X$n-lock" ] && [ ! -e "/tmp/.X11-unix/X$n" ]; then display=":$n"; break; fi
done
[ -n "$display" ] || { echo "check_blender: no free X display in :54-:99" >&2; exit 1; }
Xvfb "$display" -screen 0 1600x1000x24 -nolisten tcp >/dev/null 2>&1 &
xvfb_pid=$!
trap 'kill "$xvfb_pid" 2>/dev/null || true' EXIT
for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X${display#:}" ] && break; sleep 0.1; done
(cd "$out" && DISPLAY="$display" timeout 300 "$kinema" edit "$assets/course/robot-arm.json" --script "$root/scripts/blender/document.txt")
kill "$xvfb_pid" 2>/dev/null || true
[ -f "$out/doc.kinema" ] || { echo "check_blender: the editor script saved no doc.kinema" >&2; exit 1; }

# A rig bound by Kinema (kinema bind, bone heat): the robot arm's mesh on its
# own skeleton, so that its clip plays on the new weights.
"$kinema" bind "$assets/course/robot-arm.ply" --skeleton "$assets/course/robot-arm.json" --out "$out/bound-arm.json"

# Export everything, then plan the times and Kinema's poses.
declare -a sources=(
  "robot-arm=$assets/course/robot-arm.json"
  "ikea-lamp=$assets/course/ikea-lamp.json"
  "Fox=$assets/gltf/Fox/Fox.glb"
  "RiggedFigure=$assets/gltf/RiggedFigure/RiggedFigure.gltf"
  "RiggedSimple=$assets/gltf/RiggedSimple/RiggedSimple.gltf"
  "SimpleSkin=$assets/gltf/SimpleSkin/SimpleSkin.gltf"
  "blob=$root/assets/morph/blob.gltf"
  "document=$out/doc.kinema"
  "bound-arm=$out/bound-arm.json"
)
declare -a planned=()
for entry in "${sources[@]}"; do
  name="${entry%%=*}" source="${entry#*=}"
  "$kinema" export "$source" --out "$out/$name.glb"
  planned+=("$name=$source:$out/$name.glb")
done
mkdir -p "$out/poses"
"$python" "$root/scripts/blender/plan.py" "$kinema" "$out/poses" "$times_per_clip" "${planned[@]}"

# Blender: import, evaluate, compare.
blender -b --factory-startup --python-exit-code 1 --python "$root/scripts/blender/evaluate.py" -- \
  "$out/poses/plan.json" "$out/results.json" >"$out/blender.log" 2>&1 ||
  { tail -n 30 "$out/blender.log" >&2; echo "check_blender: Blender failed (log: $out/blender.log)" >&2; exit 1; }
"$python" "$root/scripts/blender/report.py" "$out/results.json"
