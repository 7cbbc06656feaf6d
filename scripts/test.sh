#!/usr/bin/env bash
# Installs what is missing, builds Kinema (Release) and runs every test; then
# fuzzes each reader for a few seconds; then builds the tests with
# AddressSanitizer + UndefinedBehaviorSanitizer and runs them again; then
# drives that editor with random input for a minute. Editor
# tests get a real window on Xvfb; Vulkan tests run on lavapipe with the
# validation layer on.
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
kinema_install "${KINEMA_PACKAGES[@]}" "${KINEMA_TEST_PACKAGES[@]}"
kinema_install_gltf_tools
kinema_virtual_display
export KINEMA_VALIDATION=1
cd "$KINEMA_ROOT"

kinema_build build
echo "== tests (Release)"
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 300

# A few seconds of every fuzz target (docs/fuzzing.md); the kept findings are
# replayed by ctest above, in both builds.
if [ "${KINEMA_SKIP_FUZZ:-0}" != 1 ]; then
  echo "== fuzz (5 s per target)"
  "$KINEMA_ROOT/scripts/fuzz.sh" 5
fi

if [ "${KINEMA_SKIP_SANITIZERS:-0}" != 1 ]; then
  kinema_build build-sanitize -DKINEMA_SANITIZE=ON -DKINEMA_BUILD_BENCH=OFF
  echo "== tests (ASan + UBSan)"
  # Mesa's lavapipe keeps allocations alive until process exit, which LeakSanitizer
  # reports as leaks in the driver; every other ASan and UBSan check stays on.
  ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)" --timeout 600
fi

# A minute of random input on the real editor, the default scene and the Fox
# taking turns (docs/soak.md; the 30-minute runs are done by hand). It drives
# the sanitizer build when there is one: a read of freed document state that
# the Release editor survives by luck aborts it there. ASan's quarantine (256 MB
# of freed blocks by default) fills at the pace of the random events, which the
# soak's flat-memory check took for growth (+17 to +20 % on some seeds, +1.4 to
# +3.5 % with 16 MB); 16 MB still holds every block freed in the last frames.
if [ "${KINEMA_SKIP_SOAK:-0}" != 1 ]; then
  echo "== editor soak (60 s)"
  if [ "${KINEMA_SKIP_SANITIZERS:-0}" != 1 ]; then
    KINEMA_BUILD="$KINEMA_ROOT/build-sanitize" ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:quarantine_size_mb=16 \
      UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 "$KINEMA_ROOT/scripts/soak.sh" 1 default Fox
  else
    "$KINEMA_ROOT/scripts/soak.sh" 1 default Fox
  fi
fi
