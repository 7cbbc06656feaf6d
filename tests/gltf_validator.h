#pragma once
// The Khronos glTF-Validator (npm gltf-validator on Node.js, installed by
// scripts/test.sh) for tests: REQUIRE_VALIDATOR fails the test in CI and
// skips it elsewhere when it is missing; validate runs tools/validate_gltf.js
// on files and gives its report ("FILE: E errors, W warnings, ..." per file).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "cli_run.h"
#include "test_assets.h"

namespace kinema_test {

inline bool validator_present() {
  return std::string(KINEMA_NODE).find("NOTFOUND") == std::string::npos &&
         std::filesystem::exists(std::string(KINEMA_GLTF_VALIDATOR) + "/gltf-validator/package.json");
}

inline CliResult validate(const std::vector<std::string>& files) {
  std::string command = quoted(KINEMA_NODE) + " " + quoted(source_path("tools/validate_gltf.js")) + " " +
                        quoted(KINEMA_GLTF_VALIDATOR);
  for (const std::string& f : files) command += " " + quoted(f);
  return run_command(command);
}

// The errors and warnings the report gives a file, or (-1, -1) when it has no line for it.
inline std::pair<int, int> validator_counts(const CliResult& report, const std::string& file) {
  const std::size_t line = report.output.find(file + ": ");
  int errors = -1, warnings = -1;
  if (line != std::string::npos)
    std::sscanf(report.output.c_str() + line + file.size(), ": %d errors, %d warnings", &errors, &warnings);
  return {errors, warnings};
}

}  // namespace kinema_test

#define REQUIRE_VALIDATOR()                                                                          \
  if (!kinema_test::validator_present()) {                                                          \
    if (kinema_test::in_ci()) FAIL() << "the glTF-Validator is missing at " << KINEMA_GLTF_VALIDATOR; \
    GTEST_SKIP() << "the glTF-Validator is not installed (scripts/test.sh installs it)";             \
  }
