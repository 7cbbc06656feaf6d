#!/usr/bin/env bash
# Installs what is missing, builds the kinema binary only (Release; tests and
# benchmarks are scripts/test.sh's) and opens the editor on the default scene;
# with no display it renders the default scene headless instead.
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
kinema_install "${KINEMA_PACKAGES[@]}"
cd "$KINEMA_ROOT"
kinema_build build --target kinema
scene=assets/default/figure.json
if [ -n "${DISPLAY:-}" ] && [ -x build/cli/kinema ] && build/cli/kinema edit --help >/dev/null 2>&1; then
  exec build/cli/kinema edit "$scene"
fi
build/cli/kinema info "$scene"
build/cli/kinema pose "$scene" --time 1.0 --out build/default-scene.obj
if build/cli/kinema render --help >/dev/null 2>&1; then
  build/cli/kinema render "$scene" --time 1.0 --size 1280x800 --out build/default-scene.png
  echo "No display: rendered the default scene headless to build/default-scene.png (mesh: build/default-scene.obj)"
else
  echo "Posed the default scene at t = 1 s into build/default-scene.obj"
fi
