#!/usr/bin/env bash
# scripts/soak.sh MINUTES [RIG...]: drives the real editor with random input for
# MINUTES and fails on a crash, a hang, a Vulkan validation message, memory
# growth or an undo that does not give back the opened document (scripts/soak.py
# says how; docs/soak.md has the figures). With no RIG it opens the shared rigs
# and the default scene one after another. A RIG is a path or one of the names
# robot-arm, ikea-lamp, Fox, RiggedFigure, RiggedSimple, SimpleSkin, default.
#
# Needs a built kinema (KINEMA_BUILD, default build/), python3 and xdotool; uses
# DISPLAY, or starts an Xvfb of its own. Environment: SOAK_SEED (replay),
# SOAK_OUT (scratch folder, default $KINEMA_BUILD/soak), SOAK_SIZE (1024x700),
# SOAK_WARMUP (seconds before memory is checked, default min(60, run/3)),
# KINEMA_SHARED_ASSETS (default ../shared/assets beside the repository).
set -euo pipefail
KINEMA_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ $# -ge 1 ] || { echo "usage: scripts/soak.sh MINUTES [RIG...]" >&2; exit 2; }
minutes="$1"; shift
[[ "$minutes" =~ ^[0-9]+([.][0-9]+)?$ ]] && [ "$minutes" != 0 ] ||
  { echo "soak: MINUTES must be a positive number, not '$minutes'" >&2; exit 2; }

build="${KINEMA_BUILD:-$KINEMA_ROOT/build}"
export KINEMA_BIN="$build/cli/kinema"
[ -x "$KINEMA_BIN" ] || { echo "soak: no kinema at $KINEMA_BIN (build it first, or set KINEMA_BUILD)" >&2; exit 2; }
for tool in python3 xdotool; do
  command -v "$tool" >/dev/null || { echo "soak: $tool is missing (scripts/setup.sh installs it)" >&2; exit 2; }
done
# Zero validation messages means nothing unless the layer is there to report them.
export KINEMA_VALIDATION=1
if ! ls /usr/share/vulkan/explicit_layer.d/*khronos_validation*.json >/dev/null 2>&1; then
  echo "soak: the Vulkan validation layer is not installed (vulkan-validationlayers)" >&2
  exit 2
fi

assets="${KINEMA_SHARED_ASSETS:-$KINEMA_ROOT/../shared/assets}"
rig_path() {
  case "$1" in
    robot-arm | ikea-lamp) echo "$assets/course/$1.json" ;;
    Fox) echo "$assets/gltf/Fox/Fox.glb" ;;
    RiggedFigure | RiggedSimple | SimpleSkin) echo "$assets/gltf/$1/$1.gltf" ;;
    default) echo "$KINEMA_ROOT/assets/default/figure.json" ;;
    *) echo "$1" ;;
  esac
}
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(default robot-arm ikea-lamp Fox RiggedFigure RiggedSimple SimpleSkin)
rigs=()
for name in "${names[@]}"; do
  path="$(rig_path "$name")"
  if [ -f "$path" ]; then
    rigs+=("$path")
  elif [ $# -eq 0 ] && [ "${CI:-}" != true ]; then
    echo "soak: skipping $name: $path is missing (../shared/assets)" >&2
  else
    echo "soak: no rig at $path" >&2
    exit 2
  fi
done

if [ -z "${DISPLAY:-}" ]; then
  for n in $(seq 140 199); do
    [ -e "/tmp/.X$n-lock" ] || [ -e "/tmp/.X11-unix/X$n" ] && continue
    Xvfb ":$n" -screen 0 1600x1000x24 -nolisten tcp >/dev/null 2>&1 &
    xvfb=$!
    trap 'kill "$xvfb" 2>/dev/null || true' EXIT
    export DISPLAY=":$n"
    for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X$n" ] && break; sleep 0.1; done
    break
  done
  [ -n "${DISPLAY:-}" ] || { echo "soak: no free X display for Xvfb" >&2; exit 2; }
fi

export SOAK_OUT="${SOAK_OUT:-$build/soak}"
python3 "$KINEMA_ROOT/scripts/soak.py" "$minutes" "${rigs[@]}"
