#pragma once
// The error load_gltf raises for a file, for the tests of malformed files:
// it must name the file; a file that loads fails the test.
#include <gtest/gtest.h>

#include <string>

#include "kinema/offline/load_gltf.h"
#include "kinema/runtime/error.h"

namespace gltf_test {

inline std::string load_error(const std::string& path) {
  try {
    kinema::load_gltf(path);
  } catch (const kinema::Error& e) {
    EXPECT_EQ(e.file(), path);
    return e.what();
  }
  ADD_FAILURE() << path << " loaded without an error";
  return "";
}

}  // namespace gltf_test
