# Sourced by run.sh and test.sh: installs the Debian 12 packages Kinema needs
# (only those missing) and configures + builds a CMake build folder.
set -euo pipefail

KINEMA_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
KINEMA_PACKAGES=(build-essential cmake pkg-config libvulkan-dev mesa-vulkan-drivers glslang-tools
  libglfw3-dev libimgui-dev libeigen3-dev libglm-dev libtinygltf-dev nlohmann-json3-dev libstb-dev
  libdraco-dev libmeshoptimizer-dev libassimp-dev libgtest-dev libbenchmark-dev xvfb xauth
  libavcodec-dev libavformat-dev libswscale-dev libavutil-dev
  python3-dev python3-numpy pybind11-dev)
# liborocos-kdl-dev: Orocos KDL, the peer IK solvers in bench/ik_kdl_bench.cpp (optional to CMake);
# clang and libclang-rt-14-dev: the libFuzzer targets (scripts/fuzz.sh); python3: the editor soak (scripts/soak.py);
# python3-pytest: the Python module's tests (python/tests)
KINEMA_TEST_PACKAGES=(vulkan-validationlayers xdotool imagemagick nodejs liborocos-kdl-dev clang libclang-rt-14-dev python3
  python3-pytest)
# The Khronos glTF-Validator, from the npm registry, for the export tests;
# gltf-transform, for the Draco and meshopt files of the compressed-glTF tests.
KINEMA_GLTF_VALIDATOR_VERSION=2.0.0-dev.3.10
KINEMA_GLTF_TRANSFORM_VERSION=4.5.1

kinema_install() {
  local missing=()
  for package in "$@"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "kinema: installing ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >&2
}

# kinema_install_npm_tool NAME PACKAGE VERSION: installs an npm package into
# .tools/NAME, unless that version is there (npm comes with nodesource's
# nodejs; Debian packages it apart).
kinema_install_npm_tool() {
  local dir="$KINEMA_ROOT/.tools/$1" package="$2" version="$3"
  if [ -f "$dir/node_modules/$package/package.json" ] &&
    grep -q "\"version\": \"$version\"" "$dir/node_modules/$package/package.json"; then
    return 0
  fi
  command -v npm >/dev/null || kinema_install npm
  echo "kinema: installing $package $version into $dir" >&2
  mkdir -p "$dir"
  npm install --silent --no-audit --no-fund --prefix "$dir" "$package@$version" >&2
}

kinema_install_gltf_tools() {
  kinema_install_npm_tool gltf-validator gltf-validator "$KINEMA_GLTF_VALIDATOR_VERSION"
  kinema_install_npm_tool gltf-transform @gltf-transform/cli "$KINEMA_GLTF_TRANSFORM_VERSION"
}

# kinema_build DIR [--target T]... [cmake options...]: configure (Release unless
# told) and build the named targets, or everything when none is named.
kinema_build() {
  local dir="$1"; shift
  local targets=()
  while [ "${1:-}" = --target ]; do targets+=(--target "$2"); shift 2; done
  cmake -S "$KINEMA_ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
  cmake --build "$dir" -j"$(nproc)" "${targets[@]}"
}

# Starts Xvfb on a free display when there is no display; stops it at exit.
kinema_virtual_display() {
  [ -n "${DISPLAY:-}" ] && return 0
  local display
  for display in 99 98 97 96 95; do
    [ -e "/tmp/.X${display}-lock" ] && continue
    Xvfb ":$display" -screen 0 1600x1000x24 -nolisten tcp >/dev/null 2>&1 &
    KINEMA_XVFB_PID=$!
    trap 'kill "$KINEMA_XVFB_PID" 2>/dev/null || true' EXIT
    export DISPLAY=":$display"
    for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X${display}" ] && return 0; sleep 0.1; done
    echo "kinema: Xvfb did not start on :$display" >&2
    return 1
  done
  echo "kinema: no free X display for Xvfb" >&2
  return 1
}
