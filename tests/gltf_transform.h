#pragma once
// gltf-transform (npm @gltf-transform/cli on Node.js, installed by
// scripts/test.sh beside the glTF-Validator): an encoder Kinema does not
// share code with, for compressed glTF test files. REQUIRE_GLTF_TRANSFORM
// fails the test in CI and skips it elsewhere when it is missing;
// gltf_transform runs one of its commands ("draco IN OUT", "meshopt IN OUT").
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_run.h"
#include "test_assets.h"

namespace kinema_test {

inline std::string gltf_transform_cli() { return std::string(KINEMA_GLTF_TRANSFORM) + "/@gltf-transform/cli/bin/cli.js"; }

inline bool gltf_transform_present() {
  return std::string(KINEMA_NODE).find("NOTFOUND") == std::string::npos && std::filesystem::exists(gltf_transform_cli());
}

inline CliResult gltf_transform(const std::string& command, const std::string& in, const std::string& out) {
  return run_command(quoted(KINEMA_NODE) + " " + quoted(gltf_transform_cli()) + " " + command + " " + quoted(in) + " " +
                     quoted(out));
}

}  // namespace kinema_test

#define REQUIRE_GLTF_TRANSFORM()                                                                        \
  if (!kinema_test::gltf_transform_present()) {                                                        \
    if (kinema_test::in_ci()) FAIL() << "gltf-transform is missing at " << KINEMA_GLTF_TRANSFORM;        \
    GTEST_SKIP() << "gltf-transform is not installed (scripts/test.sh installs it)";                    \
  }
