#pragma once
// Locating test data. Third-party rigs live in ../shared/assets (never in this
// repository): a test that needs one calls REQUIRE_SHARED_ASSET, which fails
// under CI=true when the file is missing and skips with a message elsewhere.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace kinema_test {

inline std::string shared_asset(const std::string& relative) {
  return (std::filesystem::path(KINEMA_SHARED_ASSETS) / relative).lexically_normal().string();
}

inline std::string source_path(const std::string& relative) {
  return (std::filesystem::path(KINEMA_SOURCE_DIR) / relative).string();
}

inline bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

// A fresh empty folder for a test's files, removed by the next run of the same test.
inline std::string scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::path(KINEMA_BINARY_DIR) / "test-scratch" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace kinema_test

// Yields the path of a shared asset, or ends the test: FAIL in CI, SKIP elsewhere.
#define REQUIRE_SHARED_ASSET(var, relative)                                                 \
  const std::string var = kinema_test::shared_asset(relative);                             \
  if (!std::filesystem::exists(var)) {                                                     \
    if (kinema_test::in_ci()) FAIL() << "missing third-party test asset " << var;          \
    GTEST_SKIP() << "third-party test asset " << var << " is missing (../shared/assets)";  \
  }
