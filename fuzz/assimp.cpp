// The Assimp import (load_assimp): the first byte picks the format (.fbx,
// .dae, .bvh, .obj, .ply, in that order, modulo 5), the rest is the file.
// Assimp runs in a child process, so a crash there is a kinema::Error here,
// which is what this target holds the import to: whatever the file, the
// caller gets a model or an error, within the time and memory limits (the
// importer gets 500 ms here, below libFuzzer's 1 s, so that a file Assimp
// loops on is the error a user gets and not a timeout of the fuzzer). A
// child's own sanitizer reports still reach stderr (docs/fuzzing.md says how
// they were triaged).
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "fuzz_support.h"
#include "kinema/offline/load_assimp.h"
#include "kinema/runtime/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* kNames[] = {"fuzz.fbx", "fuzz.dae", "fuzz.bvh", "fuzz.obj", "fuzz.ply"};
  try {
    kinema::load_assimp(kinema::fuzz::scratch_file(kNames[data[0] % 5], data + 1, size - 1), std::chrono::milliseconds(500));
  } catch (const kinema::Error& e) {
    // Without its module the import reads nothing, and every input would pass.
    if (e.problem().rfind("cannot load libkinema_assimp.so", 0) == 0) {
      std::fprintf(stderr, "%s\n", e.what());
      std::abort();
    }
  }
  return 0;
}
