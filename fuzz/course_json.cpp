// Course rig loader: the input is the rig's .json. The default scene's mesh
// and weights lie beside it, so an input naming figure.ply and figure.dmat
// reaches the cross-checks between the description, the mesh and the weights.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "kinema/offline/load_course_rig.h"
#include "kinema/runtime/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  kinema::fuzz::copy_to_scratch("assets/default/figure.ply");
  kinema::fuzz::copy_to_scratch("assets/default/figure.dmat");
  try {
    kinema::load_course_rig(kinema::fuzz::scratch_file("rig.json", data, size));
  } catch (const kinema::Error&) {
  }
  return 0;
}
