#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang with ASan + UBSan, in build-fuzz)
# and runs each for SECONDS (default 60), one after another, niced. Findings
# count as: a crash or sanitizer report, an input taking over 1 s (-timeout=1),
# or one allocating over 1 GiB (-rss_limit_mb=1024, -malloc_limit_mb=1024).
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]   fuzz (all targets unless named)
#   scripts/fuzz.sh --replay [TARGET...]    only replay the kept inputs
#
# Each target's corpus grows in build-fuzz/corpus/<target>, seeded at run time
# from fuzz/seeds/<target>, tests/data/fuzz/<target>, the default scene and
# ../shared/assets (third-party files are copied there, never committed). A
# finding lands in build-fuzz/findings/<target>/; once the reader is fixed,
# keep it in tests/data/fuzz/<target>/. Each target's executions and last
# status line (cov, ft) go to build-fuzz/findings/summary.txt.
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
cd "$KINEMA_ROOT"

TARGETS_ALL=(ply dmat course_json gltf assimp kinema_document script arguments bind)
replay=0
seconds=60
if [ "${1:-}" = "--replay" ]; then replay=1; shift
elif [[ "${1:-}" =~ ^[0-9]+$ ]]; then seconds="$1"; shift
fi
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${TARGETS_ALL[@]}")

BUILD=build-fuzz
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DKINEMA_FUZZ=ON \
  -DKINEMA_BUILD_EDITOR=OFF -DKINEMA_BUILD_BENCH=OFF -DBUILD_TESTING=OFF >/dev/null
cmake --build "$BUILD" -j"$(nproc)" --target "${targets[@]/#/fuzz_}"

SHARED="$KINEMA_ROOT/../shared/assets"
seed() {  # seed TARGET: the files that start its corpus
  case "$1" in
    ply) ls assets/default/*.ply "$SHARED"/course/*.ply ;;
    bind) ls assets/default/*.ply "$SHARED"/course/*.ply ;;
    dmat) ls assets/default/*.dmat "$SHARED"/course/*.dmat ;;
    course_json) ls assets/default/*.json "$SHARED"/course/*.json ;;
    gltf) find "$SHARED/gltf" \( -name '*.gltf' -o -name '*.glb' \); compressed_gltf_seeds ;;
    assimp) fbx_seeds ;;
    *) ;;
  esac 2>/dev/null || true
}

# Draco and meshopt versions of the project's morph rig and the shared glTF
# rigs, made by gltf-transform when scripts/test.sh installed it, so that the
# fuzzer starts inside the decoders instead of having to find their streams.
compressed_gltf_seeds() {
  local cli="$KINEMA_ROOT/.tools/gltf-transform/node_modules/@gltf-transform/cli/bin/cli.js"
  local dir="$BUILD/seeds/gltf-compressed" file codec out
  [ -f "$cli" ] && command -v node >/dev/null || return 0
  mkdir -p "$dir"
  for file in assets/morph/blob.gltf $(find "$SHARED/gltf" \( -name '*.gltf' -o -name '*.glb' \)); do
    for codec in draco meshopt; do
      out="$dir/$(basename "${file%.*}").$codec.glb"
      [ -f "$out" ] || node "$cli" "$codec" "$file" "$out" >/dev/null 2>&1 || true
    done
  done
  ls "$dir"/*.glb
}

# Blender's FBX files of the shared rigs, when scripts/check_fbx.sh made them,
# behind the byte that makes fuzz/assimp.cpp read them as .fbx; only the small
# ones (the Fox's 519 KB takes Assimp about 1 s, libFuzzer's time limit).
fbx_seeds() {
  local dir="$BUILD/seeds/assimp-fbx" file
  mkdir -p "$dir"
  for file in "$KINEMA_ROOT"/build/fbx-check/*.fbx; do
    [ -f "$file" ] && [ "$(stat -c %s "$file")" -le 65536 ] || continue
    { printf '\0'; cat "$file"; } >"$dir/$(basename "$file")"
  done
  ls "$dir"/*.fbx
}

# "fast" when the command, replaying one input, succeeds within 1 s of CPU
# time (user + system): on a loaded machine its wall time says nothing.
cpu_seconds() {
  local TIMEFORMAT="%3U %3S" took
  took="$({ time "$@" >/dev/null 2>&1; } 2>&1)" || { echo failed; return; }
  awk -v t="$took" 'BEGIN { split(t, a, " "); print (a[1] + a[2] < 1.0) ? "fast" : "slow" }'
}

export ASAN_OPTIONS="detect_leaks=0:allocator_may_return_null=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
mkdir -p "$BUILD/findings"
status=0
for target in "${targets[@]}"; do
  program="$BUILD/fuzz/fuzz_$target"
  kept="tests/data/fuzz/$target"
  if [ "$replay" = 1 ]; then
    [ -d "$kept" ] || { echo "== $target: no kept inputs"; continue; }
    echo "== $target: replaying $kept"
    "$program" -rss_limit_mb=1024 -malloc_limit_mb=1024 -timeout=1 "$kept"/* || status=1
    continue
  fi
  corpus="$BUILD/corpus/$target"
  findings="$BUILD/findings/$target"
  mkdir -p "$corpus" "$findings"
  rm -f "$findings"/run-*.log
  for file in $(seed "$target") fuzz/seeds/"$target"/* "$kept"/*; do
    [ -f "$file" ] && cp -n "$file" "$corpus/" || true
  done
  echo "== $target: fuzzing for $seconds s"
  # On a loaded machine a niced fuzzer can be descheduled past -timeout: a
  # timeout whose input replays alone within 1 s of CPU time was the
  # machine, not the reader. It is set aside in starved/ and fuzzing resumes
  # for the time left; any other finding ends the target's run.
  end=$((SECONDS + seconds))
  run=0
  while :; do
    run=$((run + 1))
    log="$findings/run-$run.log"
    if nice -n 10 "$program" -max_total_time="$((end - SECONDS > 1 ? end - SECONDS : 1))" -rss_limit_mb=1024 \
      -malloc_limit_mb=1024 -timeout=1 -max_len=1048576 -artifact_prefix="$findings/" -print_final_stats=1 \
      "$corpus" >"$log" 2>&1; then
      break
    fi
    timeout_input="$(grep -o "Test unit written to .*timeout-[0-9a-f]*" "$log" | sed 's/Test unit written to //' || true)"
    if [ -n "$timeout_input" ] && [ "$(cpu_seconds "$program" -rss_limit_mb=1024 "$timeout_input")" = fast ]; then
      mkdir -p "$findings/starved"
      mv "$timeout_input" "$findings/starved/"
      echo "== $target: a timeout whose input replays alone within 1 s of CPU time (machine load), set aside; resuming"
      [ $((end - SECONDS)) -gt 1 ] && continue
      break
    fi
    status=1
    echo "== $target: FINDING (see $log)"
    grep -m5 -E "ERROR|SUMMARY|Test unit written" "$log" || true
    break
  done
  execs=0
  for each in "$findings"/run-*.log; do
    n="$(grep -E '^stat::number_of_executed_units' "$each" | awk '{print $2}' || true)"
    execs=$((execs + ${n:-0}))
  done
  line="$(grep -E '^#[0-9]+' "$log" | tail -n1 || true)"
  echo "$(date -u +%FT%TZ) $target ${seconds}s, $execs executions in $run run(s); last: $line" |
    tee -a "$BUILD/findings/summary.txt"
done
exit "$status"
