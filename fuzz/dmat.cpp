// DMAT reader: the input is a whole .dmat file, parsed in memory.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>

#include "kinema/offline/read_dmat.h"
#include "kinema/runtime/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Eigen::MatrixXd W;
  try {
    kinema::parse_dmat("fuzz.dmat", std::string(reinterpret_cast<const char*>(data), size), W);
  } catch (const kinema::Error&) {
  }
  return 0;
}
