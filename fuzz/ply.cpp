// PLY reader: the input is a whole .ply file, parsed in memory.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>

#include "kinema/offline/read_ply.h"
#include "kinema/runtime/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  try {
    kinema::parse_ply("fuzz.ply", std::string(reinterpret_cast<const char*>(data), size), V, F);
  } catch (const kinema::Error&) {
  }
  return 0;
}
